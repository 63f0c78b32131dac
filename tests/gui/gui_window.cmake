# The window as a daily tool (issue 18): layout at the default size, legible
# scalar bars, settings between sessions, menus, VTK's keys off.
cagex_add_test(NAME gui_window SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_window_test.cpp
               LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render TIMEOUT 240)
vtk_module_autoinit(TARGETS gui_window MODULES ${VTK_LIBRARIES})
# The window's command line: unknown names and bad values are errors.
add_test(NAME gui_window_options COMMAND sh ${CMAKE_CURRENT_LIST_DIR}/window_options.sh $<TARGET_FILE:cage-explorer>)
set_tests_properties(gui_window_options PROPERTIES LABELS "gui;cli" TIMEOUT 60 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
