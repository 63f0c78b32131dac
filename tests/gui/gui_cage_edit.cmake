# The cage in the user's hands (issue 18): dragging the deformed cage's
# vertices in the T1 view, undo and redo of cage and parameter edits, the
# edited cage through `cagex run`, and a cancel that keeps the stages
# upstream of the stopped one.
cagex_add_test(NAME gui_cage_edit SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_cage_edit_test.cpp
               LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render TIMEOUT 300)
target_compile_definitions(gui_cage_edit PRIVATE CAGEX_CLI_PATH="$<TARGET_FILE:cagex>")
add_dependencies(gui_cage_edit cagex)
vtk_module_autoinit(TARGETS gui_cage_edit MODULES ${VTK_LIBRARIES})
