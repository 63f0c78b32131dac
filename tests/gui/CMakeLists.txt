# Each topic adds its tests in its own fragment (*.cmake here). Without the
# window (-DCAGEX_BUILD_GUI=OFF, e.g. the sanitized build) there is nothing to test.
if(NOT CAGEX_BUILD_GUI)
  return()
endif()
file(GLOB fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${fragments})
  include(${fragment})
endforeach()
