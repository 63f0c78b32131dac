# Layout at the default size (issue 18): window screenshots in the three
# layouts compared with tests/gui/baselines/*.png (CAGEX_UPDATE_BASELINES=1
# regenerates them).
cagex_add_test(NAME gui_layout_baselines SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_layout_baselines_test.cpp
               LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render TIMEOUT 300)
vtk_module_autoinit(TARGETS gui_layout_baselines MODULES ${VTK_LIBRARIES})
