# Render regression tests, declared as data: cagex_render_test(NAME case
# THRESHOLD t [WIDTH w HEIGHT h]) renders the case with render_driver and
# compares it with baselines/<case>.png through vtkTesting (threshold: VTK's
# image-difference error). A missing baseline is written from the render and
# the test fails, so a new baseline is always looked at before it is committed.
add_executable(render_driver render_driver.cpp)
target_include_directories(render_driver PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(render_driver PRIVATE cagex_vtk VTK::TestingRendering)
vtk_module_autoinit(TARGETS render_driver MODULES ${VTK_LIBRARIES})
cagex_target_defaults(render_driver)

function(cagex_render_test)
  cmake_parse_arguments(R "" "NAME;THRESHOLD;WIDTH;HEIGHT" "" ${ARGN})
  if(NOT R_WIDTH)
    set(R_WIDTH 480)
  endif()
  if(NOT R_HEIGHT)
    set(R_HEIGHT 360)
  endif()
  add_test(NAME render_${R_NAME}
    COMMAND render_driver ${R_NAME}
      ${CMAKE_CURRENT_SOURCE_DIR}/baselines/${R_NAME}.png
      ${CMAKE_CURRENT_BINARY_DIR}/output/${R_NAME}.png
      ${R_THRESHOLD} ${R_WIDTH} ${R_HEIGHT})
  set_tests_properties(render_${R_NAME} PROPERTIES LABELS render TIMEOUT 120)
endfunction()

cagex_render_test(NAME mean_curvature       THRESHOLD 5)
cagex_render_test(NAME quad_torus_edges     THRESHOLD 5)
cagex_render_test(NAME distortion_side_by_side THRESHOLD 5 WIDTH 400 HEIGHT 320)
cagex_render_test(NAME blown_up_cage THRESHOLD 5)
