# cage-explorer: the desktop application (issue 7), a thin main over cagex_ui.
add_executable(cage-explorer main.cpp)
target_link_libraries(cage-explorer PRIVATE cagex_ui)
vtk_module_autoinit(TARGETS cage-explorer MODULES ${VTK_LIBRARIES})
cagex_target_defaults(cage-explorer)
install(TARGETS cage-explorer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
