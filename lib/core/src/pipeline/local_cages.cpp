// Local cages (local_cages.h): rigid-motion segmentation of the source,
// per-part box cages fitted with the global fit's CageFitter, and the
// partition-of-unity blend on the target.
#include "cagex/pipeline/local_cages.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>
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

// Whether each row of Q lies within reach of some row of P: a hash grid of
// P with cells of the reach's size, each query looking at its 27 cells.
std::vector<char> within_reach(const Eigen::MatrixX3d& P, const Eigen::MatrixX3d& Q, double reach) {
  std::vector<char> out(static_cast<std::size_t>(Q.rows()), 0);
  if (P.rows() == 0 || !(reach > 0)) return out;
  const Eigen::RowVector3d lo = P.colwise().minCoeff();
  auto key = [](long i, long j, long k) { return (i * 73856093L) ^ (j * 19349663L) ^ (k * 83492791L); };
  auto cell = [&](const Eigen::RowVector3d& x, int c) { return static_cast<long>(std::floor((x[c] - lo[c]) / reach)); };
  std::unordered_map<long, std::vector<int>> grid;
  for (int v = 0; v < P.rows(); ++v) grid[key(cell(P.row(v), 0), cell(P.row(v), 1), cell(P.row(v), 2))].push_back(v);
  const double r2 = reach * reach;
  tbb::parallel_for(tbb::blocked_range<int>(0, static_cast<int>(Q.rows())), [&](const tbb::blocked_range<int>& r) {
    for (int q = r.begin(); q < r.end(); ++q) {
      const Eigen::RowVector3d x = Q.row(q);
      const long ci = cell(x, 0), cj = cell(x, 1), ck = cell(x, 2);
      bool found = false;
      for (long i = ci - 1; i <= ci + 1 && !found; ++i)
        for (long j = cj - 1; j <= cj + 1 && !found; ++j)
          for (long k = ck - 1; k <= ck + 1 && !found; ++k) {
            const auto it = grid.find(key(i, j, k));
            if (it == grid.end()) continue;
            for (int v : it->second)
              if ((P.row(v) - x).squaredNorm() <= r2) {
                found = true;
                break;
              }
          }
      out[static_cast<std::size_t>(q)] = found;
    }
  });
  return out;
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

// The gradient blend (local_cages.h, 4.): per triangle of T0 (polygons
// fanned from their first corner) the inverse of its frame
// [e1 e2 n / sqrt|n|] (n = e1 x e2) and a_f grad(phi_c) of its corners'
// hat functions; the system (K + mu M) with K_ij = sum_f a_f grad phi_i .
// grad phi_j (the triangles' cotangent stiffness, unclamped, so that one
// map's own gradients give back that map) and M the lumped areas.
class GradientBlend {
 public:
  GradientBlend(const SurfaceMesh& T0, double anchor_length) : n_(T0.num_vertices()) {
    const double diag = diagonal(T0.V);
    const double min_area = 1e-14 * diag * diag;
    for (int f = 0; f < T0.num_faces(); ++f) {
      const FaceRef face = T0.face(f);
      for (int i = 1; i + 1 < face.size; ++i) {
        Tri t;
        t.v = {face[0], face[i], face[i + 1]};
        const Eigen::Vector3d p0 = T0.V.row(t.v[0]).transpose(), p1 = T0.V.row(t.v[1]).transpose(),
                              p2 = T0.V.row(t.v[2]).transpose();
        const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
        const double a = 0.5 * n.norm();
        if (!(a > min_area)) continue;  // no gradient: left out of both sides
        Eigen::Matrix3d frame;
        frame << p1 - p0, p2 - p0, n / std::sqrt(n.norm());
        t.frame_inverse = frame.inverse();
        t.area = a;
        const Eigen::Vector3d u = n / n.norm();
        const Eigen::Vector3d p[3] = {p0, p1, p2};
        for (int c = 0; c < 3; ++c) t.ag[c] = 0.5 * u.cross(p[(c + 2) % 3] - p[(c + 1) % 3]);
        tris_.push_back(t);
      }
    }
    mass_ = Eigen::VectorXd::Zero(n_);
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(tris_.size() * 9 + static_cast<std::size_t>(n_));
    for (const Tri& t : tris_)
      for (int a = 0; a < 3; ++a) {
        mass_[t.v[a]] += t.area / 3;
        for (int b = 0; b < 3; ++b) trip.emplace_back(t.v[a], t.v[b], t.ag[a].dot(t.ag[b]) / t.area);
      }
    const double mean_mass = n_ > 0 ? mass_.sum() / n_ : 0;
    for (int v = 0; v < n_; ++v)
      if (!(mass_[v] > 0)) mass_[v] = mean_mass > 0 ? mean_mass : 1.0;  // no triangle: kept at the linear blend
    mu_ = 1.0 / (anchor_length * anchor_length);
    for (int v = 0; v < n_; ++v) trip.emplace_back(v, v, mu_ * mass_[v]);
    Eigen::SparseMatrix<double> A(n_, n_);
    A.setFromTriplets(trip.begin(), trip.end());
    ldlt_.compute(A);
    if (ldlt_.info() != Eigen::Success)
      throw Error(ErrorKind::NumericalFailure, "local cages: the gradient blend's matrix could not be factorised");
  }

  Eigen::MatrixX3d blend(const LocalCages& local, const Eigen::MatrixX3d& T1_global,
                         const Eigen::MatrixX3d& linear) const {
    const int K = local.caged_parts;
    auto map = [&](int m) -> const Eigen::MatrixX3d& {
      return m == 0 ? T1_global : local.positions[static_cast<std::size_t>(m - 1)];
    };
    auto jacobian = [&](const Tri& t, int m) {
      const Eigen::MatrixX3d& X = map(m);
      const Eigen::Vector3d q0 = X.row(t.v[0]).transpose(), e1 = X.row(t.v[1]).transpose() - q0,
                            e2 = X.row(t.v[2]).transpose() - q0;
      const Eigen::Vector3d n = e1.cross(e2);
      const double nn = n.norm();
      Eigen::Matrix3d frame;
      frame << e1, e2, nn > 0 ? Eigen::Vector3d(n / std::sqrt(nn)) : Eigen::Vector3d::Zero();
      return Eigen::Matrix3d(frame * t.frame_inverse);
    };
    std::vector<Eigen::Matrix3d> J(tris_.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tris_.size()), [&](const tbb::blocked_range<std::size_t>& r) {
      Eigen::VectorXd w(K + 1);
      for (std::size_t i = r.begin(); i < r.end(); ++i) {
        const Tri& t = tris_[i];
        w.setZero();
        for (int c = 0; c < 3; ++c) w += local.weights.row(t.v[c]).transpose() / 3.0;
        Eigen::Index top = 0;
        const double wmax = w.maxCoeff(&top);
        if (wmax >= 1.0 - 1e-12) {
          J[i] = jacobian(t, static_cast<int>(top));  // one map: its own gradient
          continue;
        }
        // The maps' Jacobians averaged rotation-aware: rotations as unit
        // quaternions (signs taken towards the heaviest map's), stretches
        // linearly.
        const Eigen::Matrix3d Jt = jacobian(t, static_cast<int>(top));
        const Eigen::Matrix3d Rt = polar_rotation(Jt);
        const Eigen::Quaterniond qt(Rt);
        Eigen::Vector4d q = Eigen::Vector4d::Zero();
        Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
        double total = 0;
        for (int m = 0; m <= K; ++m) {
          if (!(w[m] > 0)) continue;
          const Eigen::Matrix3d Jm = m == top ? Jt : jacobian(t, m);
          const Eigen::Matrix3d Rm = m == top ? Rt : polar_rotation(Jm);
          const Eigen::Matrix3d Sm = Rm.transpose() * Jm;
          Eigen::Quaterniond qm(Rm);
          if (qm.dot(qt) < 0) qm.coeffs() = -qm.coeffs();
          q += w[m] * qm.coeffs();
          S += w[m] * 0.5 * (Sm + Sm.transpose());
          total += w[m];
        }
        Eigen::Quaterniond qb;
        qb.coeffs() = q;
        qb.normalize();
        J[i] = qb.toRotationMatrix() * (S / total);
      }
    });
    // The blended gradients leave out the weights' own gradients (the
    // linear blend's (X_m - X_n) grad w terms, which shear a joint whose
    // maps disagree): the transition between the maps' positions is left to
    // the anchor, over its length.
    Eigen::MatrixX3d rhs = mu_ * (mass_.asDiagonal() * linear);
    for (std::size_t i = 0; i < tris_.size(); ++i)
      for (int c = 0; c < 3; ++c) rhs.row(tris_[i].v[c]) += (J[i] * tris_[i].ag[c]).transpose();
    Eigen::MatrixX3d X = ldlt_.solve(rhs);
    if (!X.allFinite())
      throw Error(ErrorKind::NumericalFailure, "local cages: the gradient blend gave non-finite positions");
    return X;
  }

  int num_vertices() const { return n_; }

 private:
  struct Tri {
    std::array<int, 3> v;
    Eigen::Matrix3d frame_inverse;
    Eigen::Vector3d ag[3];  // a_f grad phi of each corner
    double area = 0;
  };
  int n_ = 0;
  std::vector<Tri> tris_;
  Eigen::VectorXd mass_;
  double mu_ = 0;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

// One caged part: its box, the source rows it is fitted to (with their
// coordinates and fitter, made once), the T0 rows it moves (with their
// coordinates), and its deformed box on the deciding pose.
struct LocalCageRig::Box {
  int part = 0;
  Cage rest;
  std::vector<int> fit_rows;
  std::unique_ptr<CageCoordinates> coords;  // of the fit rows (the fitter refers to it)
  std::unique_ptr<CageFitter> fitter;
  Eigen::MatrixX3d deformed;  // fitted to the deciding pose
  std::vector<int> rows;      // T0 rows it moves
  std::unique_ptr<CageCoordinates> target_coords;  // of those rows (null: none)
};

struct LocalCageRig::Impl {
  int nt = 0, ns = 0;
  LocalCages decided;  // the report and weights (positions and deformed cages: of the deciding pose)
  std::vector<std::unique_ptr<Box>> boxes;
  double build_seconds = 0;
};

LocalCageRig::~LocalCageRig() = default;

LocalCageRig::LocalCageRig(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& seg,
                           const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
                           const SurfaceMesh& T0, CoordinateKind kind, const CoordinateOptions& coord_options,
                           const FitOptions& fit, const LocalCageOptions& options, Progress* progress)
    : impl_(std::make_unique<Impl>()) {
  const double blend = options.blend;
  const auto start = std::chrono::steady_clock::now();
  const int ns = S0.num_vertices(), nt = T0.num_vertices();
  impl_->ns = ns;
  impl_->nt = nt;
  if (static_cast<int>(seg.part.size()) != ns || S1.rows() != ns)
    throw Error(ErrorKind::Mismatch, "local cages: the segmentation or S1 does not match S0");
  LocalCages& out = impl_->decided;
  out.parts.resize(static_cast<std::size_t>(seg.num_parts));
  const double s1_diag = std::max(diagonal(S1), 1e-300);
  if (!(blend > 0) || !std::isfinite(blend))
    throw Error(ErrorKind::InvalidArgument, "local cages: the blend width must be positive");
  if (!(options.anchor >= 0) || !std::isfinite(options.anchor))
    throw Error(ErrorKind::InvalidArgument, "local cages: the anchor length must be 0 or positive");
  if (!(options.margin >= 0) || !std::isfinite(options.margin))
    throw Error(ErrorKind::InvalidArgument, "local cages: the fit margin must be 0 or positive");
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
    std::unique_ptr<Box> box;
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
    // The points it is fitted to: the part's, and the source points around
    // it (within fit margin blend widths of the part, inside its box), so
    // that where the blend mixes it with its neighbours it follows the
    // source's motion there too instead of extrapolating its own.
    std::vector<int> fit_rows = src[p];
    if (options.margin > 0) {
      // The other parts' points inside the box, then those within reach of
      // the part.
      std::vector<int> inside;
      for (int v = 0; v < ns; ++v) {
        if (seg.part[v] == p) continue;
        const Eigen::Vector3d w = E.transpose() * S0.V.row(v).transpose();
        if (((w - L.centre).cwiseAbs() - L.half).maxCoeff() < 0) inside.push_back(v);
      }
      if (!inside.empty()) {
        const std::vector<char> near =
            within_reach(rows_of(S0.V, src[p]), rows_of(S0.V, inside), options.margin * width);
        for (std::size_t i = 0; i < inside.size(); ++i)
          if (near[i]) fit_rows.push_back(inside[i]);
      }
    }
    rep.fit_vertices = static_cast<int>(fit_rows.size());
    const Eigen::MatrixX3d P0 = rows_of(S0.V, fit_rows), P1 = rows_of(S1, fit_rows);
    L.box = std::make_unique<Box>();
    Box& box = *L.box;
    box.rest = L.rest;
    box.coords = std::make_unique<CageCoordinates>(compute_coordinates(kind, P0, box.rest, coord_options, progress));
    const CageCoordinates& cp = *box.coords;
    box.fitter = std::make_unique<CageFitter>(cp, box.rest, P0, fit, progress);
    L.deformed = box.fitter->fit(P1, {}, progress).deformed_cage_V;
    // Judged on the part's own points (the first rows of the fit set), as
    // the global fit is.
    {
      const Eigen::Index own = static_cast<Eigen::Index>(src[p].size());
      rep.local_residual_relative =
          rms_distance(transfer(cp, L.rest, L.deformed).topRows(own), P1.topRows(own)) / s1_diag;
    }
    if (rep.local_residual_relative >= rep.global_residual_relative) {
      rep.note = "its local cage fits it no better than the global cage";
      continue;
    }
    rep.caged = true;
    rep.cage_vertices = L.rest.num_vertices();
    box.part = p;
    box.fit_rows = std::move(fit_rows);
    box.deformed = L.deformed;
    locals.push_back(std::move(L));
  }
  const int K = static_cast<int>(locals.size());
  out.caged_parts = K;
  out.weights = Eigen::MatrixXd::Zero(nt, K + 1);
  out.weights.col(0).setOnes();
  if (K == 0) {
    impl_->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return;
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
  for (int k = 0; k < K; ++k) {
    check_cancelled(progress, "local cages");
    Local& L = locals[k];
    Box& box = *L.box;
    for (int v = 0; v < nt; ++v) {
      if (D(v, k) <= 1e-6) continue;
      // Depth inside the box along each axis, in falloff widths.
      const Eigen::Vector3d depth =
          (L.half - (L.E.transpose() * T0.V.row(v).transpose() - L.centre).cwiseAbs()) / (2 * width);
      const double b = falloff(depth.x()) * falloff(depth.y()) * falloff(depth.z());
      const double w = b * D(v, k);
      if (w <= 1e-6) continue;
      out.weights(v, k + 1) = w;
      box.rows.push_back(v);
    }
    if (!box.rows.empty())
      box.target_coords = std::make_unique<CageCoordinates>(
          compute_coordinates(kind, rows_of(T0.V, box.rows), box.rest, coord_options, progress));
    out.parts[L.part].target_weighted = static_cast<int>(std::count_if(
        box.rows.begin(), box.rows.end(), [&](int v) { return out.weights(v, k + 1) >= 0.01; }));
    out.rest_cages.push_back(L.rest);
    impl_->boxes.push_back(std::move(L.box));
  }
  // The global cage takes the rest (D's columns sum to at most 1 by the
  // maximum principle, the falloff only lowers them).
  for (int v = 0; v < nt; ++v) {
    const double s = out.weights.row(v).tail(K).sum();
    if (s > 1.0) out.weights.row(v).tail(K) /= s;
    out.weights(v, 0) = std::max(0.0, 1.0 - out.weights.row(v).tail(K).sum());
  }
  if (options.anchor > 0) {
    check_cancelled(progress, "local cages");
    out.gradient = make_gradient_blend(T0, options.anchor * diagonal(T0.V));
  }
  impl_->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

LocalCages LocalCageRig::pose_with(const std::vector<Eigen::MatrixX3d>& deformed,
                                   const Eigen::MatrixX3d& T1_global, double seconds) const {
  const Impl& m = *impl_;
  if (T1_global.rows() != m.nt) throw Error(ErrorKind::Mismatch, "local cages: T1 does not match T0");
  LocalCages out = m.decided;
  out.positions.clear();
  out.deformed_cages.clear();
  out.positions.reserve(m.boxes.size());
  for (std::size_t k = 0; k < m.boxes.size(); ++k) {
    const Box& box = *m.boxes[k];
    Eigen::MatrixX3d X = T1_global;
    if (box.target_coords) {
      const Eigen::MatrixX3d Y = transfer(*box.target_coords, box.rest, deformed[k]);
      for (std::size_t i = 0; i < box.rows.size(); ++i) X.row(box.rows[i]) = Y.row(static_cast<Eigen::Index>(i));
    }
    out.positions.push_back(std::move(X));
    out.deformed_cages.push_back({deformed[k], box.rest.F});
  }
  out.seconds = seconds;
  return out;
}

LocalCages LocalCageRig::decided(const Eigen::MatrixX3d& T1_global) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Eigen::MatrixX3d> deformed;
  for (const auto& box : impl_->boxes) deformed.push_back(box->deformed);
  return pose_with(deformed, T1_global,
                   impl_->build_seconds +
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

LocalCages LocalCageRig::pose(const Eigen::MatrixX3d& S1, const Eigen::MatrixX3d& T1_global,
                              Progress* progress) const {
  const auto start = std::chrono::steady_clock::now();
  if (S1.rows() != impl_->ns) throw Error(ErrorKind::Mismatch, "local cages: S1 does not match S0");
  std::vector<Eigen::MatrixX3d> deformed;
  for (const auto& box : impl_->boxes) {
    check_cancelled(progress, "local cages");
    deformed.push_back(box->fitter->fit(rows_of(S1, box->fit_rows), {}, progress).deformed_cage_V);
  }
  return pose_with(deformed, T1_global,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

const LocalCages& LocalCageRig::report() const { return impl_->decided; }

LocalCages fit_local_cages(const SurfaceMesh& S0, const Eigen::MatrixX3d& S1, const RigidSegmentation& seg,
                           const CageCoordinates& coords_s0, const Cage& cage, const Eigen::MatrixX3d& deformed_V,
                           const SurfaceMesh& T0, const Eigen::MatrixX3d& T1_global, CoordinateKind kind,
                           const CoordinateOptions& coord_options, const FitOptions& fit,
                           const LocalCageOptions& options, Progress* progress) {
  if (T1_global.rows() != T0.num_vertices()) throw Error(ErrorKind::Mismatch, "local cages: T1 does not match T0");
  const LocalCageRig rig(S0, S1, seg, coords_s0, cage, deformed_V, T0, kind, coord_options, fit, options, progress);
  return rig.decided(T1_global);
}

std::shared_ptr<const GradientBlend> make_gradient_blend(const SurfaceMesh& T0, double anchor_length) {
  if (!(anchor_length > 0) || !std::isfinite(anchor_length))
    throw Error(ErrorKind::InvalidArgument, "local cages: the gradient blend's anchor length must be positive");
  return std::make_shared<const GradientBlend>(T0, anchor_length);
}

Eigen::MatrixX3d blend_local_cages(const LocalCages& local, const Eigen::MatrixX3d& T1_global) {
  if (local.caged_parts == 0) return T1_global;
  if (local.weights.rows() != T1_global.rows())
    throw Error(ErrorKind::Mismatch, "local cages: the weights do not match T1");
  Eigen::MatrixX3d X = local.weights.col(0).asDiagonal() * T1_global;
  for (int k = 0; k < local.caged_parts; ++k)
    X += local.weights.col(k + 1).asDiagonal() * local.positions[static_cast<std::size_t>(k)];
  if (!local.gradient) return X;
  if (local.gradient->num_vertices() != T1_global.rows() ||
      static_cast<int>(local.positions.size()) != local.caged_parts)
    throw Error(ErrorKind::Mismatch, "local cages: the gradient blend does not match T1");
  return local.gradient->blend(local, T1_global, X);
}

}  // namespace cagex
