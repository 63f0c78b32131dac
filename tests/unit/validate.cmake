# validate() and check_isomorphic() on procedural meshes with known answers (issue 2).
cagex_add_test(NAME validate_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/validate_test.cpp
  LIBS cagex_mesh LABELS unit TIMEOUT 60)
