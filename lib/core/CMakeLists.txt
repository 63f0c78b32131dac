# lib/core: namespace cagex, geometry on Eigen matrices. No VTK, no Qt.
# One static library per stage, one folder each (src/<stage>/ with its
# CMakeLists.txt, public headers under include/cagex/<stage>/), each built and
# tested on its own; cagex_core links them all. Dependencies point down:
#
#   cagex_mesh         mesh type, errors, progress, file formats, validation, shapes
#   cagex_quality      curvature, distortion, folds, error measures        -> mesh
#   cagex_coordinates  Mean Value, Green, Harmonic cage coordinates        -> mesh
#   cagex_cage         cage builder, CGAL checks, cage files               -> coordinates
#   cagex_fit          alignment, cage fit, transfer (paper 3.1-3.2)       -> cage, quality
#   cagex_shape        Laplacians, detail optimisation, interpolation,
#                      shape-preserving refinement                         -> mesh, quality
#   cagex_pipeline     the parameter table, the whole run, local cages, sequences, project files -> all
#   cagex_export       glTF and mesh-sequence export of animations         -> mesh, shape
foreach(stage mesh quality coordinates cage fit shape pipeline export)
  add_subdirectory(src/${stage})
endforeach()

add_library(cagex_core INTERFACE)
target_link_libraries(cagex_core INTERFACE
  cagex_mesh cagex_quality cagex_coordinates cagex_cage cagex_fit cagex_shape cagex_pipeline
  cagex_export)
