# cagex_shape: Laplacians, the detail-preserving optimisation (paper Eq. 5)
# and shape-space interpolation (paper 3.4: linear; the as-rigid-as-possible
# path in arap_path.cpp; the geodesic in geodesic_path.cpp). Sparse Cholesky
# through CHOLMOD (SuiteSparse). The shape-preserving refinement (ARAP
# towards T0, fold repair) in refinement.cpp.
add_library(cagex_shape STATIC
  laplacian.cpp sparse_cholesky.cpp detail_optimization.cpp interpolation.cpp arap_path.cpp geodesic_path.cpp
  refinement.cpp)
# refinement.cpp counts and repairs inverted faces (cagex_quality's folds).
target_link_libraries(cagex_shape PUBLIC cagex_mesh Eigen3::Eigen PRIVATE cagex_quality TBB::tbb)
find_path(CAGEX_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CAGEX_CHOLMOD_LIBRARY cholmod)
if(NOT CAGEX_CHOLMOD_INCLUDE_DIR OR NOT CAGEX_CHOLMOD_LIBRARY)
  message(FATAL_ERROR "CHOLMOD (SuiteSparse) not found: install libsuitesparse-dev (scripts/install-deps.sh)")
endif()
target_include_directories(cagex_shape SYSTEM PRIVATE ${CAGEX_CHOLMOD_INCLUDE_DIR})
target_link_libraries(cagex_shape PRIVATE ${CAGEX_CHOLMOD_LIBRARY})
target_compile_definitions(cagex_shape PRIVATE CAGEX_HAVE_CHOLMOD=1)
cagex_target_defaults(cagex_shape)
