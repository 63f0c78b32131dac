// Cage coordinates (issue 3): analytic invariants of Mean Value, Green and
// Harmonic coordinates at cage scales 1e-6, 1 and 1e6.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <numeric>
#include <random>
#include <string>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/error.h"
#include "coordinates_cages.h"

using cagex::Cage;
using cagex::CageCoordinates;
using cagex::CoordinateKind;
using namespace cagex::test;

namespace {

double diag_of(const Cage& c) { return (c.V.colwise().maxCoeff() - c.V.colwise().minCoeff()).norm(); }

Cage scaled(const Cage& c, double s) {
  Cage out = c;
  // Scale about a point away from the origin so that large offsets are tested too.
  const Eigen::RowVector3d offset(0.3, -0.2, 0.1);
  out.V = ((c.V.rowwise() + offset) * s);
  return out;
}

// Reconstruction sum_i phi_i v_i (+ sum_j psi_j n_j for GC) for every point.
Eigen::MatrixX3d reconstruct(const CageCoordinates& cc, const Cage& cage) {
  return cagex::deform(cc, cage, cage.V);
}

struct NamedCage {
  std::string name;
  Cage cage;
};

std::vector<NamedCage> test_cages() {
  return {{"box", box_cage(Eigen::RowVector3d(-1, -0.5, -2), Eigen::RowVector3d(1, 0.5, 1))},
          {"icosahedron", icosphere_cage(0)},
          {"l_shape", l_shape_cage()},
          {"icosphere162", icosphere_cage(2)}};
}

// Points on the surface: face interiors, edge midpoints and off-centre edge
// points, vertices.
Eigen::MatrixX3d surface_points(const Cage& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::vector<Eigen::RowVector3d> pts;
  for (int f = 0; f < c.F.rows(); f += std::max<int>(1, c.F.rows() / 12)) {
    const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), d = c.V.row(c.F(f, 2));
    double s = u(rng), t = u(rng);
    if (s + t > 1) s = 1 - s, t = 1 - t;
    pts.push_back(a + s * (b - a) + t * (d - a));  // face
    const double e = u(rng);
    pts.push_back(a + e * (b - a));                // edge
  }
  for (int i = 0; i < c.V.rows(); i += std::max<int>(1, c.V.rows() / 12)) pts.push_back(c.V.row(i));
  return to_matrix(pts);
}

// Points inside at distances 1e-4 ... 1e-12 (times the diagonal) from a face.
Eigen::MatrixX3d near_face_points(const Cage& c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.1, 0.8);
  const double diag = diag_of(c);
  std::vector<Eigen::RowVector3d> pts;
  for (int f = 0; f < c.F.rows(); f += std::max<int>(1, c.F.rows() / 8)) {
    const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), d = c.V.row(c.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(d - a).normalized();
    double s = u(rng), t = u(rng);
    if (s + t > 0.9) s *= 0.5, t *= 0.5;
    const Eigen::RowVector3d on = a + s * (b - a) + t * (d - a);
    for (double delta = 1e-4; delta >= 1e-12; delta /= 10) pts.push_back(on - delta * diag * n);
  }
  return to_matrix(pts);
}

void expect_precision(CoordinateKind kind, const Eigen::MatrixX3d& P, const Cage& cage,
                      const std::string& what, double rel_tol = 1e-10) {
  const CageCoordinates cc = cagex::compute_coordinates(kind, P, cage);
  ASSERT_EQ(cc.phi.rows(), P.rows());
  ASSERT_EQ(cc.phi.cols(), cage.V.rows());
  const double diag = diag_of(cage);
  const Eigen::MatrixX3d R = reconstruct(cc, cage);
  double worst_lin = 0, worst_sum = 0;
  int worst_row = -1;
  for (int p = 0; p < P.rows(); ++p) {
    const double lin = (R.row(p) - P.row(p)).norm() / diag;
    const double sum = std::abs(cc.phi.row(p).sum() - 1.0);
    if (lin > worst_lin) worst_lin = lin, worst_row = p;
    worst_sum = std::max(worst_sum, sum);
  }
  EXPECT_LE(worst_lin, rel_tol) << cagex::to_string(kind) << " " << what << ": linear precision, worst point "
                                << worst_row;
  EXPECT_LE(worst_sum, rel_tol) << cagex::to_string(kind) << " " << what << ": partition of unity";
  EXPECT_TRUE(cc.outside.empty()) << what << ": " << cc.outside.size() << " points reported outside";
}

}  // namespace

TEST(CageCheck, AcceptsTheProceduralCages) {
  for (const auto& nc : test_cages()) EXPECT_NO_THROW(cagex::check_cage(nc.cage, nc.name)) << nc.name;
}

TEST(CageCheck, RejectsOpenInconsistentInwardAndDegenerateCages) {
  const Cage good = icosphere_cage(0);
  auto expect_invalid = [](const Cage& c, const std::string& needle) {
    try {
      cagex::check_cage(c, "bad.obj");
      ADD_FAILURE() << "expected InvalidCage containing '" << needle << "'";
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), cagex::ErrorKind::InvalidCage);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.obj"), std::string::npos) << e.what();
    }
  };
  Cage open = good;
  open.F.conservativeResize(good.F.rows() - 1, 3);
  expect_invalid(open, "open");
  Cage flipped_one = good;
  std::swap(flipped_one.F(3, 1), flipped_one.F(3, 2));
  expect_invalid(flipped_one, "inconsistent orientation");
  Cage inward = good;
  inward.F.col(1).swap(inward.F.col(2));
  expect_invalid(inward, "inward");
  Cage out_of_range = good;
  out_of_range.F(0, 0) = 99;
  expect_invalid(out_of_range, "refers to vertex 99");
  Cage repeated = good;
  repeated.F(0, 1) = repeated.F(0, 0);
  expect_invalid(repeated, "repeats a vertex");
  Cage degenerate = good;
  degenerate.V.row(degenerate.F(5, 2)) = degenerate.V.row(degenerate.F(5, 0));
  expect_invalid(degenerate, "degenerate");
  EXPECT_THROW(cagex::compute_coordinates(CoordinateKind::MeanValue, Eigen::MatrixX3d::Zero(1, 3), open),
               cagex::Error);
}

TEST(CoordinateKind, NamesRoundTrip) {
  for (auto k : {CoordinateKind::MeanValue, CoordinateKind::Green, CoordinateKind::Harmonic}) {
    EXPECT_EQ(cagex::coordinate_kind_from_string(cagex::to_string(k)), k);
  }
  EXPECT_THROW(cagex::coordinate_kind_from_string("xyz"), cagex::Error);
}

TEST(WindingNumber, OneInsideZeroOutside) {
  const Cage c = l_shape_cage();
  Eigen::MatrixX3d P(4, 3);
  P << 0.5, 0.5, 0.5, 1.5, 0.5, 0.5, 1.5, 1.5, 0.5, 3, 3, 3;  // in, in, notch (out), far out
  const Eigen::VectorXd w = cagex::winding_numbers(P, c);
  EXPECT_NEAR(w[0], 1, 1e-12);
  EXPECT_NEAR(w[1], 1, 1e-12);
  EXPECT_NEAR(w[2], 0, 1e-12);
  EXPECT_NEAR(w[3], 0, 1e-12);
}

class LinearPrecision : public ::testing::TestWithParam<std::tuple<CoordinateKind, double>> {};

TEST_P(LinearPrecision, InteriorNearFaceOnFaceEdgeVertex) {
  const auto [kind, scale] = GetParam();
  for (const auto& nc : test_cages()) {
    const Cage cage = scaled(nc.cage, scale);
    const std::string what = nc.name + " x" + std::to_string(scale);
    expect_precision(kind, to_matrix(random_inside_points(cage, 60, 7)), cage, what + " interior");
    expect_precision(kind, near_face_points(cage, 11), cage, what + " near faces");
    expect_precision(kind, surface_points(cage, 13), cage, what + " on the surface");
  }
}

INSTANTIATE_TEST_SUITE_P(Scales, LinearPrecision,
                         ::testing::Combine(::testing::Values(CoordinateKind::MeanValue, CoordinateKind::Green),
                                            ::testing::Values(1e-6, 1.0, 1e6)),
                         [](const auto& test) {
                           const double s = std::get<1>(test.param);
                           return std::string(cagex::to_string(std::get<0>(test.param))) + "_scale" +
                                  (s < 1 ? "1em6" : s > 1 ? "1e6" : "1");
                         });

TEST(MeanValue, VertexDeltaAndFaceBarycentrics) {
  const Cage c = icosphere_cage(1);
  Eigen::MatrixX3d P(2, 3);
  P.row(0) = c.V.row(7);
  const Eigen::RowVector3d a = c.V.row(c.F(4, 0)), b = c.V.row(c.F(4, 1)), d = c.V.row(c.F(4, 2));
  P.row(1) = 0.2 * a + 0.3 * b + 0.5 * d;
  const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::MeanValue, P, c);
  for (int i = 0; i < c.V.rows(); ++i) EXPECT_EQ(cc.phi(0, i), i == 7 ? 1.0 : 0.0);
  EXPECT_NEAR(cc.phi(1, c.F(4, 0)), 0.2, 1e-12);
  EXPECT_NEAR(cc.phi(1, c.F(4, 1)), 0.3, 1e-12);
  EXPECT_NEAR(cc.phi(1, c.F(4, 2)), 0.5, 1e-12);
  EXPECT_NEAR(cc.phi.row(1).cwiseAbs().sum(), 1.0, 1e-12);
}

TEST(MeanValue, PositiveInsideConvexCages) {
  for (const Cage& c : {icosphere_cage(1), box_cage(Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 2, 3))}) {
    const CageCoordinates cc =
        cagex::compute_coordinates(CoordinateKind::MeanValue, to_matrix(random_inside_points(c, 50, 3)), c);
    EXPECT_GE(cc.phi.minCoeff(), 0.0);
  }
}

TEST(MeanValue, ValidOutsideTheCageAndReported) {
  const Cage c = l_shape_cage();
  Eigen::MatrixX3d P(5, 3);
  P << 1.5, 1.5, 0.5,  // the notch of the L
      3, 0.5, 0.5, -2, -1, 4, 0.5, 0.5, 1.5, 10, 20, -30;
  const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::MeanValue, P, c);
  EXPECT_EQ(cc.outside, (std::vector<int>{0, 1, 2, 3, 4}));
  const Eigen::MatrixX3d R = reconstruct(cc, c);
  for (int p = 0; p < P.rows(); ++p) {
    EXPECT_NEAR(cc.phi.row(p).sum(), 1.0, 1e-10) << p;
    EXPECT_LE((R.row(p) - P.row(p)).norm(), 1e-10 * P.row(p).norm() + 1e-10) << p;
  }
  // Smooth outside: a small step changes the coordinates by a small amount.
  Eigen::MatrixX3d Q = P.topRows(1);
  Q(0, 2) += 1e-6;
  const CageCoordinates cq = cagex::compute_coordinates(CoordinateKind::MeanValue, Q, c);
  EXPECT_LE((cq.phi.row(0) - cc.phi.row(0)).cwiseAbs().maxCoeff(), 1e-5);
}

TEST(Green, OutsidePointsAreReportedNotGarbage) {
  const Cage c = l_shape_cage();
  Eigen::MatrixX3d P(3, 3);
  P << 0.5, 0.5, 0.5, 1.5, 1.5, 0.5, 5, 5, 5;
  const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::Green, P, c);
  EXPECT_EQ(cc.outside, (std::vector<int>{1, 2}));
  // Outside rows fall back to mean value coordinates (psi = 0), which still
  // reproduce the point for the rest cage.
  const Eigen::MatrixX3d R = reconstruct(cc, c);
  for (int p = 0; p < 3; ++p) EXPECT_LE((R.row(p) - P.row(p)).norm(), 1e-10 * 10) << p;
  EXPECT_EQ(cc.psi.row(1).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Green, PsiIsPositiveInside) {
  const Cage c = icosphere_cage(1);
  const CageCoordinates cc =
      cagex::compute_coordinates(CoordinateKind::Green, to_matrix(random_inside_points(c, 30, 5)), c);
  EXPECT_GT(cc.psi.minCoeff(), 0.0);  // single-layer potential of 1/r
  ASSERT_EQ(cc.psi.cols(), c.F.rows());
}

// Affine maps (MVC) and similarities (GC) of the cage move every point alike.
TEST(Deform, MeanValueReproducesAffineMapsGreenSimilarities) {
  std::mt19937 rng(42);
  std::normal_distribution<double> g(0, 1);
  for (const auto& nc : test_cages()) {
    for (double scale : {1e-6, 1.0, 1e6}) {
      const Cage cage = scaled(nc.cage, scale);
      const double diag = diag_of(cage);
      Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 40, 9));
      P.conservativeResize(P.rows() + near_face_points(cage, 3).rows(), 3);
      P.bottomRows(near_face_points(cage, 3).rows()) = near_face_points(cage, 3);
      Eigen::Matrix3d A;
      for (int i = 0; i < 9; ++i) A(i / 3, i % 3) = (i % 4 == 0 ? 1.0 : 0.0) + 0.3 * g(rng);
      const Eigen::RowVector3d b = Eigen::RowVector3d(g(rng), g(rng), g(rng)) * diag;
      const Eigen::Matrix3d Rot =
          Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
      const double sigma = 2.5;
      for (auto kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
        const CageCoordinates cc = cagex::compute_coordinates(kind, P, cage);
        // Identity.
        EXPECT_LE((cagex::deform(cc, cage, cage.V) - P).cwiseAbs().maxCoeff(), 1e-10 * diag);
        // Similarity: rotation, uniform scale, translation.
        const Eigen::MatrixX3d Vs = ((cage.V * Rot.transpose()) * sigma).rowwise() + b;
        const Eigen::MatrixX3d Ps = ((P * Rot.transpose()) * sigma).rowwise() + b;
        EXPECT_LE((cagex::deform(cc, cage, Vs) - Ps).cwiseAbs().maxCoeff(), 1e-10 * sigma * diag)
            << cagex::to_string(kind) << " " << nc.name << " x" << scale;
        if (kind == CoordinateKind::MeanValue) {
          const Eigen::MatrixX3d Va = (cage.V * A.transpose()).rowwise() + b;
          const Eigen::MatrixX3d Pa = (P * A.transpose()).rowwise() + b;
          EXPECT_LE((cagex::deform(cc, cage, Va) - Pa).cwiseAbs().maxCoeff(), 1e-10 * diag * A.norm())
              << nc.name << " x" << scale;
        }
      }
    }
  }
}

TEST(Deform, GreenStretchFactorIsTheScale) {
  const Cage c = icosphere_cage(1);
  const Eigen::MatrixX3d SN = cagex::green_scaled_normals(c, 3.0 * c.V);
  for (int f = 0; f < SN.rows(); ++f) EXPECT_NEAR(SN.row(f).norm(), 3.0, 1e-12);
  EXPECT_THROW(cagex::green_scaled_normals(c, c.V.topRows(3)), cagex::Error);
}

// Approaching a face the coordinates converge to their on-face values.
TEST(Continuity, CoordinatesConvergeToTheOnFaceValues) {
  for (auto kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
    for (const auto& nc : test_cages()) {
      const Cage& c = nc.cage;
      const double diag = diag_of(c);
      const int f = 1;
      const Eigen::RowVector3d a = c.V.row(c.F(f, 0)), b = c.V.row(c.F(f, 1)), d = c.V.row(c.F(f, 2));
      const Eigen::RowVector3d n = (b - a).cross(d - a).normalized();
      const Eigen::RowVector3d on = 0.5 * a + 0.3 * b + 0.2 * d;
      Eigen::MatrixX3d P(7, 3);
      P.row(0) = on;
      for (int k = 1; k < 7; ++k) P.row(k) = on - std::pow(10.0, -k - 1) * diag * n;  // 1e-2 .. 1e-7
      const CageCoordinates cc = cagex::compute_coordinates(kind, P, c);
      double previous = 1e300;
      for (int k = 1; k < 7; ++k) {
        double dist = (cc.phi.row(k) - cc.phi.row(0)).cwiseAbs().maxCoeff();
        if (cc.psi.cols()) dist = std::max(dist, (cc.psi.row(k) - cc.psi.row(0)).cwiseAbs().maxCoeff() / diag);
        EXPECT_LT(dist, previous) << cagex::to_string(kind) << " " << nc.name << " step " << k;
        previous = dist;
      }
      EXPECT_LT(previous, 1e-4) << cagex::to_string(kind) << " " << nc.name;
    }
  }
}

// Renumbering the cage's vertices and faces (and rotating each face's corners)
// permutes the columns and changes nothing else.
TEST(OrderIndependence, PermutedCageGivesPermutedCoordinates) {
  std::mt19937 rng(5);
  for (const auto& nc : test_cages()) {
    const Cage& c = nc.cage;
    std::vector<int> vp(c.V.rows()), fp(c.F.rows());
    std::iota(vp.begin(), vp.end(), 0);
    std::iota(fp.begin(), fp.end(), 0);
    std::shuffle(vp.begin(), vp.end(), rng);
    std::shuffle(fp.begin(), fp.end(), rng);
    Cage q = c;  // q.V[vp[i]] = c.V[i]
    for (int i = 0; i < c.V.rows(); ++i) q.V.row(vp[i]) = c.V.row(i);
    for (int f = 0; f < c.F.rows(); ++f) {
      const int r = f % 3;
      for (int k = 0; k < 3; ++k) q.F(fp[f], k) = vp[c.F(f, (k + r) % 3)];
    }
    Eigen::MatrixX3d P = to_matrix(random_inside_points(c, 30, 17));
    P.conservativeResize(P.rows() + surface_points(c, 2).rows(), 3);
    P.bottomRows(surface_points(c, 2).rows()) = surface_points(c, 2);
    for (auto kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
      const CageCoordinates a = cagex::compute_coordinates(kind, P, c);
      const CageCoordinates b = cagex::compute_coordinates(kind, P, q);
      double worst = 0;
      for (int i = 0; i < c.V.rows(); ++i) worst = std::max(worst, (a.phi.col(i) - b.phi.col(vp[i])).cwiseAbs().maxCoeff());
      for (int f = 0; f < a.psi.cols(); ++f) worst = std::max(worst, (a.psi.col(f) - b.psi.col(fp[f])).cwiseAbs().maxCoeff());
      EXPECT_LE(worst, 1e-11) << cagex::to_string(kind) << " " << nc.name;
    }
  }
}

TEST(Threads, SameResultOnOneAndTwoThreads) {
  const Cage c = icosphere_cage(2);
  const Eigen::MatrixX3d P = to_matrix(random_inside_points(c, 500, 23));
  for (auto kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
    cagex::CoordinateOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const CageCoordinates a = cagex::compute_coordinates(kind, P, c, one);
    const CageCoordinates b = cagex::compute_coordinates(kind, P, c, two);
    EXPECT_EQ(a.phi, b.phi);
    EXPECT_EQ(a.psi, b.psi);
  }
}

TEST(Cancellation, ProgressCanCancel) {
  struct Cancel : cagex::Progress {
    bool cancelled() const override { return true; }
  } cancel;
  const Cage c = icosphere_cage(0);
  try {
    cagex::compute_coordinates(CoordinateKind::MeanValue, Eigen::MatrixX3d::Zero(10, 3), c, {}, &cancel);
    ADD_FAILURE() << "expected Cancelled";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Cancelled);
  }
}
