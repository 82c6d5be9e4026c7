find_package(Qt6 6.4 REQUIRED COMPONENTS Core Test)

set(MARIONETTE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# marionette_add_test(NAME SOURCES a.cpp... LIBS lib...): one Qt Test executable run by ctest
# headless, with the paths of the bundled robots, the shared robots and the test data compiled in.
function(marionette_add_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${arg_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common")
  target_compile_definitions(${name} PRIVATE
    MARIONETTE_ROBOTS_DIR="${MARIONETTE_SOURCE_ROBOTS}"
    MARIONETTE_SHARED_ROBOTS_DIR="${MARIONETTE_SHARED_ROBOTS}"
    MARIONETTE_TEST_DATA_DIR="${MARIONETTE_TEST_DATA_DIR}"
    MARIONETTE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  marionette_warnings(${name})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 900)
endfunction()

add_subdirectory(engine)
if(MARIONETTE_BUILD_UI AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/ui/CMakeLists.txt")
  add_subdirectory(ui)
endif()
if(TARGET marionette_editor)
  add_subdirectory(editor)
endif()
add_subdirectory(cli)
if(MARIONETTE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# the Debian package builds, runs from its extracted tree and depends on existing packages
find_program(DPKG_DEB dpkg-deb)
if(DPKG_DEB)
  add_test(NAME packaging_deb COMMAND bash "${PROJECT_SOURCE_DIR}/packaging/check-deb.sh" "${PROJECT_BINARY_DIR}")
  set_tests_properties(packaging_deb PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()

# the desktop integration files are valid
find_program(APPSTREAMCLI appstreamcli)
if(APPSTREAMCLI)
  add_test(NAME appstream_metadata COMMAND ${APPSTREAMCLI} validate --no-net --pedantic
           "${PROJECT_SOURCE_DIR}/resources/desktop/io.github.marionette.metainfo.xml")
endif()
find_program(DESKTOP_FILE_VALIDATE desktop-file-validate)
if(DESKTOP_FILE_VALIDATE)
  add_test(NAME desktop_file COMMAND ${DESKTOP_FILE_VALIDATE}
           "${PROJECT_SOURCE_DIR}/resources/desktop/io.github.marionette.desktop")
endif()
