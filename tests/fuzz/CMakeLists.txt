# Fuzzing the readers: in-process targets, a deterministic mutation runner (marionette-fuzz) run
# for a bounded count in ctest, and, with MARIONETTE_LIBFUZZER and clang, libFuzzer binaries.
add_library(marionette_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(marionette_fuzz_targets PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(marionette_fuzz_targets PUBLIC marionette_engine marionette_ik_query)
target_compile_definitions(marionette_fuzz_targets PUBLIC MARIONETTE_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
marionette_warnings(marionette_fuzz_targets)

add_executable(marionette-fuzz fuzz_runner.cpp)
target_link_libraries(marionette-fuzz PRIVATE marionette_fuzz_targets)
marionette_warnings(marionette-fuzz)

# each target: its regression inputs (tests/data/fuzz/TARGET) and seeds, then a fixed number of mutations
set(fuzz_runs_urdf 3000)
set(fuzz_runs_project 600) # each run loads the project's URDF from disk
set(fuzz_runs_stack 5000)
set(fuzz_runs_ik_line 10000)
foreach(target urdf project stack ik_line)
  add_test(NAME fuzz_${target} COMMAND marionette-fuzz ${target} --runs ${fuzz_runs_${target}} --seed 1 --crashes "${CMAKE_CURRENT_BINARY_DIR}/findings")
  set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT 300)
endforeach()

if(MARIONETTE_LIBFUZZER)
  foreach(target urdf project stack ik_line)
    add_executable(libfuzzer_${target} libfuzzer_target.cpp)
    target_link_libraries(libfuzzer_${target} PRIVATE marionette_fuzz_targets)
    target_compile_definitions(libfuzzer_${target} PRIVATE MARIONETTE_FUZZ_TARGET="${target}")
    target_link_options(libfuzzer_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
