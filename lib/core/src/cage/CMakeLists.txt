# cagex_cage: the cages (box, icosahedron, spheres, the joint hull of S0 and
# T0, a custom fit, a file) and the checks with exact predicates (CGAL: which
# points are inside, self-intersection). CGAL only in cage_builder.cpp and
# cgal_checks.cpp.
add_library(cagex_cage STATIC cage_builder.cpp cgal_checks.cpp cage_file.cpp)
target_link_libraries(cagex_cage PUBLIC cagex_coordinates cagex_mesh Eigen3::Eigen PRIVATE CGAL::CGAL TBB::tbb)
cagex_target_defaults(cagex_cage)
# CGAL's Garland-Heckbert quadric storage copies a default-constructed Eigen
# 4x4 matrix, which trips GCC 12's -Wmaybe-uninitialized inside the library
# headers (a false positive, not the project's code).
set_source_files_properties(cage_builder.cpp PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
cagex_cgal_sources(cage_builder.cpp cgal_checks.cpp)
