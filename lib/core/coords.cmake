# cagex_coords: Mean Value, Green and Harmonic cage coordinates (issue 3).
# CGAL (Mesh_3) is used by harmonic_coordinates.cpp only.
add_library(cagex_coords STATIC
  src/cage_check.cpp
  src/mean_value_coordinates.cpp
  src/green_coordinates.cpp
  src/harmonic_coordinates.cpp
  src/coords_batch.cpp
  src/coordinates.cpp)
target_link_libraries(cagex_coords PUBLIC cagex_mesh Eigen3::Eigen PRIVATE TBB::tbb CGAL::CGAL)
cagex_target_defaults(cagex_coords)
# Boost.Graph inside CGAL's feature detection trips GCC 12's
# -Wmaybe-uninitialized (a false positive in the library headers).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/harmonic_coordinates.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The batched kernels need vectorisable sqrt and division: no errno, no
# rounding-mode dependence (the global -frounding-math is for CGAL, which this
# file does not use) and selects that may evaluate both sides; no FMA
# contraction, so that every ISA variant rounds as the scalar kernels do.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/coords_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-rounding-math;-fno-trapping-math;-ffp-contract=off")
