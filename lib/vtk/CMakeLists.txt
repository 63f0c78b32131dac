# cagex_vtk: the VTK layer. One vtkPolyDataAlgorithm per pipeline stage, the
# colour-map filters, SurfaceMesh <-> vtkPolyData conversion, and off-screen
# rendering to PNG. Thin adapters over cagex_core: the mathematics is there.
file(GLOB CAGEX_VTK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(cagex_vtk STATIC ${CAGEX_VTK_SOURCES})
target_include_directories(cagex_vtk PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cagex_vtk PUBLIC cagex_core ${VTK_LIBRARIES} PRIVATE nlohmann_json::nlohmann_json X11::X11)
vtk_module_autoinit(TARGETS cagex_vtk MODULES ${VTK_LIBRARIES})
cagex_target_defaults(cagex_vtk)
