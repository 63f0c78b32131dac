# cagex_quality: curvature, distortion, the one inverted-face measure (folds)
# and error measures, with their colour-map metadata (pure Eigen; the VTK
# layer shows them).
add_library(cagex_quality STATIC curvature.cpp distortion.cpp folds.cpp quality.cpp)
target_link_libraries(cagex_quality PUBLIC cagex_mesh Eigen3::Eigen PRIVATE TBB::tbb)
cagex_target_defaults(cagex_quality)
