// Shape-space interpolation: linear, as-rigid-as-possible and the geodesic of
// Kilian, Mitra, Pottmann 2007 (see interpolation.h).
#include "cagex/shape/interpolation.h"

#include "interpolation_internal.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <unsupported/Eigen/FFT>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/rotation.h"
#include "cagex/shape/laplacian.h"
#include "sparse_cholesky.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

namespace cagex {
using namespace interpolation_internal;

namespace interpolation_internal {

std::vector<Eigen::MatrixX3d> linear_path(const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1, int n,
                                          const Progress* progress) {
  std::vector<Eigen::MatrixX3d> frames(n + 2);
  frames.front() = P0;
  frames.back() = P1;
  for (int i = 1; i <= n; ++i) {
    if (i % kFrameBatch == 0) check_cancelled(progress, "interpolation");
    const double t = frame_time(i, n);
    frames[i] = (1.0 - t) * P0 + t * P1;
  }
  return frames;
}

}  // namespace interpolation_internal

namespace {

// Umeyama 1991 similarity P1 ~ s R P0 + t, and its blend along the path.
struct Similarity {
  double s = 1;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();  // centroid and its image
  // x -> s^t R(t) (x - c0) + c0 + t (c1 - c0)
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& X, double t) const {
    const Eigen::Matrix3d M = std::pow(s, t) * Eigen::Quaterniond::Identity().slerp(t, q).toRotationMatrix();
    const Eigen::RowVector3d shift = (c0 + t * (c1 - c0)).transpose();
    return ((X.rowwise() - c0.transpose()) * M.transpose()).rowwise() + shift;
  }
};

Similarity fit_similarity(const Eigen::MatrixX3d& P0, const Eigen::MatrixX3d& P1) {
  Similarity sim;
  if (P0.rows() < 3) return sim;
  const Eigen::Matrix4d T = Eigen::umeyama(P0.transpose(), P1.transpose(), true);
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  const double s = std::cbrt(sR.determinant());
  if (!(s > 0) || !std::isfinite(s)) return sim;
  sim.s = s;
  sim.q = Eigen::Quaterniond(Eigen::Matrix3d(sR / s));
  sim.q.normalize();
  if (sim.q.w() < 0) sim.q.coeffs() *= -1;
  sim.c0 = P0.colwise().mean().transpose();
  sim.c1 = sR * sim.c0 + T.topRightCorner<3, 1>();
  return sim;
}

// edge_length_deviation(), polling cancellation every batch of frames.
EdgeLengthDeviation length_deviation(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames,
                                     const Progress* progress) {
  EdgeLengthDeviation dev;
  if (frames.size() < 2) return dev;
  const Eigen::MatrixX2i E = mesh_edges(mesh);
  const int n = static_cast<int>(frames.size()) - 2;
  auto lengths = [&E](const Eigen::MatrixX3d& X) {
    Eigen::VectorXd l(E.rows());
    for (int e = 0; e < E.rows(); ++e) l(e) = (X.row(E(e, 0)) - X.row(E(e, 1))).norm();
    return l;
  };
  const Eigen::VectorXd l0 = lengths(frames.front()), l1 = lengths(frames.back());
  double sum = 0;
  long count = 0;
  for (int i = 0; i <= n + 1; ++i) {
    if (i % kFrameBatch == 0) check_cancelled(progress, "interpolation");
    const double t = frame_time(i, n);
    const Eigen::VectorXd li = lengths(frames[i]);
    for (int e = 0; e < E.rows(); ++e) {
      const double target = (1.0 - t) * l0(e) + t * l1(e);
      if (!(target > 0)) continue;
      const double d = std::abs(li(e) - target) / target;
      dev.max = std::max(dev.max, d);
      sum += d;
      ++count;
    }
  }
  dev.mean = count ? sum / static_cast<double>(count) : 0.0;
  return dev;
}

// MemAvailable of /proc/meminfo in bytes; 0 when it cannot be read.
std::size_t available_memory() {
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  unsigned long long kib = 0;
  while (meminfo >> key >> kib) {
    if (key == "MemAvailable:") return static_cast<std::size_t>(kib) * 1024;
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

std::string mebibytes(std::size_t bytes) {
  std::ostringstream s;
  s << (bytes + (std::size_t(1) << 19)) / (std::size_t(1) << 20) << " MiB";
  return s.str();
}

// Refuses a call whose estimated memory exceeds options.memory_limit (or,
// for 0, what the machine has available), before anything is allocated.
void check_memory(const SurfaceMesh& P0, const InterpolationOptions& options) {
  const int triangles = std::max(0, P0.num_corners() - 2 * P0.num_faces());
  const std::size_t need = interpolation_memory_estimate(P0.num_vertices(), triangles, options);
  const std::size_t limit = options.memory_limit ? options.memory_limit : available_memory();
  if (limit == 0 || need <= limit) return;
  throw Error(ErrorKind::InvalidArgument,
              "interpolate: interpolation.frames = " + std::to_string(options.frames) + " needs about " +
                  mebibytes(need) + " (estimate for " + to_string(options.method) + " on " +
                  std::to_string(P0.num_vertices()) + " vertices), more than " +
                  (options.memory_limit ? "the memory limit of " + mebibytes(limit)
                                        : "the " + mebibytes(limit) + " of memory available (MemAvailable)") +
                  "; use fewer frames");
}

}  // namespace

const char* to_string(InterpolationMethod method) { return enum_name(kInterpolationMethodNames, method); }
InterpolationMethod interpolation_method_from_string(const std::string& s) {
  return enum_from_name(kInterpolationMethodNames, s, "interpolation method");
}

double path_energy(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames, double l2_weight,
                   PathMetric metric_at) {
  if (frames.empty()) return 0.0;
  const Eigen::MatrixX2i E = mesh_edges(mesh, true);
  const double h = mean_edge_length(E, frames.front());
  return path_energy_impl(E, edge_weights(E, frames.front(), frames.back()), frames,
                          h > 0 ? l2_weight / (h * h) : l2_weight, metric_at == PathMetric::Midpoint);
}

EdgeLengthDeviation edge_length_deviation(const SurfaceMesh& mesh, const std::vector<Eigen::MatrixX3d>& frames) {
  return length_deviation(mesh, frames, nullptr);
}

std::size_t interpolation_memory_estimate(int vertices, int triangles, const InterpolationOptions& options) {
  const double V = std::max(vertices, 0), T = std::max(triangles, 0), n = std::max(options.frames, 0);
  const double E = 1.5 * T + V;          // edges with the quads' diagonals; open meshes have fewer than T + V
  const double frame = 24.0 * V;         // one V by 3 frame
  const double path = (n + 2) * frame;   // the result
  const double unknowns = n * frame;     // one vector of the geodesic's 3 V n unknowns
  // Sparse Cholesky factors, assumed 10 times the lower triangle's entries
  // (8-byte value, 4-byte index).
  auto factor = [](double entries) { return 10.0 * 12.0 * entries; };
  const double threads = tbb::this_task_arena::max_concurrency();
  double common = path + 64.0 * E + 48.0 * V;  // edges, weights, lengths
  double work = 0;
  if (options.method != InterpolationMethod::Linear && n > 0) {
    // Arap: per-triangle data and triplets, the cotangent factor, one batch of
    // right-hand sides and solutions, one frame per thread.
    const double batch = std::min(n, double(kFrameBatch));
    work = 136.0 * T + 2.0 * 12 * 16.0 * T + factor(V + E) + 2.0 * batch * frame + threads * frame;
  }
  if (options.method == InterpolationMethod::Geodesic && n > 0 && options.max_iterations > 0) {
    // The preconditioner's factor (3 V by 3 V, 3 x 3 blocks) is built while
    // the Arap path is, then the Gauss-Newton steps need a trial path, six
    // vectors (g, x, r, z, p, J^T J p), 9 V n rotation entries, the
    // preconditioner's three buffers and the solver's two, and a block of the
    // sine transform.
    // The isotropic factor is V by V and needs two more buffers (V by 3 n).
    const double k0 = options.isotropic_preconditioner ? factor(V + E) : factor(6.0 * V + 9.0 * E);
    const double buffers = options.isotropic_preconditioner ? 2.0 : 0.0;
    const double refine = path + (6.0 + 3.0 + 3.0 + 2.0 + buffers) * unknowns + 8.0 * n * std::min(n, 64.0);
    work = std::max(work, refine) + k0;
  }
  const double bytes = common + work;
  return bytes >= double(std::numeric_limits<std::size_t>::max()) ? std::numeric_limits<std::size_t>::max()
                                                                   : static_cast<std::size_t>(bytes);
}

InterpolationResult interpolate(const SurfaceMesh& P0, const Eigen::MatrixX3d& P1,
                                const InterpolationOptions& options, Progress* progress) {
  const auto start = Clock::now();
  const int nv = P0.num_vertices();
  if (P1.rows() != nv)
    throw Error(ErrorKind::Mismatch, "interpolate: P1 has " + std::to_string(P1.rows()) +
                                         " vertices, P0 has " + std::to_string(nv));
  if (options.frames < 0)
    throw Error(ErrorKind::InvalidArgument, "interpolate: frames must be >= 0, got " + std::to_string(options.frames));
  if (!(options.l2_weight > 0))
    throw Error(ErrorKind::InvalidArgument, "interpolate: l2_weight must be positive");
  if (options.max_iterations < 0 || options.cg_max_iterations < 0)
    throw Error(ErrorKind::InvalidArgument, "interpolate: max_iterations and cg_max_iterations must be >= 0");
  if (!(options.preconditioner_damping >= 0) || !std::isfinite(options.preconditioner_damping))
    throw Error(ErrorKind::InvalidArgument, "interpolate: preconditioner_damping must be >= 0, got " +
                                                std::to_string(options.preconditioner_damping));
  check_memory(P0, options);
  const int n = options.frames;
  report(progress, "interpolation", 0.0);

  Similarity sim;
  Eigen::MatrixX3d target = P1;
  if (options.blend_rigid) {
    sim = fit_similarity(P0.V, P1);
    // P1 with the similarity taken out: s R (x - c0) + c1 = P1  =>  x = R^T (P1 - c1) / s + c0.
    const Eigen::Matrix3d R = sim.q.toRotationMatrix();
    target = (((P1.rowwise() - sim.c1.transpose()) * R) / sim.s).rowwise() + sim.c0.transpose();
  }

  InterpolationResult result;
  const Eigen::MatrixX2i E = mesh_edges(P0, true);
  const double h = mean_edge_length(E, P0.V);
  const double lambda = h > 0 ? options.l2_weight / (h * h) : options.l2_weight;
  const Eigen::VectorXd weight = edge_weights(E, P0.V, target);
  // The geodesic's preconditioner depends on P0 only: factorise it on a
  // second core while this thread computes the starting (Arap) path, which
  // is the one that talks to progress.
  Preconditioner preconditioner;
  tbb::task_group tasks;
  if (options.method == InterpolationMethod::Geodesic && n > 0 && options.max_iterations > 0)
    tasks.run([&] {
      const auto t = Clock::now();
      preconditioner = geodesic_preconditioner(E, weight, P0.V, lambda, n, options);
      result.factorizations = 1;
      result.seconds_preconditioner = std::chrono::duration<double>(Clock::now() - t).count();
    });
  const auto start_path = Clock::now();
  try {
    if (options.method == InterpolationMethod::Linear) {
      result.frames = linear_path(P0.V, target, n, progress);
    } else {
      result.frames = arap_path(P0, P0.V, target, n, progress);
    }
  } catch (...) {
    try {
      tasks.wait();
    } catch (...) {
    }
    throw;
  }
  result.seconds_start = std::chrono::duration<double>(Clock::now() - start_path).count();
  // The preconditioner's rotations need the starting path, not its factor:
  // fit them while the factorisation may still run.
  std::vector<Eigen::Matrix3d> rotations;
  double seconds_rotations = 0;
  if (options.method == InterpolationMethod::Geodesic && n > 0 && options.max_iterations > 0) {
    const auto t = Clock::now();
    try {
      rotations = fit_vertex_rotations(E, weight, result.frames, progress);
    } catch (...) {
      try {
        tasks.wait();
      } catch (...) {
      }
      throw;
    }
    seconds_rotations = std::chrono::duration<double>(Clock::now() - t).count();
  }
  tasks.wait();  // rethrows a failed factorisation
  result.seconds_preconditioner += seconds_rotations;
  if (options.method == InterpolationMethod::Geodesic) {
    geodesic_refine(E, weight, lambda, result.frames, options, preconditioner.get(), std::move(rotations), result,
                    progress);
  }
  if (options.blend_rigid)
    for (int i = 1; i <= n; ++i) {
      if (i % kFrameBatch == 0) check_cancelled(progress, "interpolation");
      result.frames[i] = sim.apply(result.frames[i], frame_time(i, n));
    }
  result.frames.front() = P0.V;
  result.frames.back() = P1;  // endpoints exact
  if (options.method != InterpolationMethod::Geodesic) {
    result.energy.push_back(
        path_energy_impl(E, weight, result.frames, lambda, options.metric_at == PathMetric::Midpoint, progress));
  }
  const EdgeLengthDeviation dev = length_deviation(P0, result.frames, progress);
  result.edge_length_deviation_max = dev.max;
  result.edge_length_deviation_mean = dev.mean;
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  report(progress, "interpolation", 1.0);
  return result;
}

}  // namespace cagex
