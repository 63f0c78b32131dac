# cagex_coords: Mean Value, Green and Harmonic cage coordinates (issue 3).
# CGAL (Mesh_3) is used by harmonic_coordinates.cpp only.
add_library(cagex_coords STATIC
  src/cage_check.cpp
  src/mean_value_coordinates.cpp
  src/green_coordinates.cpp
  src/harmonic_coordinates.cpp
  src/coordinates.cpp)
target_link_libraries(cagex_coords PUBLIC cagex_mesh Eigen3::Eigen PRIVATE TBB::tbb CGAL::CGAL)
cagex_target_defaults(cagex_coords)
# Boost.Graph inside CGAL's feature detection trips GCC 12's
# -Wmaybe-uninitialized (a false positive in the library headers).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/harmonic_coordinates.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
