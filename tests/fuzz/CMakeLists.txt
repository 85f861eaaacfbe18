# Fuzz targets for the input readers (docs/running.md, "Fuzzing").
#
# Always: fuzz_replay_<target>, the target's LLVMFuzzerTestOneInput with a plain main,
# and a ctest test (label `fuzz`) that replays its seeds and the checked-in regression
# inputs (regression/<target>/: crashes found and a minimised sample of the corpus the
# fuzzer grew), so they are covered by every ordinary and sanitizer build.
# With SHOTDYN_FUZZ=ON (clang only): fuzz_<target>, the libFuzzer binary; run it with
# `tools/dev.sh fuzz [SECONDS]`.
file(GLOB validation_cases CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/validation/*/*.toml)
set(seeds_case_reader ${PROJECT_SOURCE_DIR}/tests/data/cases/good ${PROJECT_SOURCE_DIR}/tests/data/cases/bad
    ${PROJECT_SOURCE_DIR}/cases ${validation_cases})
set(seeds_csv_table ${CMAKE_CURRENT_SOURCE_DIR}/seeds/csv_table)

set(libs_case_reader shotdyn::models)  # it also builds the model of small accepted cases
set(libs_csv_table shotdyn::core)

foreach(target case_reader csv_table)
  add_executable(fuzz_replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(fuzz_replay_${target} PRIVATE ${libs_${target}} shotdyn_warnings)
  add_test(NAME fuzz_regression_${target}
           COMMAND fuzz_replay_${target} ${seeds_${target}} ${CMAKE_CURRENT_SOURCE_DIR}/regression/${target})
  set_tests_properties(fuzz_regression_${target} PROPERTIES LABELS fuzz)
  if(SHOTDYN_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${libs_${target}} shotdyn_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
