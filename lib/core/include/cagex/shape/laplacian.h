// Discrete Laplacians of polygon surface meshes (triangles, quads, mixed;
// open boundaries and several components allowed).
//
// Sign convention: (L x)_v = (weighted mean of the neighbours of v) - x_v, so
// on a convex bump (L x)_v points inwards, against the outward normal.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "cagex/mesh/mesh.h"

namespace cagex {

// Symmetric positive semi-definite stiffness ("cotangent") matrix S, #V by #V:
// x^T S x = sum over faces of the Dirichlet energy of the piecewise-linear
// interpolation. Triangles: S_ij = -(cot a_ij + cot b_ij) / 2 (Pinkall and
// Polthier 1993). Polygons (any face with more than 3 corners): the polygon
// Laplacian of Bunge, Herholz, Kazhdan, Botsch 2020, "Polygon Laplacian Made
// Simple": one virtual vertex per polygon, x_f = sum_i w_i x_i with the affine
// weights that minimise the sum of squared fan-triangle areas (their Eq. 3),
// cotangent stiffness of the refined triangle fan, then S = P^T S_fan P with
// the prolongation P (their Eq. 6). Triangles of zero area contribute nothing.
// V  #V by 3 positions used for the weights (usually mesh.V).
Eigen::SparseMatrix<double> stiffness_matrix(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V);
inline Eigen::SparseMatrix<double> stiffness_matrix(const SurfaceMesh& mesh) {
  return stiffness_matrix(mesh, mesh.V);
}

struct LaplacianOptions {
  // Off-diagonal weights -S_ij are clamped to at least this fraction of the
  // row's mean absolute weight (negative cotangent weights of obtuse
  // triangles become small positive ones), so that every row is a convex
  // combination of neighbours.
  double clamp_fraction = 1e-3;
};

// Row-normalised Laplacian, #V by #V: L_vv = -1 and L_vj = w_vj / sum_j w_vj
// with the clamped weights w of stiffness_matrix (cotangent for triangles,
// Bunge et al. 2020 for polygons). Rows sum to zero, so translations are in
// the null space; L is scale invariant (L(s x) = s L x). A vertex whose
// weights all vanish (fully degenerate neighbourhood) falls back to uniform
// weights over its mesh neighbours; an isolated vertex gets an all-zero row.
Eigen::SparseMatrix<double> row_normalized_laplacian(const SurfaceMesh& mesh,
                                                     const LaplacianOptions& options = {});

// Per-vertex normals, #V by 3, unit length (zero for isolated vertices): sum
// of the (fan-triangle) area vectors of the faces around each vertex.
Eigen::MatrixX3d vertex_normals(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V);

}  // namespace cagex
