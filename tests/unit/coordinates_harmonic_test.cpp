// Harmonic coordinates (Joshi et al. 2007) on CGAL Mesh_3 tetrahedralisations:
// partition of unity, linear precision, affine reproduction at cage scales
// 1e-6, 1 and 1e6 (coarse meshes to stay fast), convergence of the
// coordinates themselves under refinement, the per-cage cache (issue 12:
// bitwise the same as a fresh build, thread-safe) and the mesh-size bound
// (issue 19).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <thread>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/error.h"
#include "coordinates_cages.h"

using cagex::Cage;
using cagex::CageCoordinates;
using cagex::CoordinateKind;
using namespace cagex::test;

namespace {

double diag_of(const Cage& c) { return (c.V.colwise().maxCoeff() - c.V.colwise().minCoeff()).norm(); }

cagex::CoordinateOptions coarse(double resolution = 0.15) {
  cagex::CoordinateOptions o;
  o.harmonic_resolution = resolution;
  return o;
}

bool bitwise_equal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

class CancelAtOnce : public cagex::Progress {
 public:
  bool cancelled() const override { return true; }
};

}  // namespace

TEST(Harmonic, PartitionOfUnityLinearPrecisionAffineAtAllScales) {
  const std::vector<std::pair<std::string, Cage>> cages = {
      {"box", box_cage(Eigen::RowVector3d(-1, -0.5, -2), Eigen::RowVector3d(1, 0.5, 1))},
      {"icosahedron", icosphere_cage(0)},
      {"l_shape", l_shape_cage()}};
  for (const auto& [name, base] : cages) {
    for (double scale : {1e-6, 1.0, 1e6}) {
      Cage cage = base;
      cage.V = (base.V.rowwise() + Eigen::RowVector3d(0.3, -0.2, 0.1)) * scale;
      const double diag = diag_of(cage);
      Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 80, 3));
      // Plus every cage vertex and a few face points.
      const int interior = static_cast<int>(P.rows());
      P.conservativeResize(interior + cage.V.rows() + 3, 3);
      P.middleRows(interior, cage.V.rows()) = cage.V;
      for (int k = 0; k < 3; ++k) {
        P.row(interior + cage.V.rows() + k) =
            0.2 * cage.V.row(cage.F(k, 0)) + 0.3 * cage.V.row(cage.F(k, 1)) + 0.5 * cage.V.row(cage.F(k, 2));
      }
      const std::string what = name + " x" + std::to_string(scale);
      const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse());
      ASSERT_EQ(cc.phi.rows(), P.rows());
      ASSERT_EQ(cc.phi.cols(), cage.V.rows());
      EXPECT_EQ(cc.psi.cols(), 0);
      EXPECT_GT(cc.harmonic_tetrahedra, 0);
      EXPECT_TRUE(cc.outside.empty()) << what;
      const Eigen::MatrixX3d R = cagex::deform(cc, cage, cage.V);
      for (int p = 0; p < P.rows(); ++p) {
        EXPECT_NEAR(cc.phi.row(p).sum(), 1.0, 1e-10) << what << " point " << p;
        EXPECT_LE((R.row(p) - P.row(p)).norm(), 1e-10 * diag) << what << " point " << p;
      }
      // Cage vertices: the delta (they are mesh vertices).
      for (int i = 0; i < cage.V.rows(); ++i) {
        for (int j = 0; j < cage.V.rows(); ++j) {
          EXPECT_NEAR(cc.phi(interior + i, j), i == j ? 1.0 : 0.0, 1e-9) << what << " vertex " << i;
        }
      }
      // Affine maps of the cage move the points by the same map.
      Eigen::Matrix3d A;
      A << 1.2, 0.3, -0.1, 0.0, 0.8, 0.4, 0.2, -0.3, 1.5;
      const Eigen::RowVector3d b(0.5 * diag, -diag, 0.2 * diag);
      const Eigen::MatrixX3d Va = (cage.V * A.transpose()).rowwise() + b;
      const Eigen::MatrixX3d Pa = (P * A.transpose()).rowwise() + b;
      EXPECT_LE((cagex::deform(cc, cage, Va) - Pa).cwiseAbs().maxCoeff(), 1e-10 * diag) << what;
      // Harmonic functions obey the maximum principle; P1 elements on a
      // non-obtuse-free mesh only approximately (small negative values).
      EXPECT_GE(cc.phi.topRows(interior).minCoeff(), -0.05) << what;
    }
  }
}

TEST(Harmonic, CoordinatesConvergeUnderRefinement) {
  const Cage cage = icosphere_cage(0);
  const Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 100, 8, 0.05));
  const CageCoordinates ref = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.04));
  double previous = 1e300;
  for (double res : {0.3, 0.15, 0.08}) {
    const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(res));
    const double err = (cc.phi - ref.phi).cwiseAbs().maxCoeff();
    // Linear precision holds at every resolution (P1 elements are exact for linear data).
    EXPECT_LE((cagex::deform(cc, cage, cage.V) - P).cwiseAbs().maxCoeff(), 1e-10 * diag_of(cage));
    EXPECT_LT(err, previous) << "resolution " << res << " (" << cc.harmonic_tetrahedra << " tetrahedra)";
    previous = err;
  }
  EXPECT_LT(previous, 0.05);
}

TEST(Harmonic, OutsidePointsAreReportedAndBadResolutionRejected) {
  const Cage cage = l_shape_cage();
  Eigen::MatrixX3d P(2, 3);
  P << 0.5, 0.5, 0.5, 1.5, 1.5, 0.5;  // inside, in the notch (outside)
  const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.2));
  EXPECT_EQ(cc.outside, std::vector<int>{1});
  cagex::CoordinateOptions bad;
  bad.harmonic_resolution = 0;
  EXPECT_THROW(cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, bad), cagex::Error);
}

TEST(Harmonic, CachedCoordinatesAreBitwiseThoseOfAFreshBuild) {
  const Cage cage = l_shape_cage();
  const Eigen::MatrixX3d S = to_matrix(random_inside_points(cage, 200, 11));
  const Eigen::MatrixX3d T = to_matrix(random_inside_points(cage, 150, 12));
  const cagex::CoordinateOptions o = coarse(0.1);
  cagex::clear_harmonic_cache();
  const CageCoordinates s1 = cagex::compute_coordinates(CoordinateKind::Harmonic, S, cage, o);
  EXPECT_FALSE(s1.harmonic_cache_hit);
  EXPECT_GT(s1.harmonic_tetrahedra, 0);
  EXPECT_GT(s1.harmonic_mesh_vertices, 0);
  EXPECT_GT(s1.harmonic_mesh_seconds, 0);
  EXPECT_GE(s1.harmonic_seconds, s1.harmonic_mesh_seconds);
  // The second point set for the same cage (T0 after S0) reuses the mesh.
  const CageCoordinates t1 = cagex::compute_coordinates(CoordinateKind::Harmonic, T, cage, o);
  EXPECT_TRUE(t1.harmonic_cache_hit);
  EXPECT_EQ(t1.harmonic_tetrahedra, s1.harmonic_tetrahedra);
  EXPECT_EQ(t1.harmonic_mesh_seconds, s1.harmonic_mesh_seconds);
  const CageCoordinates s2 = cagex::compute_coordinates(CoordinateKind::Harmonic, S, cage, o);
  EXPECT_TRUE(s2.harmonic_cache_hit);
  EXPECT_TRUE(bitwise_equal(s1.phi, s2.phi));
  // Fresh builds (cleared cache), on one thread and on two.
  for (int threads : {1, 2}) {
    cagex::clear_harmonic_cache();
    cagex::CoordinateOptions ot = o;
    ot.threads = threads;
    const CageCoordinates t2 = cagex::compute_coordinates(CoordinateKind::Harmonic, T, cage, ot);
    EXPECT_FALSE(t2.harmonic_cache_hit);
    EXPECT_TRUE(bitwise_equal(t1.phi, t2.phi)) << threads << " threads";
    const CageCoordinates s3 = cagex::compute_coordinates(CoordinateKind::Harmonic, S, cage, ot);
    EXPECT_TRUE(s3.harmonic_cache_hit);
    EXPECT_TRUE(bitwise_equal(s1.phi, s3.phi)) << threads << " threads";
  }
  // Another resolution or a moved cage vertex is another cage.
  EXPECT_FALSE(cagex::compute_coordinates(CoordinateKind::Harmonic, S, cage, coarse(0.12)).harmonic_cache_hit);
  Cage moved = cage;
  moved.V(0, 0) = std::nextafter(moved.V(0, 0), -1.0);
  EXPECT_FALSE(cagex::compute_coordinates(CoordinateKind::Harmonic, S, moved, o).harmonic_cache_hit);
}

TEST(Harmonic, TwoThreadsForOneCageMeshItOnce) {
  const Cage cage = icosphere_cage(0);
  const Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 100, 5));
  cagex::clear_harmonic_cache();
  CageCoordinates a, b;
  std::thread ta([&] { a = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.1)); });
  std::thread tb([&] { b = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.1)); });
  ta.join();
  tb.join();
  EXPECT_NE(a.harmonic_cache_hit, b.harmonic_cache_hit);
  EXPECT_TRUE(bitwise_equal(a.phi, b.phi));
}

TEST(Harmonic, TooFineResolutionIsRefusedBeforeMeshing) {
  const Cage cage = icosphere_cage(0);
  Eigen::MatrixX3d P(1, 3);
  P << 0.1, 0.0, 0.0;
  for (double res : {1e-6, 1e-3}) {
    try {
      cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(res));
      ADD_FAILURE() << "resolution " << res << " accepted";
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), cagex::ErrorKind::InvalidArgument);
      EXPECT_NE(std::string(e.what()).find("coordinates.harmonic_resolution"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("tetrahedra"), std::string::npos) << e.what();
    }
  }
}

TEST(Harmonic, CancelledBuildLeavesNothingBehind) {
  const Cage cage = box_cage(Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 2, 1));
  const Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 20, 2));
  cagex::clear_harmonic_cache();
  CancelAtOnce cancel;
  try {
    cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.2), &cancel);
    ADD_FAILURE() << "not cancelled";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Cancelled);
  }
  const CageCoordinates cc = cagex::compute_coordinates(CoordinateKind::Harmonic, P, cage, coarse(0.2));
  EXPECT_FALSE(cc.harmonic_cache_hit);
  EXPECT_LE((cagex::deform(cc, cage, cage.V) - P).cwiseAbs().maxCoeff(), 1e-10);
}
