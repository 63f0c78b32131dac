# cagex_vtk: the VTK layer. One vtkPolyDataAlgorithm per pipeline stage, the
# colour-map filters, SurfaceMesh <-> vtkPolyData conversion, and off-screen
# rendering to PNG. Thin adapters over cagex_core: the mathematics is there.
file(GLOB CAGEX_VTK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cxx)
add_library(cagex_vtk STATIC ${CAGEX_VTK_SOURCES})
target_include_directories(cagex_vtk PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The VTK modules it uses, not ${VTK_LIBRARIES} (which would bring Qt's
# widgets into a library without any): pipeline and data, normals, PNG, the
# .vtp reader (IOXML), Ogg Theora video (IOMovie, IOOggTheora), and
# off-screen-to-image rendering with text and scalar bars.
set(CAGEX_VTK_MODULES
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersCore VTK::IOImage VTK::IOXML
  VTK::IOMovie VTK::IOOggTheora
  VTK::RenderingCore VTK::RenderingAnnotation VTK::RenderingOpenGL2 VTK::RenderingFreeType VTK::InteractionStyle)
target_link_libraries(cagex_vtk PUBLIC cagex_core ${CAGEX_VTK_MODULES} PRIVATE nlohmann_json::nlohmann_json X11::X11)
vtk_module_autoinit(TARGETS cagex_vtk MODULES ${CAGEX_VTK_MODULES})
cagex_target_defaults(cagex_vtk)
