# The Python module's tests (lib/python): python3 -m pytest when Debian's
# python3-pytest is installed for the module's interpreter, else unittest
# (the tests are unittest.TestCase classes, so both run them).
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
                RESULT_VARIABLE CAGEX_NO_PYTEST OUTPUT_QUIET ERROR_QUIET)
if(CAGEX_NO_PYTEST)
  set(CAGEX_PYTHON_TEST_COMMAND ${Python3_EXECUTABLE} -m unittest discover -v -s ${CMAKE_CURRENT_SOURCE_DIR})
else()
  set(CAGEX_PYTHON_TEST_COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
endif()
add_test(NAME python_module COMMAND ${CAGEX_PYTHON_TEST_COMMAND})
set_tests_properties(python_module PROPERTIES LABELS "python" TIMEOUT 600
  ENVIRONMENT "PYTHONPATH=${CAGEX_PYTHON_DIR};CAGEX_CLI=$<TARGET_FILE:cagex>;CAGEX_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
