// Transfer (paper Eq. 4): T1 = A_t V_C1 (+ B_t S(V_C1) N(V_C1) for GC), and the
// checks of the paper's failure case (Fig. 18): does the deformed cage
// intersect itself, and how many faces of T1 are inverted relative to T0.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/quality/folds.h"  // inverted_faces(mesh, V1): folds and inside-out components
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

// coords_t0  coordinates of the target rest points T0 (M by Nc / M by Fc)
// deformed_V Nc by 3 fitted cage. Returns T1, M by 3, in T0's vertex order.
Eigen::MatrixX3d transfer(const CageCoordinates& coords_t0, const Cage& rest_cage,
                          const Eigen::MatrixX3d& deformed_V);

struct TransferCheck {
  int deformed_cage_self_intersections = 0;  // pairs of intersecting deformed cage triangles
  int inverted_faces = 0;                    // faces of T1 inverted relative to T0 (folds.h)
  int outside_points = 0;                    // target points outside the rest cage
  std::vector<int> inverted;                 // their indices
  // The warnings about folds of T1 (its inverted faces; the deformed cage's
  // self-intersection where it folds them). A run whose refinement leaves
  // no fold reports them in the metrics only: T1 is not its result.
  std::vector<std::string> fold_warnings;
};

// A user's correction of the fitted cage (the window's cage editing): an
// offset added to some vertices of the deformed cage V_C1 before the
// transfer, so that T1 = A_t (V_C1 + D) (+ the Green face term of the
// corrected cage). Recorded in the project file ("cage_correction") and
// applied by run_pipeline, so `cagex run` of a project edited in the window
// gives the window's T1.
struct CageVertexOffset {
  int vertex = 0;                                     // index into the cage's vertices
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // added to its fitted position
};
using CageCorrection = std::vector<CageVertexOffset>;  // each vertex at most once
inline bool operator==(const CageVertexOffset& a, const CageVertexOffset& b) {
  return a.vertex == b.vertex && a.offset == b.offset;
}
inline bool operator!=(const CageVertexOffset& a, const CageVertexOffset& b) { return !(a == b); }

// fitted (Nc by 3) plus the offsets. Throws Error(InvalidArgument) for a
// vertex outside [0, Nc) ("the correction was made on another cage"), one
// listed twice, or an offset that is not finite.
Eigen::MatrixX3d corrected_cage(const Eigen::MatrixX3d& fitted, const CageCorrection& correction);

// The checks are made by pipeline.h's transfer_target (the one transfer
// stage of the command line and the filters).

}  // namespace cagex
