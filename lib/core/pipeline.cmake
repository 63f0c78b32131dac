# cagex_pipeline: alignment, cages, cage fit, transfer, the whole run and its
# files (paper Sec. 3.1-3.2, Eq. 3-4). CGAL only in cage_builder.cpp and
# cage_checks.cpp.
add_library(cagex_pipeline STATIC
  src/alignment.cpp
  src/cage_builder.cpp
  src/cage_checks.cpp
  src/cage_file.cpp
  src/cage_fit.cpp
  src/transfer.cpp
  src/parameters.cpp
  src/pipeline.cpp
  src/project.cpp)
target_include_directories(cagex_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cagex_pipeline
  PUBLIC cagex_mesh cagex_coords cagex_detail cagex_quality Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE CGAL::CGAL TBB::tbb)
cagex_target_defaults(cagex_pipeline)
# CGAL's Garland-Heckbert quadric storage copies a default-constructed Eigen
# 4x4 matrix, which trips GCC 12's -Wmaybe-uninitialized inside the library
# headers (a false positive, not the project's code).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/cage_builder.cpp
  PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
