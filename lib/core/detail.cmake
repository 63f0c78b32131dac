# cagex_detail: Laplacians, detail-preserving optimisation (paper Eq. 5) and
# shape-space interpolation (paper 3.4). Sparse Cholesky: CHOLMOD (SuiteSparse)
# when found, else Eigen's SimplicialLLT.
add_library(cagex_detail STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/laplacian.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/sparse_cholesky.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/detail_optimization.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/detail/interpolation.cpp)
target_include_directories(cagex_detail PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cagex_detail PUBLIC cagex_mesh Eigen3::Eigen PRIVATE TBB::tbb)
find_path(CAGEX_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CAGEX_CHOLMOD_LIBRARY cholmod)
if(CAGEX_CHOLMOD_INCLUDE_DIR AND CAGEX_CHOLMOD_LIBRARY)
  target_include_directories(cagex_detail SYSTEM PRIVATE ${CAGEX_CHOLMOD_INCLUDE_DIR})
  target_link_libraries(cagex_detail PRIVATE ${CAGEX_CHOLMOD_LIBRARY})
  target_compile_definitions(cagex_detail PRIVATE CAGEX_HAVE_CHOLMOD=1)
endif()
cagex_target_defaults(cagex_detail)
