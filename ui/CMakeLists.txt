# cagex_ui: the Qt widgets of the desktop application cage-explorer (issue 7).
# Widgets show and edit state; the pipeline of lib/vtk's filters does the work.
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
# The stages are lib/vtk's filters (issue 6); meshes come in through lib/core's read_mesh.
target_link_libraries(cagex_ui PUBLIC cagex_vtk)
target_compile_definitions(cagex_ui PRIVATE CAGEX_UI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
vtk_module_autoinit(TARGETS cagex_ui MODULES ${VTK_LIBRARIES})
cagex_target_defaults(cagex_ui)
