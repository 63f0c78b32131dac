// Private to cagex_shape: what interpolation.cpp (linear path, dispatch,
// measures), arap_path.cpp (the as-rigid-as-possible path) and
// geodesic_path.cpp (the shape-space geodesic) share.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"
#include "cagex/shape/interpolation.h"

#include <tbb/parallel_for.h>

namespace cagex::interpolation_internal {


using Clock = std::chrono::steady_clock;

inline double frame_time(int i, int n) { return static_cast<double>(i) / static_cast<double>(n + 1); }

// Frames per batch of the loops over frames: cancellation is polled between
// batches, on the calling thread (Progress need not be thread-safe), and the
// Arap solve's right-hand sides are built and solved one batch at a time.
constexpr int kFrameBatch = 64;

// body(i) for every frame i in [begin, end), in parallel within each batch of
// kFrameBatch frames; Error(Cancelled) between batches. The bodies write
// disjoint per-frame results, so the batching does not change them.
template <class Body>
void for_frames(int begin, int end, const Progress* progress, const char* stage, const Body& body) {
  for (int first = begin; first < end; first += kFrameBatch) {
    check_cancelled(progress, stage);
    tbb::parallel_for(first, std::min(end, first + kFrameBatch), body);
  }
}

// P0, n frames on the segment to P1, P1.
std::vector<Eigen::MatrixX3d> linear_path(const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1, int n,
                                          const Progress* progress);

// arap_path.cpp
std::vector<Eigen::MatrixX3d> arap_path(const SurfaceMesh& mesh, const Eigen::MatrixX3d& P0,
                                        const Eigen::MatrixX3d& P1, int n, Progress* progress);

// geodesic_path.cpp
double path_energy_impl(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                        const std::vector<Eigen::MatrixX3d>& frames, double lambda, bool midpoint,
                        const Progress* progress = nullptr);
Eigen::VectorXd edge_weights(const Eigen::MatrixX2i& E, const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1);
double mean_edge_length(const Eigen::MatrixX2i& E, const Eigen::MatrixX3d& V);
std::vector<Eigen::Matrix3d> fit_vertex_rotations(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                                                  const std::vector<Eigen::MatrixX3d>& frames,
                                                  const Progress* progress);
class RotatedTimeKroneckerPreconditioner;
struct PreconditionerDeleter {
  void operator()(RotatedTimeKroneckerPreconditioner* p) const;
};
using Preconditioner = std::unique_ptr<RotatedTimeKroneckerPreconditioner, PreconditionerDeleter>;
Preconditioner geodesic_preconditioner(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight,
                                       const Eigen::MatrixX3d& P0, double lambda, int n,
                                       const InterpolationOptions& options);
void geodesic_refine(const Eigen::MatrixX2i& E, const Eigen::VectorXd& weight, double lambda,
                     std::vector<Eigen::MatrixX3d>& frames, const InterpolationOptions& options,
                     RotatedTimeKroneckerPreconditioner* preconditioner_ptr, std::vector<Eigen::Matrix3d> rotations,
                     InterpolationResult& result, Progress* progress);

}  // namespace cagex::interpolation_internal
