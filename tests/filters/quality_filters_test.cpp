// The colour-map filters and the conversion helpers through real VTK
// pipelines: values against the analytic answers and against vtkCurvatures,
// polygon faces kept, errors reported through vtkErrorMacro.
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkCurvatures.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTransform.h>
#include <vtkTransformPolyDataFilter.h>
#include <vtkTrivialProducer.h>

#include <algorithm>
#include <cmath>

#include "cagex/mesh/error.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/vtkCurvatureFilter.h"
#include "cagex/vtk/vtkDistortionFilter.h"
#include "cagex/vtk/vtkReferenceErrorFilter.h"
#include "test_meshes.h"

namespace {

using cagex::SurfaceMesh;
namespace cv = cagex::vtk;

// Counts ErrorEvents of an algorithm (the observer takes the message; the
// executive still prints its "returned failure" line).
struct ErrorCounter {
  int count = 0;
  vtkSmartPointer<vtkCallbackCommand> command = vtkSmartPointer<vtkCallbackCommand>::New();
  explicit ErrorCounter(vtkObject* o) {
    command->SetClientData(this);
    command->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      ++static_cast<ErrorCounter*>(self)->count;
    });
    o->AddObserver(vtkCommand::ErrorEvent, command);
  }
};

double value(vtkPolyData* pd, const char* name, vtkIdType i, bool cell = false) {
  vtkDataArray* a = cell ? pd->GetCellData()->GetArray(name) : pd->GetPointData()->GetArray(name);
  EXPECT_NE(a, nullptr) << name;
  return a ? a->GetComponent(i, 0) : NAN;
}

TEST(Convert, QuadsStayQuadsThroughPolyData) {
  SurfaceMesh m = cagex::test::quad_torus(12, 8, 2.0, 0.5);
  m.add_face({0, 9, 1});  // and a triangle: mixed faces keep their sizes too
  const auto pd = cv::to_polydata(m);
  ASSERT_EQ(pd->GetNumberOfCells(), m.num_faces());
  EXPECT_EQ(pd->GetCellType(0), VTK_QUAD);
  EXPECT_EQ(pd->GetCellType(m.num_faces() - 1), VTK_TRIANGLE);
  const SurfaceMesh back = cv::from_polydata(pd);
  EXPECT_TRUE(back.same_faces(m));
  EXPECT_EQ((back.V - m.V).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Convert, EmptyPolyDataThrowsNoFaces) {
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  try {
    cv::from_polydata(pd, "T0.vtp");
    FAIL();
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::NoFaces);
    EXPECT_NE(std::string(e.what()).find("T0.vtp"), std::string::npos);
  }
}

TEST(CurvatureFilter, SphereMeanAndGaussianAgreeWithTheoryAndVtkCurvatures) {
  const double r = 3.0;
  auto source = vtkSmartPointer<vtkTrivialProducer>::New();
  source->SetOutput(cv::to_polydata(cagex::test::icosphere(4, r)));

  auto ours = vtkSmartPointer<vtkCurvatureFilter>::New();
  ours->SetInputConnection(source->GetOutputPort());
  ours->SetCurvatureTypeToGaussian();
  ours->Update();
  vtkPolyData* out = ours->GetOutput();
  EXPECT_STREQ(out->GetPointData()->GetScalars()->GetName(), "gaussian_curvature");

  auto vtk_mean = vtkSmartPointer<vtkCurvatures>::New();
  vtk_mean->SetInputConnection(source->GetOutputPort());
  vtk_mean->SetCurvatureTypeToMean();
  vtk_mean->Update();
  auto vtk_gauss = vtkSmartPointer<vtkCurvatures>::New();
  vtk_gauss->SetInputConnection(source->GetOutputPort());
  vtk_gauss->SetCurvatureTypeToGaussian();
  vtk_gauss->Update();

  double dh = 0, dk = 0, nh = 0, nk = 0;
  double ours_h2 = 0, ours_k2 = 0, vtk_h2 = 0, vtk_k2 = 0, ours_hmax = 0, ours_kmax = 0, vtk_hmax = 0, vtk_kmax = 0;
  for (vtkIdType v = 0; v < out->GetNumberOfPoints(); ++v) {
    const double h = value(out, "mean_curvature", v), k = value(out, "gaussian_curvature", v);
    EXPECT_NEAR(h * r, 1.0, 0.02);
    EXPECT_NEAR(k * r * r, 1.0, 0.02);
    // vtkCurvatures: the same angle deficit over a barycentric (not mixed
    // Voronoi) area, and a dihedral-angle mean curvature. They estimate the
    // same values; ours is closer to the exact one in the RMS and at the
    // worst vertex (at the 12 valence-5 vertices vtkCurvatures is off by
    // about 15%), while single vertices may differ either way by 1e-3.
    const double vh = std::abs(vtk_mean->GetOutput()->GetPointData()->GetArray("Mean_Curvature")->GetComponent(v, 0));
    const double vk = vtk_gauss->GetOutput()->GetPointData()->GetArray("Gauss_Curvature")->GetComponent(v, 0);
    EXPECT_LE(std::abs(h - 1.0 / r), std::abs(vh - 1.0 / r) + 2e-3 / r) << "vertex " << v;
    EXPECT_LE(std::abs(k - 1.0 / (r * r)), std::abs(vk - 1.0 / (r * r)) + 2e-3 / (r * r)) << "vertex " << v;
    const double eh = std::abs(h - 1.0 / r), ek = std::abs(k - 1.0 / (r * r));
    const double evh = std::abs(vh - 1.0 / r), evk = std::abs(vk - 1.0 / (r * r));
    ours_h2 += eh * eh, ours_k2 += ek * ek, vtk_h2 += evh * evh, vtk_k2 += evk * evk;
    ours_hmax = std::max(ours_hmax, eh), ours_kmax = std::max(ours_kmax, ek);
    vtk_hmax = std::max(vtk_hmax, evh), vtk_kmax = std::max(vtk_kmax, evk);
    dh += (vh - h) * (vh - h), dk += (vk - k) * (vk - k), nh += h * h, nk += k * k;
  }
  EXPECT_LT(ours_h2, vtk_h2);
  EXPECT_LT(ours_k2, vtk_k2);
  EXPECT_LT(ours_hmax, vtk_hmax);
  EXPECT_LT(ours_kmax, vtk_kmax);
  EXPECT_LT(std::sqrt(dh / nh), 0.03);
  EXPECT_LT(std::sqrt(dk / nk), 0.03);
  cagex::ScalarRange range;
  std::string cmap;
  ASSERT_TRUE(cv::map_metadata(out, "mean_curvature", &range, &cmap));
  EXPECT_EQ(cmap, "cool_warm");
  EXPECT_DOUBLE_EQ(range.min, -range.max);
  EXPECT_NEAR(range.max * r, 1.0, 0.02);
}

TEST(CurvatureFilter, BumpySurfaceAgreesWithVtkCurvaturesOnAverage) {
  // Away from a sphere the discretisations differ vertex by vertex, but they
  // estimate the same field: compare in the least-squares sense.
  auto pd = cv::to_polydata(cagex::test::bumpy_ellipsoid(4));
  auto ours = vtkSmartPointer<vtkCurvatureFilter>::New();
  ours->SetInputData(pd);
  ours->Update();
  auto ref = vtkSmartPointer<vtkCurvatures>::New();
  ref->SetInputData(pd);
  ref->SetCurvatureTypeToGaussian();
  ref->Update();
  double num = 0, den = 0;
  for (vtkIdType v = 0; v < pd->GetNumberOfPoints(); ++v) {
    const double a = value(ours->GetOutput(), "gaussian_curvature", v);
    const double b = ref->GetOutput()->GetPointData()->GetArray("Gauss_Curvature")->GetComponent(v, 0);
    num += (a - b) * (a - b);
    den += b * b;
  }
  EXPECT_LT(std::sqrt(num / den), 0.1);
}

TEST(CurvatureFilter, QuadTorusKeepsQuadsAndHasBothSigns) {
  auto f = vtkSmartPointer<vtkCurvatureFilter>::New();
  f->SetInputData(cv::to_polydata(cagex::test::quad_torus(48, 24, 2.0, 0.5)));
  f->Update();
  vtkPolyData* out = f->GetOutput();
  EXPECT_EQ(out->GetCellType(0), VTK_QUAD);
  // Outer equator: K = cos(0) / (r (R + r)) = 1 / 1.25; inner: -1 / (0.5 * 1.5).
  EXPECT_NEAR(value(out, "gaussian_curvature", 0), 1.0 / 1.25, 0.03);
  EXPECT_NEAR(value(out, "gaussian_curvature", 12), -1.0 / 0.75, 0.05);
}

TEST(CurvatureFilter, NoFacesIsAnErrorNotACrash) {
  auto f = vtkSmartPointer<vtkCurvatureFilter>::New();
  ErrorCounter errors(f);
  f->SetInputData(vtkSmartPointer<vtkPolyData>::New());
  f->Update();
  EXPECT_EQ(errors.count, 1);
}

TEST(DistortionFilter, ScaledRestGivesAreaRatioTwoAndReexecutesOnChange) {
  auto rest = vtkSmartPointer<vtkTrivialProducer>::New();
  rest->SetOutput(cv::to_polydata(cagex::test::quad_torus(24, 12, 2.0, 0.5)));
  auto transform = vtkSmartPointer<vtkTransform>::New();
  transform->Scale(2.0, 2.0, 2.0);
  auto deform = vtkSmartPointer<vtkTransformPolyDataFilter>::New();
  deform->SetInputConnection(rest->GetOutputPort());
  deform->SetTransform(transform);
  auto d = vtkSmartPointer<vtkDistortionFilter>::New();
  d->SetInputConnection(deform->GetOutputPort());
  d->SetRestConnection(rest->GetOutputPort());
  d->Update();
  vtkPolyData* out = d->GetOutput();
  EXPECT_EQ(out->GetCellType(0), VTK_QUAD);
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c) {
    EXPECT_NEAR(value(out, "area_log2_ratio", c, true), 2.0, 1e-9);
    EXPECT_NEAR(value(out, "conformal_distortion", c, true), 1.0, 1e-9);
    EXPECT_EQ(value(out, "inverted", c, true), 0.0);
  }
  EXPECT_NEAR(value(out, "edge_length_change", 0), 1.0, 1e-9);
  EXPECT_EQ(cv::field_scalar(out, "inverted_face_count", -1), 0.0);
  EXPECT_TRUE(cv::warnings_of(out).empty());

  // Changing the upstream transform re-executes the filter with new values.
  transform->Identity();
  transform->Scale(3.0, 1.0, 1.0);
  d->SetActiveMeasure(vtkDistortionFilter::CONFORMAL);
  d->Update();
  out = d->GetOutput();
  EXPECT_STREQ(out->GetCellData()->GetScalars()->GetName(), "conformal_distortion");
  double max_conf = 0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
    max_conf = std::max(max_conf, value(out, "conformal_distortion", c, true));
  EXPECT_NEAR(max_conf, 3.0, 0.05);  // faces whose edges lie along x and y
}

TEST(DistortionFilter, FoldedFacesAreCountedAndWarned) {
  const SurfaceMesh g = cagex::test::quad_grid(6);
  SurfaceMesh folded = g;
  folded.V.row(3 * 7 + 3) << 1.1, 1.1, 0.0;
  auto d = vtkSmartPointer<vtkDistortionFilter>::New();
  d->SetInputData(cv::to_polydata(folded));
  d->SetRestData(cv::to_polydata(g));
  d->Update();
  const double count = cv::field_scalar(d->GetOutput(), "inverted_face_count", -1);
  EXPECT_GT(count, 0.0);
  const auto warnings = cv::warnings_of(d->GetOutput());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("inverted"), std::string::npos);
}

TEST(DistortionFilter, MismatchedMeshesGiveOneError) {
  auto d = vtkSmartPointer<vtkDistortionFilter>::New();
  ErrorCounter errors(d);
  d->SetInputData(cv::to_polydata(cagex::test::quad_grid(3)));
  d->SetRestData(cv::to_polydata(cagex::test::quad_grid(4)));
  d->Update();
  EXPECT_EQ(errors.count, 1);
}

TEST(ReferenceErrorFilter, TranslationIsDistanceOverDiagonal) {
  const SurfaceMesh s = cagex::test::icosphere(2, 1.0);
  const SurfaceMesh t = cagex::test::moved(s, Eigen::Matrix3d::Identity(), {0.0, 0.3, 0.4});
  auto f = vtkSmartPointer<vtkReferenceErrorFilter>::New();
  f->SetInputData(cv::to_polydata(t));
  f->SetReferenceData(cv::to_polydata(s));
  f->Update();
  const double expected = 0.5 / cagex::bounding_box_diagonal(s.V);
  EXPECT_NEAR(cv::field_scalar(f->GetOutput(), "reference_error_rms"), expected, 1e-12);
  EXPECT_NEAR(cv::field_scalar(f->GetOutput(), "reference_error_max"), expected, 1e-12);
  EXPECT_NEAR(value(f->GetOutput(), "reference_error", 7), expected, 1e-12);
}

}  // namespace
