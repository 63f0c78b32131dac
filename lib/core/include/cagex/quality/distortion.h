// Distortion of a deformed mesh against its rest mesh (same vertex count and
// faces, e.g. T1 or T_op against T0, or S1 against S0), and error to a
// reference mesh. Every function throws Error(Mismatch) when the two meshes do
// not share their faces / vertex count, naming both sizes.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

// #F per polygon face: log2(area_deformed / area_rest); 0 = area kept,
// +1 = doubled, -1 = halved. Degenerate rest faces (area below 1e-14 of the
// squared bbox diagonal) get 0.
Eigen::VectorXd face_area_log2_ratio(const SurfaceMesh& rest, const SurfaceMesh& deformed);

// A band of area change, face by face, for positions Y of the rest mesh's
// vertices: log2_ratio(Y, f) is face_area_log2_ratio's value of face f, and
// excess(Y, f) = max(0, |log2_ratio| - band), its distance out of +-band.
// cost(Y, faces): sum over the faces out of the band of 1 + excess (a face
// out of it counts 1 and its distance). Shared by the refinement's area
// repair and Eq. 5's area guard; the rest mesh must outlive it.
class AreaBand {
 public:
  AreaBand(const SurfaceMesh& rest, double band);
  double band() const { return band_; }
  double log2_ratio(const Eigen::MatrixX3d& Y, int f) const;
  double excess(const Eigen::MatrixX3d& Y, int f) const;
  double cost(const Eigen::MatrixX3d& Y, const std::vector<int>& faces) const;

 private:
  const SurfaceMesh& rest_;
  double band_, tiny_;
  std::vector<double> rest_area_;
};

// #F per polygon face: conformal (angle) distortion sigma_1 / sigma_2 >= 1 of
// the per-triangle deformation gradient J (3 by 2, from the rest triangle's
// own 2D frame to the deformed triangle), 1 = angles kept (rotation plus
// uniform scale). A polygon face gets the area-weighted mean over its fan
// triangles. Degenerate triangles are skipped (face value 1 if all are).
Eigen::VectorXd conformal_distortion(const SurfaceMesh& rest, const SurfaceMesh& deformed);

struct EdgeLengthChange {
  Eigen::MatrixX2i edges;   // #E by 2 (see mesh_edges)
  Eigen::VectorXd per_edge; // #E relative change l_deformed / l_rest - 1
  // #V per vertex: the incident edge change of largest magnitude (signed), so
  // a colour map shows the worst stretch or shrink around each vertex.
  Eigen::VectorXd per_vertex;
};
EdgeLengthChange edge_length_change(const SurfaceMesh& rest, const SurfaceMesh& deformed);

// Faces turned over from rest to deformed: the same measure as
// inverted_faces(rest, deformed.V) in folds.h (folds against the rotated
// vertex neighbourhood, and closed components turned inside out), for two
// meshes that must share their faces. Rigid motions of the whole mesh or of
// a limb and smooth bending flag nothing. Returns the sorted face indices.
std::vector<int> folded_faces(const SurfaceMesh& rest, const SurfaceMesh& deformed);

// Per vertex ||x_v - r_v|| / bbox_diagonal(reference), for two vertex sets in
// the same order (V and reference #V by 3). Throws Error(Mismatch) on
// differing counts and Error(InvalidArgument) on a reference of zero size.
Eigen::VectorXd vertex_reference_error(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference);

// The error of a result against a known answer as one set of numbers (the
// metrics, the window's comparison and the report all use this): the RMS and
// the maximum of vertex_reference_error, and the RMS after removing the mean
// offset (for answers that are translated as a whole, e.g. a pinned vertex).
struct ReferenceError {
  double rms = 0.0;
  double max = 0.0;
  double rms_offset_removed = 0.0;
};
// Same errors as vertex_reference_error.
ReferenceError reference_error(const Eigen::MatrixX3d& V, const Eigen::MatrixX3d& reference);

}  // namespace cagex
