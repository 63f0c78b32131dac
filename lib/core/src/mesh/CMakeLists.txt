# cagex_mesh: the base of lib/core. The polygon surface mesh, errors and
# progress, memory hints, validation, procedural shapes and rotations, and the
# file formats: OBJ, OFF, PLY and STL by our own strict parsers, OM through
# OpenMesh; other libraries register more (lib/vtk: .vtp).
add_library(cagex_mesh STATIC
  mesh.cpp error.cpp memory.cpp validate.cpp shapes.cpp rotation.cpp
  io/mesh_io.cpp io/obj.cpp io/off.cpp io/ply.cpp io/stl.cpp io/om.cpp)
target_include_directories(cagex_mesh PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/core/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cagex_mesh
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE TBB::tbb OpenMeshCore)
cagex_target_defaults(cagex_mesh)
# OpenMesh's property vectors trip GCC 12's -Wmaybe-uninitialized inside the
# library's headers (a false positive, not the project's code).
set_source_files_properties(io/om.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
