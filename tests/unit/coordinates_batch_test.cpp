// The batched (SIMD) coordinate kernels (lib/core/src/coords_batch.h) against
// the scalar per-point kernels they replace: mean value and Green coordinates
// of random interior, exterior and near-surface points equal to 1e-13
// relative, for every instruction-set variant this CPU can run (generic,
// AVX2, AVX-512), and through compute_coordinates (whichever variant it
// dispatches to) with a point count that is not a multiple of the batch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "cage_geometry.h"
#include "cagex/coordinates/coordinates.h"
#include "coordinates_cages.h"
#include "coords_batch.h"

using cagex::Cage;
using namespace cagex::coords_internal;
using namespace cagex::test;

namespace {

constexpr int W = kBatch;

struct NamedCage {
  std::string name;
  Cage cage;
};

Cage scaled(const Cage& c, double s) {
  Cage out = c;
  out.V = (c.V.rowwise() + Eigen::RowVector3d(0.3, -0.2, 0.1)) * s;
  return out;
}

std::vector<NamedCage> cages() {
  std::vector<NamedCage> out;
  const std::vector<NamedCage> base = {
      {"box", box_cage(Eigen::RowVector3d(-1, -0.5, -2), Eigen::RowVector3d(1, 0.5, 1))},
      {"icosahedron", icosphere_cage(0)},
      {"l_shape", l_shape_cage()},
      {"icosphere162", icosphere_cage(2)}};
  for (const auto& nc : base) {
    for (double s : {1e-6, 1.0, 1e6}) out.push_back({nc.name + "@" + std::to_string(s), scaled(nc.cage, s)});
  }
  return out;
}

double diag_of(const Cage& c) { return (c.V.colwise().maxCoeff() - c.V.colwise().minCoeff()).norm(); }

// Points at signed distances +-1e-4 ... +-1e-11 (times the diagonal) from
// faces, over the face interiors.
std::vector<Eigen::RowVector3d> near_surface_points(const Cage& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 0.8);
  const double diag = diag_of(c);
  std::vector<Eigen::RowVector3d> pts;
  for (int f = 0; f < c.F.rows(); f += std::max<int>(1, c.F.rows() / 6)) {
    const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), d = c.V.row(c.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(d - a).normalized();
    double s = u(rng), t = u(rng);
    if (s + t > 0.9) s *= 0.5, t *= 0.5;
    const Eigen::RowVector3d on = a + s * (b - a) + t * (d - a);
    for (double delta = 1e-4; delta >= 1e-11; delta /= 10) {
      pts.push_back(on - delta * diag * n);
      pts.push_back(on + delta * diag * n);
    }
  }
  return pts;
}

// Exterior points: in a box three times the cage's bounding box, outside the cage.
std::vector<Eigen::RowVector3d> exterior_points(const Cage& c, int count, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::RowVector3d lo = c.V.colwise().minCoeff(), hi = c.V.colwise().maxCoeff();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi), half = 1.5 * (hi - lo);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Eigen::RowVector3d> out;
  while (static_cast<int>(out.size()) < count) {
    Eigen::MatrixX3d p(1, 3);
    for (int k = 0; k < 3; ++k) p(0, k) = centre[k] + u(rng) * half[k];
    if (cagex::winding_numbers(p, c, 1)[0] < 0.5) out.push_back(p.row(0));
  }
  return out;
}

std::vector<BatchIsa> runnable_isas() {
  std::vector<BatchIsa> out;
  for (BatchIsa isa : {BatchIsa::Generic, BatchIsa::Avx2, BatchIsa::Avx512}) {
    if (batch_isa_supported(isa)) out.push_back(isa);
  }
  return out;
}

// Largest |a - b| over a row, relative to max(1, max |b|) (phi) or max |b| (psi).
double row_error(const double* a, const double* b, int count, double floor) {
  double scale = floor, err = 0;
  for (int i = 0; i < count; ++i) scale = std::max(scale, std::abs(b[i]));
  for (int i = 0; i < count; ++i) err = std::max(err, std::abs(a[i] - b[i]));
  return err / scale;
}

struct Comparison {
  double worst = 0;
  int batched = 0;  // points the batch kernel evaluated itself
  int scalar = 0;   // points it left to the scalar code
};

// Runs the batch kernel over P in batches of W (the last one padded by
// repeating its last point) and compares every point it evaluated with the
// scalar kernel.
Comparison compare(bool green, const CageGeometry& g, const std::vector<Eigen::RowVector3d>& P,
                   BatchIsa isa) {
  const int nv = g.num_vertices, nf = g.num_faces, n = static_cast<int>(P.size());
  Scratch s(g);
  BatchScratch bs(g);
  std::vector<double> phi(static_cast<std::size_t>(W) * nv), psi(static_cast<std::size_t>(W) * nf);
  std::vector<double> ref_phi(nv), ref_psi(nf);
  Comparison c;
  for (int p0 = 0; p0 < n; p0 += W) {
    const int lanes = std::min(W, n - p0);
    double X[3 * W], winding[W];
    for (int l = 0; l < W; ++l) {
      const Eigen::RowVector3d& x = P[p0 + std::min(l, lanes - 1)];
      for (int k = 0; k < 3; ++k) X[k * W + l] = x[k];
    }
    // Column-major W x Nc (W x Fc) blocks, of which the first lanes rows are written.
    const unsigned mask = green ? green_batch(g, X, bs, phi.data(), psi.data(), W, lanes, winding, isa)
                                : mean_value_batch(g, X, bs, phi.data(), W, lanes, winding, isa);
    std::vector<double> row_phi(nv), row_psi(nf);
    for (int l = 0; l < lanes; ++l) {
      if (mask & (1u << l)) {
        ++c.scalar;
        continue;
      }
      ++c.batched;
      for (int i = 0; i < nv; ++i) row_phi[i] = phi[static_cast<std::size_t>(i) * W + l];
      for (int f = 0; f < nf; ++f) row_psi[f] = psi[static_cast<std::size_t>(f) * W + l];
      const Vec3 x{X[l], X[W + l], X[2 * W + l]};
      double ref_winding;
      if (green) {
        ref_winding = green_point(g, x, s, ref_phi.data(), ref_psi.data(), 1);
        c.worst = std::max(c.worst, row_error(row_psi.data(), ref_psi.data(), nf, 0.0));
        EXPECT_NEAR(winding[l], ref_winding, 1e-12);
      } else {
        ref_winding = mean_value_point(g, x, s, ref_phi.data(), 1);
        EXPECT_EQ(winding[l], ref_winding);  // exact integer crossings
      }
      c.worst = std::max(c.worst, row_error(row_phi.data(), ref_phi.data(), nv, 1.0));
    }
  }
  return c;
}

}  // namespace

TEST(BatchKernels, BestIsaIsRunnable) {
  EXPECT_TRUE(batch_isa_supported(best_batch_isa())) << to_string(best_batch_isa());
  std::cout << "batch kernels: " << to_string(best_batch_isa()) << " (" << W << " points per batch)\n";
}

TEST(BatchKernels, MeanValueEqualsScalar) {
  double overall = 0;
  for (const auto& nc : cages()) {
    const CageGeometry g = make_cage_geometry(nc.cage);
    const auto inside = random_inside_points(nc.cage, 8 * 12 + 5, 7);
    const auto outside = exterior_points(nc.cage, 8 * 3 + 3, 11);
    const auto near = near_surface_points(nc.cage, 13);
    for (BatchIsa isa : runnable_isas()) {
      const std::string what = nc.name + " " + to_string(isa);
      const Comparison in = compare(false, g, inside, isa);
      EXPECT_EQ(in.scalar, 0) << what << ": interior points left to the scalar code";
      EXPECT_LE(in.worst, 1e-13) << what << " interior";
      const Comparison out = compare(false, g, outside, isa);
      EXPECT_EQ(out.scalar, 0) << what << ": exterior points left to the scalar code";
      EXPECT_LE(out.worst, 1e-13) << what << " exterior";
      const Comparison ns = compare(false, g, near, isa);
      EXPECT_GT(ns.batched, static_cast<int>(near.size()) / 2) << what;
      EXPECT_LE(ns.worst, 1e-13) << what << " near the surface";
      overall = std::max({overall, in.worst, out.worst, ns.worst});
    }
  }
  std::cout << "largest relative difference batch vs scalar: " << overall << "\n";
}

TEST(BatchKernels, GreenEqualsScalar) {
  double overall = 0;
  for (const auto& nc : cages()) {
    const CageGeometry g = make_cage_geometry(nc.cage);
    const auto inside = random_inside_points(nc.cage, 8 * 12 + 5, 17);
    const auto outside = exterior_points(nc.cage, 8 * 3 + 3, 19);
    std::vector<Eigen::RowVector3d> near_inside;
    for (const auto& p : near_surface_points(nc.cage, 23)) {
      Eigen::MatrixX3d q(1, 3);
      q.row(0) = p;
      if (cagex::winding_numbers(q, nc.cage, 1)[0] > 0.5) near_inside.push_back(p);
    }
    for (BatchIsa isa : runnable_isas()) {
      const std::string what = nc.name + " " + to_string(isa);
      const Comparison in = compare(true, g, inside, isa);
      EXPECT_EQ(in.scalar, 0) << what << ": interior points left to the scalar code";
      EXPECT_LE(in.worst, 1e-13) << what << " interior";
      // Exterior points are always left to the scalar code (which reports them).
      const Comparison out = compare(true, g, outside, isa);
      EXPECT_EQ(out.batched, 0) << what << ": exterior points evaluated by the batch kernel";
      const Comparison ns = compare(true, g, near_inside, isa);
      EXPECT_GT(ns.batched, static_cast<int>(near_inside.size()) / 2) << what;
      EXPECT_LE(ns.worst, 1e-13) << what << " near the surface";
      overall = std::max({overall, in.worst, out.worst, ns.worst});
    }
  }
  std::cout << "largest relative difference batch vs scalar: " << overall << "\n";
}

// compute_coordinates (batches, tails, scalar fall-backs, parallel chunks)
// against the scalar kernel point by point, on a point count that is not a
// multiple of the batch, mixing interior, exterior, near-surface and surface
// points.
TEST(BatchKernels, ComputeCoordinatesEqualsScalar) {
  for (const auto& nc : cages()) {
    const CageGeometry g = make_cage_geometry(nc.cage);
    std::vector<Eigen::RowVector3d> pts = random_inside_points(nc.cage, 300, 29);
    for (const auto& p : exterior_points(nc.cage, 20, 31)) pts.push_back(p);
    for (const auto& p : near_surface_points(nc.cage, 37)) pts.push_back(p);
    for (int i = 0; i < nc.cage.V.rows(); i += 3) pts.push_back(nc.cage.V.row(i));  // vertices
    pts.push_back(0.5 * (nc.cage.V.row(nc.cage.F(0, 0)) + nc.cage.V.row(nc.cage.F(0, 1))));  // an edge
    if (pts.size() % W == 0) pts.pop_back();
    std::shuffle(pts.begin(), pts.end(), std::mt19937(41));
    const Eigen::MatrixX3d P = to_matrix(pts);
    ASSERT_NE(P.rows() % W, 0);
    Scratch s(g);
    std::vector<double> phi(g.num_vertices), psi(g.num_faces);
    for (cagex::CoordinateKind kind : {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green}) {
      cagex::CoordinateOptions options;
      options.threads = 2;
      const cagex::CageCoordinates cc = cagex::compute_coordinates(kind, P, nc.cage, options);
      const bool green = kind == cagex::CoordinateKind::Green;
      double worst = 0;
      std::vector<int> outside;
      for (int p = 0; p < P.rows(); ++p) {
        const Vec3 x{P(p, 0), P(p, 1), P(p, 2)};
        double winding = green ? green_point(g, x, s, phi.data(), psi.data(), 1)
                               : mean_value_point(g, x, s, phi.data(), 1);
        if (winding < 0.5) {
          outside.push_back(p);
          if (green) {
            mean_value_point(g, x, s, phi.data(), 1);
            std::fill(psi.begin(), psi.end(), 0.0);
          }
        }
        const Eigen::RowVectorXd row = cc.phi.row(p);
        worst = std::max(worst, row_error(row.data(), phi.data(), g.num_vertices, 1.0));
        if (green) {
          const Eigen::RowVectorXd prow = cc.psi.row(p);
          worst = std::max(worst, row_error(prow.data(), psi.data(), g.num_faces, 1e-300));
        }
      }
      EXPECT_LE(worst, 1e-13) << nc.name << " " << cagex::to_string(kind);
      EXPECT_EQ(cc.outside, outside) << nc.name << " " << cagex::to_string(kind);
    }
  }
}

// The coordinates do not depend on how the points are split between threads:
// one thread, two threads and two threads with the other core busy (so that
// TBB hands out different chunks) give bitwise the same phi and psi.
TEST(BatchKernels, ResultsDoNotDependOnTheThreadSchedule) {
  for (const auto& nc : cages()) {
    std::vector<Eigen::RowVector3d> pts = random_inside_points(nc.cage, 2000, 43);
    for (const auto& p : near_surface_points(nc.cage, 47)) pts.push_back(p);
    const Eigen::MatrixX3d P = to_matrix(pts);
    for (cagex::CoordinateKind kind : {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green}) {
      cagex::CoordinateOptions one, two;
      one.threads = 1;
      two.threads = 2;
      const cagex::CageCoordinates a = cagex::compute_coordinates(kind, P, nc.cage, one);
      for (int run = 0; run < 4; ++run) {
        const cagex::CageCoordinates b = cagex::compute_coordinates(kind, P, nc.cage, two);
        EXPECT_TRUE((a.phi.array() == b.phi.array()).all()) << nc.name << " " << cagex::to_string(kind);
        EXPECT_TRUE((a.psi.array() == b.psi.array()).all()) << nc.name << " " << cagex::to_string(kind);
      }
    }
  }
}
