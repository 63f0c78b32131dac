find_package(GTest REQUIRED)

# cagex_add_test(NAME n SOURCES s... LIBS l... LABELS unit|cli|render|gui|data [TIMEOUT s])
# One ctest test per executable. Tests that render (labels render, gui) need
# DISPLAY: the test scripts start one Xvfb for the whole run.
function(cagex_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main cagex_test_support)
  cagex_target_defaults(${T_NAME})
  add_test(NAME ${T_NAME} COMMAND ${T_NAME} --gtest_color=no)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "CAGEX_SHARED_DATA=${CAGEX_SHARED_DATA};CAGEX_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

add_library(cagex_test_support STATIC support/test_support.cpp)
target_include_directories(cagex_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(cagex_test_support PUBLIC cagex_mesh GTest::gtest)
cagex_target_defaults(cagex_test_support)

include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds.cmake)

foreach(dir unit cli filters render gui bench python blender)
  add_subdirectory(${dir})
endforeach()

# The installed CMake package, used by a separate project (tests/consumer).
add_test(NAME consumer_find_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(consumer_find_package PROPERTIES LABELS "install" TIMEOUT 900)
