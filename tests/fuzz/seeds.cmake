# The seed corpora of the fuzz harnesses (make_seeds.cpp), built with the
# regular build; the ctest fuzz_seeds checks that every format gets seeds
# that its reader accepts.
add_executable(fuzz_make_seeds ${CMAKE_CURRENT_LIST_DIR}/make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE cagex_core cagex_vtk VTK::IOXML)
cagex_target_defaults(fuzz_make_seeds)
add_test(NAME fuzz_seeds COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/check_seeds.sh
  $<TARGET_FILE:fuzz_make_seeds> $<TARGET_FILE:cagex> ${CMAKE_SOURCE_DIR}/resources/examples)
set_tests_properties(fuzz_seeds PROPERTIES LABELS "unit" TIMEOUT 300)
