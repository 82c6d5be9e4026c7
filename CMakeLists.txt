cmake_minimum_required(VERSION 3.25)
project(Marionette VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Posing and animating robots with whole-body inverse kinematics")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MARIONETTE_WERROR "Treat compiler warnings as errors" OFF)
option(MARIONETTE_BUILD_TESTS "Build the test suite" ON)
option(MARIONETTE_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark, optional Orocos KDL)" ON)
option(MARIONETTE_BUILD_UI "Build the Qt user interface and the editor" ON)
option(MARIONETTE_LIBFUZZER "Build libFuzzer binaries of the fuzz targets (needs clang; instruments every target)" OFF)
if(MARIONETTE_LIBFUZZER)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
include(cmake/Warnings.cmake)

set(MARIONETTE_VERSION "${PROJECT_VERSION}")
set(MARIONETTE_SOURCE_ROBOTS "${PROJECT_SOURCE_DIR}/robots")
set(MARIONETTE_SHARED_ROBOTS "${PROJECT_SOURCE_DIR}/../shared/robots" CACHE PATH
    "Folder of third-party robot descriptions used by compatibility tests (skipped when absent)")

add_subdirectory(engine)
if(MARIONETTE_BUILD_UI AND EXISTS "${PROJECT_SOURCE_DIR}/ui/CMakeLists.txt")
  add_subdirectory(ui)
endif()
add_subdirectory(app)
add_subdirectory(resources)
add_subdirectory(packaging)
# the guides and the file formats with their pictures, where Debian keeps a package's documentation
install(DIRECTORY docs/ DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/marionette"
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png")

if(MARIONETTE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
