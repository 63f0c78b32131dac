// Harmonic coordinates (Joshi et al. 2007) on CGAL Mesh_3 tetrahedralisations:
// partition of unity, linear precision, affine reproduction at cage scales
// 1e-6, 1 and 1e6 (coarse meshes to stay fast), and convergence of the
// coordinates themselves under refinement.
#include <gtest/gtest.h>

#include <string>

#include "cagex/coordinates.h"
#include "cagex/error.h"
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
