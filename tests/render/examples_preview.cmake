# examples_preview OUTDIR [EXAMPLES_DIR]: renders every bundled example to
# PNG and a contact sheet; resources/examples/preview.png is OUTDIR/preview.png of
#   scripts/with-display.sh build/tests/render/examples_preview OUTDIR
# The ctest renders into the build folder and fails when a file is missing or
# a creature is not in the picture.
add_executable(examples_preview examples_preview.cpp)
target_link_libraries(examples_preview PRIVATE
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::IOGeometry VTK::IOImage
  VTK::RenderingCore VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
target_compile_definitions(examples_preview PRIVATE
  CAGEX_EXAMPLES_DIR="${CMAKE_SOURCE_DIR}/resources/examples")
vtk_module_autoinit(TARGETS examples_preview
  MODULES VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
cagex_target_defaults(examples_preview)
add_test(NAME render_examples_preview
  COMMAND examples_preview ${CMAKE_CURRENT_BINARY_DIR}/examples_preview_out)
set_tests_properties(render_examples_preview PROPERTIES LABELS render TIMEOUT 120)
