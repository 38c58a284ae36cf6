# The TSan step's self-check (race_check.cpp): each deliberate race must be reported with
# the suppressions active (the report, not the exit code, passes the test), and the ordered
# loop must run clean.
add_executable(tsan_race_check race_check.cpp)
target_link_libraries(tsan_race_check PRIVATE decant_options TBB::tbb)
foreach(mode for reduce)
  add_test(NAME TsanSelfCheck.ARaceInA_${mode}_LoopIsReported COMMAND tsan_race_check ${mode})
  set_tests_properties(TsanSelfCheck.ARaceInA_${mode}_LoopIsReported PROPERTIES
                       PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race")
endforeach()
add_test(NAME TsanSelfCheck.AnOrderedLoopIsClean COMMAND tsan_race_check ordered)
set_tests_properties(TsanSelfCheck.AnOrderedLoopIsClean PROPERTIES FAIL_REGULAR_EXPRESSION "ThreadSanitizer")

# Every binary the TSan step of .ci/run runs (tests/README.md).
add_custom_target(tsan_tests)
add_dependencies(tsan_tests tsan_race_check engine_tests decant_models_test render_tests plugin_host_tests)
