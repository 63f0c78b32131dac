# Mesh file formats (issue 2): round trips, format features; the shared meshes.
# VTK's writer makes the VTP files of every mode that the reader must take.
cagex_add_test(NAME mesh_io_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_test.cpp
  LIBS cagex_mesh cagex_vtk VTK::IOXML VTK::CommonDataModel VTK::CommonCore LABELS unit TIMEOUT 60)
cagex_add_test(NAME mesh_io_shared_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/mesh_io_shared_test.cpp
  LIBS cagex_mesh LABELS unit data TIMEOUT 60)
# The .om reader against OpenMesh's on valid files, and on corrupted ones
# (truncations, random bytes, the fuzzer's crash input) one Error each.
cagex_add_test(NAME om_reader_test SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/om_reader_test.cpp
  LIBS cagex_mesh OpenMeshCore LABELS unit TIMEOUT 120)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/om_reader_test.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
