// Skinning weights from the parts' distance fields and linear-blend skinning.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "cagex/mesh/error.h"
#include "cagex/examples.h"
#include "internal.h"

namespace cagex::examples {


Eigen::MatrixXd skinning_weights(const CreatureSpec& spec, const SurfaceMesh& rest, int smoothing) {
  const int n = rest.num_vertices();
  const int nj = static_cast<int>(spec.skeleton.joints.size());
  // The falloff is relative to the creature's size, so the blend zone at a
  // joint spans a few edge lengths whatever the units.
  const double falloff = 0.012 * bounding_box_diagonal(rest.V);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, nj);
  std::vector<double> d(spec.parts.size());
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = rest.V.row(i).transpose();
    double dmin = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < spec.parts.size(); ++k) {
      d[k] = part_distance(spec, spec.parts[k], p);
      dmin = std::min(dmin, d[k]);
    }
    for (std::size_t k = 0; k < spec.parts.size(); ++k)
      W(i, spec.parts[k].bound) += std::exp(-(d[k] - dmin) / falloff);
    W.row(i) /= W.row(i).sum();
  }
  // Jacobi smoothing over the edges: W <- (W + mean of neighbours) / 2.
  if (smoothing > 0) {
    const Eigen::MatrixX2i edges = mesh_edges(rest);
    std::vector<int> degree(n, 0);
    for (Eigen::Index e = 0; e < edges.rows(); ++e) {
      ++degree[edges(e, 0)];
      ++degree[edges(e, 1)];
    }
    Eigen::MatrixXd sum(n, nj);
    for (int it = 0; it < smoothing; ++it) {
      sum.setZero();
      for (Eigen::Index e = 0; e < edges.rows(); ++e) {
        sum.row(edges(e, 0)) += W.row(edges(e, 1));
        sum.row(edges(e, 1)) += W.row(edges(e, 0));
      }
      for (int i = 0; i < n; ++i)
        if (degree[i] > 0) W.row(i) = 0.5 * (W.row(i) + sum.row(i) / degree[i]);
    }
  }
  // Drop negligible weights (smaller files to reason about, same pose).
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < nj; ++j)
      if (W(i, j) < 1e-6) W(i, j) = 0.0;
    W.row(i) /= W.row(i).sum();
  }
  return W;
}

std::vector<Eigen::Matrix4d> joint_transforms(const Skeleton& skeleton, const Pose& pose) {
  std::vector<Eigen::Matrix4d> G(skeleton.joints.size(), Eigen::Matrix4d::Identity());
  for (const auto& [name, rotation] : pose)
    if (skeleton.find(name) < 0)
      throw Error(ErrorKind::InvalidArgument, "pose: joint '" + name + "' is not in the skeleton");
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
    const auto it = pose.find(joint.name);
    if (it != pose.end() && it->second.angle != 0.0) {
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(it->second.angle, it->second.axis.normalized()).toRotationMatrix();
      local.topLeftCorner<3, 3>() = R;
      local.topRightCorner<3, 1>() = joint.rest - R * joint.rest;  // rotate about the joint
    }
    if (joint.parent >= static_cast<int>(j))
      throw Error(ErrorKind::InvalidArgument, "skeleton: joint '" + joint.name + "' comes before its parent");
    G[j] = joint.parent < 0 ? local : Eigen::Matrix4d(G[joint.parent] * local);
  }
  return G;
}

Eigen::MatrixX3d linear_blend_skinning(const Eigen::MatrixX3d& V, const Eigen::MatrixXd& W,
                                       const std::vector<Eigen::Matrix4d>& transforms) {
  if (W.rows() != V.rows() || W.cols() != static_cast<Eigen::Index>(transforms.size()))
    throw Error(ErrorKind::InvalidArgument, "linear_blend_skinning: W is " + std::to_string(W.rows()) +
                                                " x " + std::to_string(W.cols()) + ", expected " +
                                                std::to_string(V.rows()) + " x " +
                                                std::to_string(transforms.size()));
  Eigen::MatrixX3d out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
    for (Eigen::Index j = 0; j < W.cols(); ++j)
      if (W(i, j) != 0.0) M += W(i, j) * transforms[j];
    const Eigen::Vector4d x(V(i, 0), V(i, 1), V(i, 2), 1.0);
    out.row(i) = (M * x).head<3>().transpose();
  }
  return out;
}

}  // namespace cagex::examples
