# cagex_mesh, part 2: file formats and validation (issue 2), and the one
# inverted-face measure (folds.cpp) shared by the pipeline and the quality maps.
# OBJ, OFF, PLY and STL are read and written by our own strict parsers, OM
# through OpenMesh;
# VTP is read through VTK's IOXML in mesh_io_vtp.cpp only (PRIVATE: nothing
# of VTK reaches the headers or the users of cagex_mesh, and no rendering).
target_sources(cagex_mesh PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_obj.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_off.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_ply.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_stl.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_om.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_vtp.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/folds.cpp)
target_sources(cagex_mesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/validate.cpp)
# OpenMesh reads and writes its own .om files (mesh_io_om.cpp only).
target_link_libraries(cagex_mesh
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE VTK::IOXML VTK::CommonDataModel VTK::CommonCore TBB::tbb OpenMeshCore)
# OpenMesh's property vectors trip GCC 12's -Wmaybe-uninitialized inside the
# library's headers (a false positive, not the project's code).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/mesh_io_om.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
