# cagex_ui: the Qt widgets of the desktop application cage-explorer (issue 7).
# Widgets show and edit state; the pipeline (lib/vtk filters, or the
# provisional stand-ins in src/provisional_stage_filter.*) does the work.
set(CMAKE_AUTOMOC ON)
file(GLOB CAGEX_UI_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/include/cagex/ui/*.h)
add_library(cagex_ui STATIC ${CAGEX_UI_SOURCES})
target_include_directories(cagex_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cagex_ui PUBLIC Qt5::Widgets Qt5::Gui Qt5::OpenGL ${VTK_LIBRARIES} cagex_mesh
                               PRIVATE nlohmann_json::nlohmann_json)
# Bind to lib/vtk's stage filters when they exist (issue 6); without them the
# stages run through provisional pass-through filters, said so in the log.
if(EXISTS ${CMAKE_SOURCE_DIR}/lib/vtk/include/cagex/vtk/vtkCageSource.h)
  set(cagex_ui_vtk_default ON)
else()
  set(cagex_ui_vtk_default OFF)
endif()
option(CAGEX_UI_USE_VTK_FILTERS "cage-explorer runs lib/vtk's stage filters" ${cagex_ui_vtk_default})
if(TARGET cagex_vtk AND CAGEX_UI_USE_VTK_FILTERS)
  target_link_libraries(cagex_ui PUBLIC cagex_vtk)
  target_compile_definitions(cagex_ui PRIVATE CAGEX_UI_HAVE_VTK_FILTERS=1)
endif()
# read_mesh is implemented by lib/core/mesh.cmake; fall back to VTK's readers
# while it is absent.
if(EXISTS ${CMAKE_SOURCE_DIR}/lib/core/mesh.cmake)
  target_compile_definitions(cagex_ui PRIVATE CAGEX_UI_HAVE_READ_MESH=1)
endif()
target_compile_definitions(cagex_ui PRIVATE CAGEX_UI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
vtk_module_autoinit(TARGETS cagex_ui MODULES ${VTK_LIBRARIES})
cagex_target_defaults(cagex_ui)
