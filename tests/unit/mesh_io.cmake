# Mesh file formats (issue 2): round trips, format features; the shared meshes.
cagex_add_test(NAME mesh_io_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_test.cpp
  LIBS cagex_mesh LABELS unit TIMEOUT 60)
cagex_add_test(NAME mesh_io_shared_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_shared_test.cpp
  LIBS cagex_mesh LABELS unit data TIMEOUT 60)
# VTP through VTK (issue 2): files VTK writes in every mode, and broken or
# lying files, refused in one line with nothing on stderr.
cagex_add_test(NAME mesh_io_vtp_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_vtp_test.cpp
  LIBS cagex_mesh VTK::IOXML VTK::CommonDataModel VTK::CommonCore LABELS unit TIMEOUT 120)
