# libFuzzer targets (DECANT_FUZZ=ON, clang): each feeds arbitrary bytes to one loader of
# untrusted input (README.md in this folder). The project is instrumented for coverage,
# AddressSanitizer and UndefinedBehaviorSanitizer; only the targets link libFuzzer's main.
function(decant_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE decant_options ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE DECANT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

decant_add_fuzzer(fuzz_scene decant_engine)
decant_add_fuzzer(fuzz_actions decant_engine)
decant_add_fuzzer(fuzz_dataset_csv decant_engine)
decant_add_fuzzer(fuzz_ply_frame decant_engine)
decant_add_fuzzer(fuzz_forest_model decant_models)
decant_add_fuzzer(fuzz_gp_model decant_models)
decant_add_fuzzer(fuzz_experiment_config decant_planners)
decant_add_fuzzer(fuzz_manifest decant_planners)
decant_add_fuzzer(fuzz_snapshot decant_engine decant_models)

# Writes the seeds made from the repository's data (fuzz/run_fuzzers.sh runs it).
add_executable(fuzz_seeds fuzz_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE decant_options decant_engine decant_models decant_planners)
add_custom_target(fuzzers DEPENDS fuzz_scene fuzz_actions fuzz_dataset_csv fuzz_ply_frame fuzz_forest_model fuzz_gp_model
                  fuzz_experiment_config fuzz_manifest fuzz_snapshot fuzz_seeds)
