# Benchmarks (Google Benchmark). Run them from the build folder, e.g. tests/bench/bench_kinematics.
find_package(benchmark REQUIRED)

# marionette_add_benchmark(NAME SOURCES a.cpp... LIBS lib...)
function(marionette_add_benchmark name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${arg_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../common")
  target_compile_definitions(${name} PRIVATE
    MARIONETTE_ROBOTS_DIR="${MARIONETTE_SOURCE_ROBOTS}"
    MARIONETTE_SHARED_ROBOTS_DIR="${MARIONETTE_SHARED_ROBOTS}")
  marionette_warnings(${name})
endfunction()

marionette_add_benchmark(bench_kinematics SOURCES bench_kinematics.cpp LIBS marionette_engine)

# single-chain IK against Orocos KDL (TRAC-IK's protocol); the KDL columns only when KDL is found
marionette_add_benchmark(bench_chain_ik SOURCES bench_chain_ik.cpp LIBS marionette_engine)
find_package(orocos_kdl QUIET)
# kdl_parser's own CMake config pulls in ROS's urdf, pluginlib and ament (which needs Python's
# ament_package): find its header and library directly instead
find_path(KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
find_library(KDL_PARSER_LIBRARY kdl_parser)
if(orocos_kdl_FOUND AND KDL_PARSER_INCLUDE_DIR AND KDL_PARSER_LIBRARY)
  target_include_directories(bench_chain_ik SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${KDL_PARSER_INCLUDE_DIR})
  target_link_libraries(bench_chain_ik PRIVATE ${orocos_kdl_LIBRARIES} ${KDL_PARSER_LIBRARY})
  target_compile_definitions(bench_chain_ik PRIVATE MARIONETTE_HAVE_KDL)
else()
  message(STATUS "Orocos KDL or kdl_parser not found: bench_chain_ik runs Marionette only")
endif()
if(TARGET marionette_render)
  marionette_add_benchmark(bench_render SOURCES bench_render.cpp LIBS marionette_render)
endif()
marionette_add_benchmark(bench_bake SOURCES bench_bake.cpp LIBS marionette_engine)
target_compile_definitions(bench_bake PRIVATE MARIONETTE_PROJECTS_DIR="${PROJECT_SOURCE_DIR}/resources/projects")

if(TARGET marionette_editor)
  marionette_add_benchmark(bench_drag SOURCES bench_drag.cpp LIBS marionette_editor)
endif()
marionette_add_benchmark(bench_wholebody SOURCES bench_wholebody.cpp LIBS marionette_engine)
if(TARGET marionette_editor)
  marionette_add_benchmark(bench_playback SOURCES bench_playback.cpp LIBS marionette_editor)
endif()
if(TARGET marionette_render)
  marionette_add_benchmark(bench_collision SOURCES bench_collision.cpp LIBS marionette_render)
endif()
# random hand targets, half out of reach, on each humanoid's default whole-body stack
marionette_add_benchmark(bench_reach SOURCES bench_reach.cpp LIBS marionette_engine)
marionette_add_benchmark(bench_solver_scale SOURCES bench_solver_scale.cpp LIBS marionette_engine)
