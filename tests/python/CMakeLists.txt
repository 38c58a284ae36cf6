# The decant Python module's tests: pytest, one ctest test per file (so `ctest -j` runs them
# side by side), from the source tree with the built package first on the path.
set(decant_python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "DECANT_BUILD_DIR=${PROJECT_BINARY_DIR}"
    "PYTHONDONTWRITEBYTECODE=1" "DECANT_CMAKE_COMMAND=${CMAKE_COMMAND}")
if(DECANT_SANITIZE)
  # The interpreter is not instrumented: the sanitizer runtimes must be loaded before the
  # instrumented module, and the interpreter keeps objects alive until exit by design, so
  # leak detection is off here (the C++ tests check the same code for leaks).
  foreach(runtime asan ubsan)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=lib${runtime}.so
                    OUTPUT_VARIABLE decant_lib${runtime} OUTPUT_STRIP_TRAILING_WHITESPACE)
  endforeach()
  list(APPEND decant_python_env "LD_PRELOAD=${decant_libasan}:${decant_libubsan}"
       "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()

set(decant_python_tests engine errors render env plugins models planning install readme)
foreach(name ${decant_python_tests})
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       ENVIRONMENT "${decant_python_env}")
endforeach()
