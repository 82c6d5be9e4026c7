# Benchmarks (Google Benchmark). Run them from the build folder, e.g. tests/bench/bench_kinematics.
find_package(benchmark REQUIRED)

# marionette_add_benchmark(NAME SOURCES a.cpp... LIBS lib...)
function(marionette_add_benchmark name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE
    MARIONETTE_ROBOTS_DIR="${MARIONETTE_SOURCE_ROBOTS}"
    MARIONETTE_SHARED_ROBOTS_DIR="${MARIONETTE_SHARED_ROBOTS}")
  marionette_warnings(${name})
endfunction()

marionette_add_benchmark(bench_kinematics SOURCES bench_kinematics.cpp LIBS marionette_engine)
