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

// The fold verdicts of some faces only (faces: sorted indices), judged on the
// submesh of the faces that share a corner with them: a face's fold test
// depends on its vertex neighbourhood alone, so the verdict is the whole
// mesh's (the inside-out test of closed components does not apply to a
// piece). For local repairs that move a few vertices. vertex_faces (the
// faces of every vertex), when given, keeps the work local; else the faces
// are scanned once. Returns one 0/1 per face of `faces`.
std::vector<char> inverted_among(const SurfaceMesh& mesh, const std::vector<int>& faces,
                                 const Eigen::MatrixX3d& V1,
                                 const std::vector<std::vector<int>>* vertex_faces = nullptr);

}  // namespace cagex
