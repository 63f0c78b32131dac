# cagex_quality: curvature, distortion and error measures with their colour-map
# metadata (pure Eigen; the VTK layer shows them).
add_library(cagex_quality STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/src/quality/curvature.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/quality/distortion.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/quality/quality.cpp)
target_link_libraries(cagex_quality PUBLIC cagex_mesh Eigen3::Eigen)
cagex_target_defaults(cagex_quality)
