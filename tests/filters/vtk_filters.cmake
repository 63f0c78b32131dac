cagex_add_test(NAME filters_quality SOURCES quality_filters_test.cpp
               LIBS cagex_vtk LABELS unit TIMEOUT 120)
vtk_module_autoinit(TARGETS filters_quality MODULES ${VTK_LIBRARIES})
cagex_add_test(NAME filters_stages SOURCES stage_filters_test.cpp
               LIBS cagex_vtk LABELS unit TIMEOUT 120)
