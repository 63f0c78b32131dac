if(TARGET cagex_vtk)
  cagex_add_test(NAME filters_quality SOURCES quality_filters_test.cpp
                 LIBS cagex_vtk LABELS unit TIMEOUT 120)
  vtk_module_autoinit(TARGETS filters_quality MODULES ${VTK_LIBRARIES})
endif()
if(TARGET cagex_vtk AND TARGET cagex_pipeline AND TARGET cagex_detail)
  cagex_add_test(NAME filters_stages SOURCES stage_filters_test.cpp
                 LIBS cagex_vtk LABELS unit TIMEOUT 120)
endif()
