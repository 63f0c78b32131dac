# lib/core: namespace cagex, geometry on Eigen matrices. No VTK, no Qt.
# It is split into a few static libraries, one per topic, so that each can be
# built and tested on its own; cagex_core links them all.
#
#   cagex_mesh      mesh type, errors, file formats, validation       (mesh.cmake)
#   cagex_coords    Mean Value, Green, Harmonic cage coordinates       (coords.cmake)
#   cagex_detail    Laplacians, detail optimisation, interpolation     (detail.cmake)
#   cagex_quality   curvature, distortion, error measures              (quality.cmake)
#   cagex_pipeline  alignment, cages, cage fit, transfer, the run      (pipeline.cmake)

add_library(cagex_mesh STATIC src/mesh.cpp src/error.cpp src/memory.cpp)
target_include_directories(cagex_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cagex_mesh PUBLIC Eigen3::Eigen)
cagex_target_defaults(cagex_mesh)

foreach(fragment mesh coords detail quality pipeline)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${fragment}.cmake)
endforeach()

add_library(cagex_core INTERFACE)
target_link_libraries(cagex_core INTERFACE cagex_mesh cagex_coords cagex_detail cagex_quality cagex_pipeline)
