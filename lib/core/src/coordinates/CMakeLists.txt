# cagex_coordinates: Mean Value, Green and Harmonic cage coordinates, the
# per-cage geometry they share (cage_geometry) and the batched SIMD kernels.
# CGAL (Mesh_3) is used by harmonic_coordinates.cpp only.
add_library(cagex_coordinates STATIC
  cage_geometry.cpp mean_value_coordinates.cpp green_coordinates.cpp harmonic_coordinates.cpp
  coords_batch.cpp coordinates.cpp)
target_link_libraries(cagex_coordinates PUBLIC cagex_mesh Eigen3::Eigen PRIVATE TBB::tbb CGAL::CGAL)
cagex_target_defaults(cagex_coordinates)
# Boost.Graph inside CGAL's feature detection trips GCC 12's
# -Wmaybe-uninitialized (a false positive in the library headers).
set_source_files_properties(harmonic_coordinates.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
# The batched kernels need vectorisable sqrt and division: no errno, no
# rounding-mode dependence (the global -frounding-math is for CGAL, which this
# file does not use) and selects that may evaluate both sides; no FMA
# contraction, so that every ISA variant rounds as the scalar kernels do.
set_source_files_properties(coords_batch.cpp
  PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-rounding-math;-fno-trapping-math;-ffp-contract=off")
cagex_cgal_sources(harmonic_coordinates.cpp)
