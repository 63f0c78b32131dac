# Never frozen (issue 18): the longest GUI-thread gap on the shared elephant
# while running, switching colour maps and layouts, and playing (label data:
# skipped without CAGEX_SHARED_DATA's meshes).
cagex_add_test(NAME gui_stall SOURCES ${CMAKE_CURRENT_LIST_DIR}/gui_stall_test.cpp
               LIBS cagex_gui_test_support cagex_ui Qt5::Test LABELS gui render data TIMEOUT 900)
vtk_module_autoinit(TARGETS gui_stall MODULES ${VTK_LIBRARIES})
