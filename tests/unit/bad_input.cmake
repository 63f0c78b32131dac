# The bad-input corpus of issue 2: every case asserts the exact ErrorKind and
# that the message names the file and the element.
cagex_add_test(NAME bad_input_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.cpp
  LIBS cagex_mesh cagex_vtk LABELS unit TIMEOUT 60)
