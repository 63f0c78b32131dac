// Inverted faces of a deformed mesh (paper Fig. 18's failure case): one
// measure for the transfer check, the detail optimisation, the distortion
// colour map and the report.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

// Vector area of a polygon face (Newell's method): its norm is the area, its
// direction the normal, also for non-planar polygons. V  #V by 3 positions.
Eigen::Vector3d face_vector_area(const Eigen::MatrixX3d& V, FaceRef face);

// Faces of mesh turned over by moving its vertices from mesh.V to V1 (#V by 3):
// - folded: the face's normal at V1 points against its rest normal carried by
//   the best rotation (Kabsch) of the face's vertex neighbourhood (every
//   vertex of every face touching it) from mesh.V to V1. Rigid motions of the
//   whole mesh or of a part (a limb swung by 120 degrees about a joint) and
//   smooth bending flag nothing; a face folded over its neighbours is flagged.
// - inside out: every face of a closed component (each edge used once in each
//   direction) whose signed volume changes sign, e.g. a mirrored component.
//   A mirror of an open flat sheet is the same map of its points as turning
//   the sheet over, a rotation, and is not flagged.
// Degenerate faces (area below 1e-14 of the squared bounding-box diagonal,
// at rest or deformed) have no orientation and are not counted as folded.
// Returns the sorted face indices. Throws Error(Mismatch) when V1 does not
// have one row per vertex of mesh.
std::vector<int> inverted_faces(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V1);

}  // namespace cagex
