// Dispatch, parallel evaluation over points, and the deformation (paper Eq. 1-3).
#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "cage_geometry.h"
#include "coords_batch.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/error.h"

namespace cagex {

const char* to_string(CoordinateKind kind) { return enum_name(kCoordinateKindNames, kind); }
CoordinateKind coordinate_kind_from_string(const std::string& s) {
  return enum_from_name(kCoordinateKindNames, s, "coordinate kind");
}

namespace coords_internal {

namespace {

// One arena per concurrency, kept for the life of the process: creating an
// arena per call (and waking its workers into it) cost more than the whole
// evaluation of a small model (horse with an 8-vertex cage, about 1 ms).
// task_arena::execute may be called from several threads at once. The map
// is never destroyed (no arena outlives TBB's own globals at exit).
tbb::task_arena& shared_arena(int concurrency) {
  static std::mutex mutex;
  static auto* arenas = new std::map<int, std::unique_ptr<tbb::task_arena>>();
  std::lock_guard<std::mutex> lock(mutex);
  auto& arena = (*arenas)[concurrency];
  if (!arena) arena = std::make_unique<tbb::task_arena>(concurrency);
  return *arena;
}

}  // namespace

void parallel_over_points(int n, int threads, Progress* progress, const char* stage,
                          const std::function<void(int, int)>& body) {
  if (threads < 0) {
    throw Error(ErrorKind::InvalidArgument,
                std::string(stage) + ": threads must be >= 0, got " + std::to_string(threads));
  }
  const int concurrency = threads > 0 ? threads : tbb::info::default_concurrency();
  tbb::task_arena& arena = shared_arena(concurrency);
  // Batches between which progress is reported and cancellation polled (the
  // Progress object is only called from this thread).
  const int batches = progress ? std::min(n, 20) : 1;
  for (int b = 0; b < batches; ++b) {
    const int begin = static_cast<int>(static_cast<long>(n) * b / batches);
    const int end = static_cast<int>(static_cast<long>(n) * (b + 1) / batches);
    check_cancelled(progress, stage);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<int>(begin, end, 64),
                        [&](const tbb::blocked_range<int>& range) { body(range.begin(), range.end()); });
    });
    report(progress, stage, static_cast<double>(end) / std::max(n, 1));
  }
  check_cancelled(progress, stage);
}

}  // namespace coords_internal

namespace {

Eigen::MatrixX3d unit_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Eigen::MatrixX3d N(F.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a);
    N.row(f) = n / n.norm();
  }
  return N;
}

// Asks the kernel to back a large, not yet touched output matrix with 2 MiB
// pages. On the benchmark machine (a VM) a 4 KiB page fault costs about
// 15 us, so first-touch faults took longer than the coordinates themselves for
// the elephant with a 162-vertex cage (55 MB phi: 240 ms of faults); with huge
// pages 4 ms. Only whole 2 MiB blocks inside the matrix are advised; the call
// is a hint (failure is harmless) and does not change the memory's contents.
void advise_huge_pages(double* data, std::size_t count) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t last = first + count * sizeof(double);
  if (count * sizeof(double) < 2 * kHuge) return;
  const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1), end = last & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)count;
#endif
}

void check_points(const Eigen::MatrixX3d& P) {
  for (int p = 0; p < P.rows(); ++p) {
    if (!P.row(p).allFinite()) {
      throw Error(ErrorKind::NonFinite, "points: point " + std::to_string(p) + " is not finite");
    }
  }
}

}  // namespace

CageCoordinates compute_coordinates(CoordinateKind kind, const Eigen::MatrixX3d& P,
                                    const Cage& cage, const CoordinateOptions& options,
                                    Progress* progress) {
  check_cage(cage);
  check_points(P);
  if (kind == CoordinateKind::Harmonic) {
    return coords_internal::harmonic_coordinates(P, cage, options, progress);
  }
  const coords_internal::CageGeometry g = coords_internal::make_cage_geometry(cage);
  const int n = static_cast<int>(P.rows());
  CageCoordinates out;
  out.kind = kind;
  out.rest_face_normals = unit_normals(cage.V, cage.F);
  out.phi.resize(n, g.num_vertices);
  out.psi.resize(n, kind == CoordinateKind::Green ? g.num_faces : 0);
  advise_huge_pages(out.phi.data(), static_cast<std::size_t>(out.phi.size()));
  advise_huge_pages(out.psi.data(), static_cast<std::size_t>(out.psi.size()));
  std::vector<char> is_outside(n, 0);
  // Batches of kBatch points (SIMD lanes, coords_batch.h) written straight
  // into the column-major phi / psi; parallel chunks are whole batches, so
  // only the last batch of all is partly filled. Points on or near the
  // surface (and, for Green, outside) are redone by the per-point code.
  constexpr int W = coords_internal::kBatch;
  const coords_internal::BatchIsa isa = coords_internal::best_batch_isa();
  const int num_batches = (n + W - 1) / W;
  const bool green = kind == CoordinateKind::Green;
  coords_internal::parallel_over_points(
      num_batches, options.threads, progress, green ? "green coordinates" : "mean value coordinates",
      [&](int b_begin, int b_end) {
        coords_internal::Scratch s(g);
        coords_internal::BatchScratch bs(g);
        const int nf = g.num_faces;
        const int begin = b_begin * W, end = std::min(n, b_end * W);
        double X[3 * W], winding[W];
        for (int p0 = begin; p0 < end; p0 += W) {
          const int lanes = std::min(W, end - p0);
          for (int l = 0; l < W; ++l) {
            const int q = p0 + std::min(l, lanes - 1);  // a short batch repeats its last point
            for (int k = 0; k < 3; ++k) X[k * W + l] = P(q, k);
          }
          double* phi_out = out.phi.data() + p0;
          const unsigned scalar_lanes =
              green ? coords_internal::green_batch(g, X, bs, phi_out, out.psi.data() + p0, n, lanes,
                                                   winding, isa)
                    : coords_internal::mean_value_batch(g, X, bs, phi_out, n, lanes, winding, isa);
          for (int l = 0; l < lanes; ++l) {
            const int p = p0 + l;
            if (scalar_lanes & (1u << l)) {
              const coords_internal::Vec3 x{X[l], X[W + l], X[2 * W + l]};
              if (!green) {
                winding[l] = coords_internal::mean_value_point(g, x, s, out.phi.data() + p, n);
              } else if (coords_internal::green_point(g, x, s, out.phi.data() + p,
                                                      out.psi.data() + p, n) < 0.5) {
                // Outside the cage Green's identity gives 0, not x: use mean value
                // coordinates (affine-exact, smooth) there, psi = 0, and report it.
                winding[l] = 0;
                coords_internal::mean_value_point(g, x, s, out.phi.data() + p, n);
                for (int f = 0; f < nf; ++f) out.psi(p, f) = 0;
              } else {
                winding[l] = 1;
              }
            }
            is_outside[p] = winding[l] < 0.5;
          }
        }
      });
  for (int p = 0; p < n; ++p) {
    if (is_outside[p]) out.outside.push_back(p);
  }
  return out;
}

Eigen::MatrixX3d green_scaled_normals(const Cage& rest_cage, const Eigen::MatrixX3d& deformed_V) {
  if (deformed_V.rows() != rest_cage.V.rows()) {
    throw Error(ErrorKind::Mismatch, "deformed cage: " + std::to_string(deformed_V.rows()) +
                                         " vertices, the rest cage has " +
                                         std::to_string(rest_cage.V.rows()));
  }
  const Eigen::MatrixX3i& F = rest_cage.F;
  Eigen::MatrixX3d SN(F.rows(), 3);
  for (int f = 0; f < F.rows(); ++f) {
    auto edge = [&](const Eigen::MatrixX3d& V, int k) -> Eigen::Vector3d {
      return (V.row(F(f, k)) - V.row(F(f, 0))).transpose();
    };
    Eigen::Vector3d sn;
    if (!green_scaled_normal(edge(rest_cage.V, 1), edge(rest_cage.V, 2), edge(deformed_V, 1), edge(deformed_V, 2),
                             sn)) {
      throw Error(ErrorKind::NumericalFailure,
                  "deformed cage: face " + std::to_string(f) + " is degenerate (zero area)");
    }
    SN.row(f) = sn.transpose();
  }
  return SN;
}

bool green_scaled_normal(const Eigen::Vector3d& u, const Eigen::Vector3d& v, const Eigen::Vector3d& ud,
                         const Eigen::Vector3d& vd, Eigen::Vector3d& sn) {
  // Lipman et al. 2008, Sec. 4.1: s = sqrt(|u'|^2 |v|^2 - 2 (u'.v')(u.v) + |v'|^2 |u|^2)
  // / (sqrt(8) area), u, v the edge vectors of the rest face, u', v' deformed.
  const double area = 0.5 * u.cross(v).norm();
  const double s =
      std::sqrt(std::max(0.0, ud.squaredNorm() * v.squaredNorm() - 2.0 * ud.dot(vd) * u.dot(v) +
                                  vd.squaredNorm() * u.squaredNorm())) /
      (std::sqrt(8.0) * area);
  const Eigen::Vector3d n = ud.cross(vd);
  const double len = n.norm();
  if (!(len > 0)) {
    sn.setZero();
    return false;
  }
  sn = s * n / len;
  return true;
}

Eigen::MatrixX3d deform(const CageCoordinates& coords, const Cage& rest_cage,
                        const Eigen::MatrixX3d& deformed_V) {
  if (coords.phi.cols() != deformed_V.rows()) {
    throw Error(ErrorKind::Mismatch, "deformed cage: " + std::to_string(deformed_V.rows()) +
                                         " vertices, the coordinates have " +
                                         std::to_string(coords.phi.cols()) + " columns");
  }
  // Row blocks in parallel: each block's product packs only its own rows of
  // phi (in cache), where one product of the whole matrix would copy all of
  // it first; a sequence (pipeline/sequence.h) pays this once per frame.
  const bool green = coords.kind == CoordinateKind::Green && coords.psi.cols() > 0;
  const Eigen::MatrixX3d face_term = green ? green_scaled_normals(rest_cage, deformed_V) : Eigen::MatrixX3d();
  const Eigen::Index n = coords.phi.rows();
  constexpr Eigen::Index kBlock = 1024;
  Eigen::MatrixX3d out(n, 3);
  tbb::parallel_for(Eigen::Index(0), (n + kBlock - 1) / kBlock, [&](Eigen::Index k) {
    const Eigen::Index begin = k * kBlock, rows = std::min(n, begin + kBlock) - begin;
    out.middleRows(begin, rows).noalias() = coords.phi.middleRows(begin, rows) * deformed_V;
    if (green) out.middleRows(begin, rows).noalias() += coords.psi.middleRows(begin, rows) * face_term;
  });
  return out;
}

Eigen::VectorXd winding_numbers(const Eigen::MatrixX3d& P, const Cage& cage, int threads) {
  check_cage(cage);
  const coords_internal::CageGeometry g = coords_internal::make_cage_geometry(cage);
  const int n = static_cast<int>(P.rows());
  Eigen::VectorXd w(n);
  coords_internal::parallel_over_points(n, threads, nullptr, "winding numbers", [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const coords_internal::Vec3 x{P(p, 0), P(p, 1), P(p, 2)};
      double total = 0;
      for (int f = 0; f < g.num_faces; ++f) {
        const auto& face = g.faces[f];
        const coords_internal::Vec3 a0 = g.vertices[face[0]] - x, a1 = g.vertices[face[1]] - x,
                           a2 = g.vertices[face[2]] - x;
        const double r0 = std::sqrt(dot(a0, a0)), r1 = std::sqrt(dot(a1, a1)),
                     r2 = std::sqrt(dot(a2, a2));
        const double D = dot(a0, cross(a1, a2));
        total += 2.0 * std::atan2(D, r0 * r1 * r2 + dot(a0, a1) * r2 + dot(a0, a2) * r1 +
                                         dot(a1, a2) * r0);
      }
      w[p] = total / (4.0 * M_PI);
    }
  });
  return w;
}

}  // namespace cagex
