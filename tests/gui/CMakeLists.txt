# Each topic adds its tests in its own fragment (*.cmake here). Without the
# window (-DCAGEX_BUILD_GUI=OFF, e.g. the sanitized build) there is nothing to test.
if(NOT CAGEX_BUILD_GUI)
  return()
endif()
# Every GUI test program's main and window helper (support/gui_test_support.h),
# linked as objects so that its main is the program's (not gtest_main's).
add_library(cagex_gui_test_support OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/support/gui_test_support.cpp)
target_link_libraries(cagex_gui_test_support PUBLIC cagex_ui Qt5::Test GTest::gtest cagex_test_support)
target_include_directories(cagex_gui_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
file(GLOB fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${fragments})
  include(${fragment})
endforeach()
