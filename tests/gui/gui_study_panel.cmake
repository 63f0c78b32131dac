# The Study panel (issue 18): a configuration that fails is a failed row and
# the others run; the window's cage correction goes only to the
# configurations with the cage it was made on.
cagex_add_test(NAME gui_study_panel SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_study_panel_test.cpp
               LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render TIMEOUT 600)
target_compile_definitions(gui_study_panel PRIVATE CAGEX_PROGRAM="$<TARGET_FILE:cagex>")
add_dependencies(gui_study_panel cagex)
vtk_module_autoinit(TARGETS gui_study_panel MODULES ${VTK_LIBRARIES})
