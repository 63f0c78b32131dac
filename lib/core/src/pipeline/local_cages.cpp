// Local cages (local_cages.h): rigid-motion segmentation of the source,
// per-part box cages fitted with the global fit's CageFitter, and the
// partition-of-unity blend on the target.
#include "cagex/pipeline/local_cages.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "cagex/fit/transfer.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/rotation.h"
#include "cagex/shape/laplacian.h"

namespace cagex {

namespace {

struct Motion {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};

std::vector<std::vector<int>> vertex_neighbours(const SurfaceMesh& mesh) {
  std::vector<std::vector<int>> nb(static_cast<std::size_t>(mesh.num_vertices()));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    for (int i = 0; i < face.size; ++i) {
      const int a = face[i], b = face[(i + 1) % face.size];
      nb[a].push_back(b);
      nb[b].push_back(a);
    }
  }
  for (auto& n : nb) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  return nb;
}

// Best rigid motion (Kabsch) taking P.row(i) to Q.row(i) over the indices.
Motion kabsch(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q, const std::vector<int>& idx) {
  Motion m;
  if (idx.empty()) return m;
  Eigen::Vector3d cp = Eigen::Vector3d::Zero(), cq = Eigen::Vector3d::Zero();
  for (int i : idx) cp += P.row(i).transpose(), cq += Q.row(i).transpose();
  cp /= double(idx.size());
  cq /= double(idx.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int i : idx) H += (Q.row(i).transpose() - cq) * (P.row(i).transpose() - cp).transpose();
  if (idx.size() >= 3 && H.norm() > 0) m.R = polar_rotation(H);
  m.t = cq - m.R * cp;
  return m;
}

double diagonal(const Eigen::MatrixX3d& P) {
  if (P.rows() == 0) return 0;
  return (P.colwise().maxCoeff() - P.colwise().minCoeff()).norm();
}

// The box cage: corner i = centre + E diag(half) (+-1, +-1, +-1), bit 0 x,
// bit 1 y, bit 2 z; E right-handed, faces outward and counter-clockwise.
Cage box_cage(const Eigen::Matrix3d& E, const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  Cage c;
  c.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    c.V.row(i) = (E * (centre + half.cwiseProduct(s))).transpose();
  }
  c.F.resize(12, 3);
  c.F << 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2, 6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4,
      7, 6;
  return c;
}

// 0 for depth <= 0 (on or outside the box), 1 for depth >= 1, C1 smoothstep between.
double falloff(double depth) {
  const double x = std::clamp(depth, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

Eigen::MatrixX3d rows_of(const Eigen::MatrixX3d& P, const std::vector<int>& idx) {
  Eigen::MatrixX3d R(static_cast<Eigen::Index>(idx.size()), 3);
  for (std::size_t i = 0; i < idx.size(); ++i) R.row(static_cast<Eigen::Index>(i)) = P.row(idx[i]);
  return R;
}

double rms_distance(const Eigen::MatrixX3d& A, const Eigen::MatrixX3d& B) {
  if (A.rows() == 0) return 0;
  return std::sqrt((A - B).rowwise().squaredNorm().mean());
}

// Nearest row of P to each row of Q, by a uniform grid over P (about two
// points per cell): the same answer as a brute-force search (the smallest
// squared distance, ties to the lowest index), in O(|Q|) cells visited
// instead of |P| |Q| distances (42k x 42k on the elephant).
std::vector<int> nearest_rows(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q) {
  const int np = static_cast<int>(P.rows()), nq = static_cast<int>(Q.rows());
  std::vector<int> out(static_cast<std::size_t>(nq), 0);
  if (np == 0) return out;
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  const Eigen::RowVector3d extent = (hi - lo).cwiseMax(1e-12 * std::max(1.0, (hi - lo).norm()));
  const double volume = extent.prod();
  double h = std::cbrt(2.0 * volume / np);
  if (!(h > 0) || !std::isfinite(h)) h = extent.maxCoeff();
  Eigen::Array3i dims;
  for (int c = 0; c < 3; ++c) dims[c] = std::clamp(static_cast<int>(std::ceil(extent[c] / h)), 1, 1024);
  auto cell_of = [&](const Eigen::RowVector3d& x, int c) {
    return std::clamp(static_cast<int>(std::floor((x[c] - lo[c]) / h)), 0, dims[c] - 1);
  };
  auto index = [&](int i, int j, int k) { return (static_cast<long>(k) * dims[1] + j) * dims[0] + i; };
  const long cells = static_cast<long>(dims[0]) * dims[1] * dims[2];
  std::vector<int> start(static_cast<std::size_t>(cells) + 1, 0), order(static_cast<std::size_t>(np));
  std::vector<long> cell(static_cast<std::size_t>(np));
  for (int v = 0; v < np; ++v) {
    cell[v] = index(cell_of(P.row(v), 0), cell_of(P.row(v), 1), cell_of(P.row(v), 2));
    ++start[static_cast<std::size_t>(cell[v]) + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int v = 0; v < np; ++v) order[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[v])]++)] = v;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, nq), [&](const tbb::blocked_range<int>& r) {
    for (int q = r.begin(); q < r.end(); ++q) {
      const Eigen::RowVector3d x = Q.row(q);
      const int ci = cell_of(x, 0), cj = cell_of(x, 1), ck = cell_of(x, 2);
      double best = std::numeric_limits<double>::infinity();
      int best_v = -1;
      // Rings of cells around x's (clamped) cell; stop when the ring's
      // nearest possible point is farther than the best found.
      for (int ring = 0;; ++ring) {
        bool any_cell = false;
        for (int k = ck - ring; k <= ck + ring; ++k)
          for (int j = cj - ring; j <= cj + ring; ++j)
            for (int i = ci - ring; i <= ci + ring; ++i) {
              if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != ring) continue;
              if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) continue;
              any_cell = true;
              const long c = index(i, j, k);
              for (int s = start[static_cast<std::size_t>(c)]; s < start[static_cast<std::size_t>(c) + 1]; ++s) {
                const int v = order[static_cast<std::size_t>(s)];
                const double d = (P.row(v) - x).squaredNorm();
                if (d < best || (d == best && v < best_v)) best = d, best_v = v;
              }
            }
        // Every point outside rings 0..ring is at least ring * h from x
        // along some axis (x's own offset from its clamped cell only adds).
        const double reach = ring * h;
        if (best_v >= 0 && reach * reach > best) break;
        if (!any_cell && best_v >= 0) break;
        if (!any_cell && ring > dims.maxCoeff() + 1) break;
      }
      out[static_cast<std::size_t>(q)] = best_v;
    }
  });
  return out;
}

}  // namespace

RigidSegmentation segment_rigid_parts(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, int parts) {
  if (parts < 1) throw Error(ErrorKind::InvalidArgument, "local cages: the number of parts must be at least 1");
  if (S1.rows() != S0.num_vertices())
    throw Error(ErrorKind::Mismatch, "local cages: S0 has " + std::to_string(S0.num_vertices()) +
                                         " vertices, S1 " + std::to_string(S1.rows()));
  const Eigen::MatrixX3d& P = S0.V;
  const int n = S0.num_vertices();
  const auto nb = vertex_neighbours(S0);
  // A vertex's motion cost is that of its closed one-ring (spatial coherence).
  auto cost = [&](const Motion& m, int v) {
    double s = (m.R * P.row(v).transpose() + m.t - S1.row(v).transpose()).squaredNorm();
    for (int u : nb[v]) s += (m.R * P.row(u).transpose() + m.t - S1.row(u).transpose()).squaredNorm();
    return s / double(nb[v].size() + 1);
  };
  std::vector<int> all(static_cast<std::size_t>(n));
  std::iota(all.begin(), all.end(), 0);
  std::vector<Motion> motions{kabsch(P, S1, all)};
  std::vector<int> label(static_cast<std::size_t>(n), 0);
  std::vector<double> best(static_cast<std::size_t>(n));
  auto assign = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n), [&](const tbb::blocked_range<int>& r) {
      for (int v = r.begin(); v < r.end(); ++v) {
        double b = std::numeric_limits<double>::infinity();
        int l = 0;
        for (std::size_t c = 0; c < motions.size(); ++c) {
          const double e = cost(motions[c], v);
          if (e < b) b = e, l = static_cast<int>(c);
        }
        best[v] = b, label[v] = l;
      }
    });
  };
  auto refit = [&] {
    std::vector<std::vector<int>> members(motions.size());
    for (int v = 0; v < n; ++v) members[label[v]].push_back(v);
    for (std::size_t c = 0; c < motions.size(); ++c)
      if (members[c].size() >= 3) motions[c] = kabsch(P, S1, members[c]);
  };
  const double scale = std::max(diagonal(P), 1e-300);
  for (int c = 1; c < parts; ++c) {
    assign();
    // Seed: the vertex the motions so far explain worst (lowest index on ties).
    const int seed = static_cast<int>(std::max_element(best.begin(), best.end()) - best.begin());
    if (best[seed] <= 1e-12 * scale * scale) break;  // everything is explained
    std::vector<int> ring{seed};
    for (int u : nb[seed]) {
      ring.push_back(u);
      for (int w : nb[u]) ring.push_back(w);
    }
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    motions.push_back(kabsch(P, S1, ring));
    for (int it = 0; it < 3; ++it) assign(), refit();
  }
  for (int it = 0; it < 10; ++it) assign(), refit();
  assign();

  // Connected components of equal labels; small ones merged into the
  // neighbour they share most edges with.
  std::vector<int> comp(static_cast<std::size_t>(n), -1);
  std::vector<int> size;
  for (int v = 0; v < n; ++v) {
    if (comp[v] >= 0) continue;
    const int id = static_cast<int>(size.size());
    size.push_back(0);
    std::vector<int> stack{v};
    comp[v] = id;
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      ++size[id];
      for (int u : nb[x])
        if (comp[u] < 0 && label[u] == label[v]) comp[u] = id, stack.push_back(u);
    }
  }
  const int min_size = std::max(10, n / (10 * parts));
  for (;;) {
    int small = -1;
    for (int c = 0; c < static_cast<int>(size.size()); ++c)
      if (size[c] > 0 && size[c] < min_size && (small < 0 || size[c] < size[small])) small = c;
    if (small < 0) break;
    std::vector<int> shared(size.size(), 0);
    for (int v = 0; v < n; ++v)
      if (comp[v] == small)
        for (int u : nb[v])
          if (comp[u] != small) ++shared[comp[u]];
    int into = static_cast<int>(std::max_element(shared.begin(), shared.end()) - shared.begin());
    if (shared[into] == 0) {  // an isolated piece: to the largest component
      into = -1;
      for (int c = 0; c < static_cast<int>(size.size()); ++c)
        if (c != small && size[c] > 0 && (into < 0 || size[c] > size[into])) into = c;
      if (into < 0) break;  // the only component
    }
    for (int v = 0; v < n; ++v)
      if (comp[v] == small) comp[v] = into;
    size[into] += size[small];
    size[small] = 0;
  }
  // Parts by size, largest first (lowest component id on ties).
  std::vector<int> order;
  for (int c = 0; c < static_cast<int>(size.size()); ++c)
    if (size[c] > 0) order.push_back(c);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return size[a] > size[b]; });
  std::vector<int> rank(size.size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) rank[order[k]] = static_cast<int>(k);
  RigidSegmentation seg;
  seg.num_parts = static_cast<int>(order.size());
  seg.part.resize(static_cast<std::size_t>(n));
  seg.sizes.assign(order.size(), 0);
  for (int v = 0; v < n; ++v) seg.part[v] = rank[comp[v]], ++seg.sizes[seg.part[v]];
  return seg;
}

LocalCages fit_local_cages(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& seg,
                           const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
                           const SurfaceMesh& T0, const Eigen::MatrixX3d& T1_global, CoordinateKind kind,
                           const CoordinateOptions& coord_options, const FitOptions& fit, double blend,
                           Progress* progress) {
  const auto start = std::chrono::steady_clock::now();
  const int ns = S0.num_vertices(), nt = T0.num_vertices();
  if (static_cast<int>(seg.part.size()) != ns || S1.rows() != ns)
    throw Error(ErrorKind::Mismatch, "local cages: the segmentation or S1 does not match S0");
  if (T1_global.rows() != nt) throw Error(ErrorKind::Mismatch, "local cages: T1 does not match T0");
  LocalCages out;
  out.parts.resize(static_cast<std::size_t>(seg.num_parts));
  const double s1_diag = std::max(diagonal(S1), 1e-300);
  if (!(blend > 0) || !std::isfinite(blend))
    throw Error(ErrorKind::InvalidArgument, "local cages: the blend width must be positive");
  const double width = blend * diagonal(T0.V);  // the blend's length scale

  // The global fit's residual per part.
  const Eigen::MatrixX3d G = transfer(coords_s0, cage, deformed_V);
  const Eigen::VectorXd r2 = (G - S1).rowwise().squaredNorm();
  const double overall = std::sqrt(r2.mean());
  std::vector<std::vector<int>> src(static_cast<std::size_t>(seg.num_parts));
  for (int v = 0; v < ns; ++v) src[seg.part[v]].push_back(v);

  // T0's memberships: the part of the nearest aligned S0 vertex.
  std::vector<int> tpart(static_cast<std::size_t>(nt));
  {
    const std::vector<int> nearest = nearest_rows(S0.V, T0.V);
    for (int v = 0; v < nt; ++v) tpart[v] = seg.part[nearest[static_cast<std::size_t>(v)]];
  }
  std::vector<std::vector<int>> tgt(static_cast<std::size_t>(seg.num_parts));
  for (int v = 0; v < nt; ++v) tgt[tpart[v]].push_back(v);

  struct Local {
    int part;
    Cage rest;
    Eigen::MatrixX3d deformed;
    Eigen::Matrix3d E;
    Eigen::Vector3d centre, half;
  };
  std::vector<Local> locals;
  for (int p = 0; p < seg.num_parts; ++p) {
    LocalPartReport& rep = out.parts[p];
    rep.source_vertices = static_cast<int>(src[p].size());
    rep.target_vertices = static_cast<int>(tgt[p].size());
    double g = 0;
    for (int v : src[p]) g += r2[v];
    rep.global_residual_relative = src[p].empty() ? 0 : std::sqrt(g / double(src[p].size())) / s1_diag;
    if (p == 0) {
      rep.note = "the largest part: the global cage's";
      continue;
    }
    if (std::sqrt(g / double(std::max<std::size_t>(1, src[p].size()))) <= overall) {
      rep.note = "the global cage fits it better than the source as a whole";
      continue;
    }
    if (src[p].size() < 20) {
      rep.note = "fewer than 20 source vertices";
      continue;
    }
    if (tgt[p].empty()) {
      rep.note = "no target vertex belongs to it";
      continue;
    }
    check_cancelled(progress, "local cages");
    // Oriented box of the part's S0 points and its T0 points.
    Eigen::MatrixX3d pts(rep.source_vertices + rep.target_vertices, 3);
    pts << rows_of(S0.V, src[p]), rows_of(T0.V, tgt[p]);
    const Eigen::RowVector3d c = pts.colwise().mean();
    const Eigen::Matrix3d cov = (pts.rowwise() - c).transpose() * (pts.rowwise() - c);
    Eigen::Matrix3d E = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors();
    if (E.determinant() < 0) E.col(0) = -E.col(0);
    const Eigen::MatrixX3d u = pts * E;  // rows: E^T x
    const Eigen::Vector3d lo = u.colwise().minCoeff().transpose(), hi = u.colwise().maxCoeff().transpose();
    Local L;
    L.part = p;
    L.E = E;
    L.centre = (lo + hi) / 2;
    // Inflated by 10 % and by three blend widths, so that the diffused
    // weight has mostly decayed where the falloff (two widths deep) begins.
    L.half = (hi - lo) / 2 * 1.1 + Eigen::Vector3d::Constant(3 * width + 0.01 * (hi - lo).norm());
    L.rest = box_cage(E, L.centre, L.half);
    const Eigen::MatrixX3d P0 = rows_of(S0.V, src[p]), P1 = rows_of(S1, src[p]);
    const CageCoordinates cp = compute_coordinates(kind, P0, L.rest, coord_options, progress);
    const CageFitter fitter(cp, L.rest, P0, fit, progress);
    L.deformed = fitter.fit(P1, {}, progress).deformed_cage_V;
    rep.local_residual_relative = rms_distance(transfer(cp, L.rest, L.deformed), P1) / s1_diag;
    if (rep.local_residual_relative >= rep.global_residual_relative) {
      rep.note = "its local cage fits it no better than the global cage";
      continue;
    }
    rep.caged = true;
    rep.cage_vertices = L.rest.num_vertices();
    locals.push_back(std::move(L));
  }
  const int K = static_cast<int>(locals.size());
  out.caged_parts = K;
  out.weights = Eigen::MatrixXd::Zero(nt, K + 1);
  out.weights.col(0).setOnes();
  if (K == 0) {
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  // Memberships diffused on T0 by one implicit heat step,
  // (M + tau S) D = M indicator (S the cotangent / polygon stiffness, M the
  // lumped vertex areas, tau = width^2): the same spread at every resolution.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(nt, K);
  for (int k = 0; k < K; ++k)
    for (int v : tgt[locals[k].part]) D(v, k) = 1.0;
  {
    Eigen::VectorXd area = Eigen::VectorXd::Zero(nt);
    for (int f = 0; f < T0.num_faces(); ++f) {
      const FaceRef face = T0.face(f);
      double a = 0;
      for (int i = 1; i + 1 < face.size; ++i)
        a += 0.5 * (T0.V.row(face[i]) - T0.V.row(face[0]))
                       .cross(T0.V.row(face[i + 1]) - T0.V.row(face[0]))
                       .norm();
      for (int i = 0; i < face.size; ++i) area[face[i]] += a / face.size;
    }
    const double mean_area = area.sum() / std::max(1, nt);
    if (mean_area > 0) {
      // A vertex without faces keeps its indicator.
      for (int v = 0; v < nt; ++v)
        if (area[v] <= 0) area[v] = mean_area;
      Eigen::SparseMatrix<double> A = width * width * stiffness_matrix(T0);
      for (int v = 0; v < nt; ++v) A.coeffRef(v, v) += area[v];
      A.makeCompressed();
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
      if (ldlt.info() != Eigen::Success)
        throw Error(ErrorKind::NumericalFailure, "local cages: the diffusion matrix could not be factorised");
      const Eigen::MatrixXd rhs = area.asDiagonal() * D;
      D = ldlt.solve(rhs);
    }
  }
  D = D.cwiseMax(0.0).cwiseMin(1.0);
  out.positions.reserve(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k) {
    check_cancelled(progress, "local cages");
    const Local& L = locals[k];
    std::vector<int> rows;
    for (int v = 0; v < nt; ++v) {
      if (D(v, k) <= 1e-6) continue;
      // Depth inside the box along each axis, in falloff widths.
      const Eigen::Vector3d depth =
          (L.half - (L.E.transpose() * T0.V.row(v).transpose() - L.centre).cwiseAbs()) / (2 * width);
      const double b = falloff(depth.x()) * falloff(depth.y()) * falloff(depth.z());
      const double w = b * D(v, k);
      if (w <= 1e-6) continue;
      out.weights(v, k + 1) = w;
      rows.push_back(v);
    }
    Eigen::MatrixX3d X = T1_global;
    if (!rows.empty()) {
      const CageCoordinates ct = compute_coordinates(kind, rows_of(T0.V, rows), L.rest, coord_options, progress);
      const Eigen::MatrixX3d Y = transfer(ct, L.rest, L.deformed);
      for (std::size_t i = 0; i < rows.size(); ++i) X.row(rows[i]) = Y.row(static_cast<Eigen::Index>(i));
    }
    out.parts[L.part].target_weighted = static_cast<int>(
        std::count_if(rows.begin(), rows.end(), [&](int v) { return out.weights(v, k + 1) >= 0.01; }));
    out.positions.push_back(std::move(X));
    out.rest_cages.push_back(L.rest);
    out.deformed_cages.push_back({L.deformed, L.rest.F});
  }
  // The global cage takes the rest (D's columns sum to at most 1 by the
  // maximum principle, the falloff only lowers them).
  for (int v = 0; v < nt; ++v) {
    const double s = out.weights.row(v).tail(K).sum();
    if (s > 1.0) out.weights.row(v).tail(K) /= s;
    out.weights(v, 0) = std::max(0.0, 1.0 - out.weights.row(v).tail(K).sum());
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Eigen::MatrixX3d blend_local_cages(const LocalCages& local, const Eigen::MatrixX3d& T1_global) {
  if (local.caged_parts == 0) return T1_global;
  if (local.weights.rows() != T1_global.rows())
    throw Error(ErrorKind::Mismatch, "local cages: the weights do not match T1");
  Eigen::MatrixX3d X = local.weights.col(0).asDiagonal() * T1_global;
  for (int k = 0; k < local.caged_parts; ++k)
    X += local.weights.col(k + 1).asDiagonal() * local.positions[static_cast<std::size_t>(k)];
  return X;
}

}  // namespace cagex
