# The window as a daily tool (issue 18): layout at the default size, legible
# scalar bars, settings between sessions, menus, VTK's keys off.
cagex_add_test(NAME gui_window SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_window_test.cpp
               LIBS cagex_ui Qt5::Test LABELS gui render TIMEOUT 240)
vtk_module_autoinit(TARGETS gui_window MODULES ${VTK_LIBRARIES})
