# Each topic adds its tests in its own fragment (*.cmake here).
file(GLOB fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(fragment ${fragments})
  include(${fragment})
endforeach()
