# The decant Python module's tests: pytest, one ctest test per file (so `ctest -j` runs them
# side by side), from the source tree with the built package first on the path.
set(decant_python_tests engine errors render env plugins models planning)
foreach(name ${decant_python_tests})
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(python.${name} PROPERTIES WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DECANT_BUILD_DIR=${PROJECT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
