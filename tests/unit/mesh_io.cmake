# Mesh file formats (issue 2): round trips, format features; the shared meshes.
# VTK's writer makes the VTP files of every mode that the reader must take.
cagex_add_test(NAME mesh_io_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_test.cpp
  LIBS cagex_mesh cagex_vtk VTK::IOXML VTK::CommonDataModel VTK::CommonCore LABELS unit TIMEOUT 60)
cagex_add_test(NAME mesh_io_shared_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_shared_test.cpp
  LIBS cagex_mesh LABELS unit data TIMEOUT 60)
