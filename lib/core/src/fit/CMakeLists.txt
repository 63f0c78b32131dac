# cagex_fit: PCA alignment (paper 3.1), the least-squares cage fit (Eq. 3-4)
# and the transfer T1 = A_t P'.
add_library(cagex_fit STATIC alignment.cpp cage_fit.cpp transfer.cpp)
target_link_libraries(cagex_fit PUBLIC cagex_cage cagex_coordinates cagex_quality cagex_mesh Eigen3::Eigen
  PRIVATE TBB::tbb)
cagex_target_defaults(cagex_fit)
