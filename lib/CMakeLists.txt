add_subdirectory(core)
foreach(dir examples vtk report python)
  add_subdirectory(${dir})
endforeach()

# `cmake --install`: the libraries and their public headers, and a CMake
# package: find_package(CageExplorer CONFIG) gives CageExplorer::core (all of
# lib/core), CageExplorer::vtk (the VTK layer), CageExplorer::examples and the
# per-stage libraries (CageExplorer::mesh, ::coordinates, ...), with their
# dependencies found by CageExplorerConfig.cmake.
include(CMakePackageConfigHelpers)
set(CAGEX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/CageExplorer)
set(CAGEX_EXPORTED_LIBRARIES
  cagex_mesh mesh cagex_quality quality cagex_coordinates coordinates cagex_cage cage cagex_fit fit
  cagex_shape shape cagex_pipeline pipeline cagex_export export cagex_core core cagex_vtk vtk cagex_examples examples)
set(targets)
while(CAGEX_EXPORTED_LIBRARIES)
  list(POP_FRONT CAGEX_EXPORTED_LIBRARIES target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND targets ${target})
endwhile()
install(TARGETS ${targets} EXPORT CageExplorerTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY core/include/ vtk/include/ examples/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT CageExplorerTargets NAMESPACE CageExplorer:: DESTINATION ${CAGEX_INSTALL_CMAKEDIR})
configure_package_config_file(CageExplorerConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/CageExplorerConfig.cmake
  INSTALL_DESTINATION ${CAGEX_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/CageExplorerConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/CageExplorerConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/CageExplorerConfigVersion.cmake
        DESTINATION ${CAGEX_INSTALL_CMAKEDIR})
