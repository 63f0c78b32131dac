// Mean value coordinates against VTK's own implementation
// (vtkMeanValueCoordinatesInterpolator, Ju et al. 2005 pseudo-code) on the
// same cages and points: equal to 1e-9.
#include <gtest/gtest.h>
#include <vtkIdList.h>
#include <vtkMeanValueCoordinatesInterpolator.h>
#include <vtkNew.h>
#include <vtkPoints.h>

#include <iostream>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "coordinates_cages.h"

using namespace cagex::test;

TEST(MeanValueVsVtk, SameWeightsOnInteriorAndExteriorPoints) {
  const std::vector<std::pair<std::string, cagex::Cage>> cages = {
      {"box", box_cage(Eigen::RowVector3d(-1, -1, -1), Eigen::RowVector3d(1, 2, 1))},
      {"icosahedron", icosphere_cage(0)},
      {"l_shape", l_shape_cage()},
      {"icosphere162", icosphere_cage(2)}};
  for (const auto& [name, cage] : cages) {
    vtkNew<vtkPoints> pts;
    pts->SetDataTypeToDouble();  // the default float points would round the cage
    for (int i = 0; i < cage.V.rows(); ++i) pts->InsertNextPoint(cage.V(i, 0), cage.V(i, 1), cage.V(i, 2));
    vtkNew<vtkIdList> tris;
    for (int f = 0; f < cage.F.rows(); ++f) {
      for (int k = 0; k < 3; ++k) tris->InsertNextId(cage.F(f, k));
    }
    Eigen::MatrixX3d P = to_matrix(random_inside_points(cage, 200, 31));
    // A few exterior points too (MVC is defined there).
    const Eigen::RowVector3d hi = cage.V.colwise().maxCoeff();
    P.conservativeResize(P.rows() + 3, 3);
    P.row(P.rows() - 3) = 1.5 * hi;
    P.row(P.rows() - 2) = Eigen::RowVector3d(-3, 0.4, 0.2);
    P.row(P.rows() - 1) = Eigen::RowVector3d(0.3, 7, -2);
    const cagex::CageCoordinates cc = cagex::compute_coordinates(cagex::CoordinateKind::MeanValue, P, cage);
    std::vector<double> w(cage.V.rows());
    double worst = 0;
    for (int p = 0; p < P.rows(); ++p) {
      const double x[3] = {P(p, 0), P(p, 1), P(p, 2)};
      vtkMeanValueCoordinatesInterpolator::ComputeInterpolationWeights(x, pts, tris, w.data());
      double here = 0;
      Eigen::RowVector3d vtk_rec = Eigen::RowVector3d::Zero(), our_rec = Eigen::RowVector3d::Zero();
      for (int i = 0; i < cage.V.rows(); ++i) {
        here = std::max(here, std::abs(w[i] - cc.phi(p, i)));
        vtk_rec += w[i] * cage.V.row(i);
        our_rec += cc.phi(p, i) * cage.V.row(i);
      }
      if (here > 1e-9) {
        std::cout << name << " point " << p << " diff " << here << " vtk lin err " << (vtk_rec - P.row(p)).norm()
                  << " ours " << (our_rec - P.row(p)).norm() << "\n";
      }
      worst = std::max(worst, here);
    }
    EXPECT_LE(worst, 1e-9) << name;
  }
}
