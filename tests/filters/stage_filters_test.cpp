// The stage filters as one real VTK pipeline (align -> cage -> coordinates ->
// fit -> transfer -> detail -> interpolation) on procedural meshes: what each
// stage computes, and that a parameter change re-executes exactly the stages
// downstream of it (counted through each filter's StartEvent).
#include <gtest/gtest.h>

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>

#include <map>
#include <string>

#include "cagex/vtk/convert.h"
#include "cagex/vtk/vtkCageAlignmentFilter.h"
#include "cagex/vtk/vtkCageCoordinatesFilter.h"
#include "cagex/vtk/vtkCageFitFilter.h"
#include "cagex/vtk/vtkCageSource.h"
#include "cagex/vtk/vtkCageTransferFilter.h"
#include "cagex/vtk/vtkDetailOptimizationFilter.h"
#include "cagex/vtk/vtkShapeInterpolationFilter.h"
#include "test_meshes.h"

namespace {

namespace cv = cagex::vtk;
using cagex::SurfaceMesh;

vtkSmartPointer<vtkTrivialProducer> producer(const SurfaceMesh& m) {
  auto p = vtkSmartPointer<vtkTrivialProducer>::New();
  p->SetOutput(cv::to_polydata(m));
  return p;
}

struct Pipeline {
  vtkSmartPointer<vtkTrivialProducer> s0, s1, t0;
  vtkSmartPointer<vtkCageAlignmentFilter> align = vtkSmartPointer<vtkCageAlignmentFilter>::New();
  vtkSmartPointer<vtkCageSource> cage = vtkSmartPointer<vtkCageSource>::New();
  vtkSmartPointer<vtkCageCoordinatesFilter> coords_s = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  vtkSmartPointer<vtkCageCoordinatesFilter> coords_t = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  vtkSmartPointer<vtkCageFitFilter> fit = vtkSmartPointer<vtkCageFitFilter>::New();
  vtkSmartPointer<vtkCageTransferFilter> transfer = vtkSmartPointer<vtkCageTransferFilter>::New();
  vtkSmartPointer<vtkDetailOptimizationFilter> detail = vtkSmartPointer<vtkDetailOptimizationFilter>::New();
  vtkSmartPointer<vtkShapeInterpolationFilter> interp = vtkSmartPointer<vtkShapeInterpolationFilter>::New();
  std::map<std::string, int> runs;
  std::vector<vtkSmartPointer<vtkCallbackCommand>> observers;

  Pipeline(const SurfaceMesh& S0, const SurfaceMesh& S1, const SurfaceMesh& T0)
      : s0(producer(S0)), s1(producer(S1)), t0(producer(T0)) {
    align->SetSourceRestConnection(s0->GetOutputPort());
    align->SetSourcePoseConnection(s1->GetOutputPort());
    align->SetTargetConnection(t0->GetOutputPort());
    align->SetMode(0);  // the procedural inputs share a frame
    cage->AddInputConnection(0, align->GetOutputPort(0));
    cage->AddInputConnection(0, t0->GetOutputPort());
    cage->SetCageKind(0);  // box
    coords_s->SetInputConnection(align->GetOutputPort(0));
    coords_s->SetCageConnection(cage->GetOutputPort());
    coords_t->SetInputConnection(t0->GetOutputPort());
    coords_t->SetCageConnection(cage->GetOutputPort());
    fit->SetInputConnection(coords_s->GetOutputPort());
    fit->SetSourcePoseConnection(align->GetOutputPort(1));
    fit->SetCageConnection(cage->GetOutputPort());
    fit->SetFitMode(1);  // displacement: identity-preserving
    transfer->SetInputConnection(coords_t->GetOutputPort());
    transfer->SetCageConnection(cage->GetOutputPort());
    transfer->SetDeformedCageConnection(fit->GetOutputPort());
    detail->SetInputConnection(t0->GetOutputPort());
    detail->SetTransferredConnection(transfer->GetOutputPort());
    interp->SetInputConnection(t0->GetOutputPort());
    interp->SetTargetConnection(detail->GetOutputPort());
    interp->SetMethod(0);
    interp->SetNumberOfFrames(2);
    count("align", align);
    count("cage", cage);
    count("coords_s", coords_s);
    count("coords_t", coords_t);
    count("fit", fit);
    count("transfer", transfer);
    count("detail", detail);
    count("interp", interp);
  }

  void count(const std::string& name, vtkAlgorithm* a) {
    auto c = vtkSmartPointer<vtkCallbackCommand>::New();
    c->SetClientData(&runs[name]);
    c->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
    a->AddObserver(vtkCommand::StartEvent, c);
    observers.push_back(c);
  }

  std::map<std::string, int> delta(const std::map<std::string, int>& before) const {
    std::map<std::string, int> d;
    for (const auto& [k, v] : runs) d[k] = v - before.at(k);
    return d;
  }
};

std::map<std::string, int> expect(std::initializer_list<std::string> rerun) {
  std::map<std::string, int> m;
  for (const char* k : {"align", "cage", "coords_s", "coords_t", "fit", "transfer", "detail", "interp"}) m[k] = 0;
  for (const auto& k : rerun) m[k] = 1;
  return m;
}

const SurfaceMesh kS0 = cagex::test::bumpy_ellipsoid(2);
const SurfaceMesh kT0 = cagex::test::moved(cagex::test::quad_torus(24, 12, 0.75, 0.25),
                                           Eigen::Matrix3d::Identity(), {0.1, 0.0, 0.0});

TEST(StageFilters, ParameterChangesReexecuteOnlyDownstream) {
  Pipeline p(kS0, cagex::test::bent(kS0, 3.0), kT0);
  p.interp->Update();
  EXPECT_EQ(p.delta(expect({})), expect({"align", "cage", "coords_s", "coords_t", "fit", "transfer", "detail", "interp"}));

  auto before = p.runs;
  p.interp->Update();
  EXPECT_EQ(p.delta(before), expect({})) << "changing nothing re-executes nothing";

  before = p.runs;
  p.detail->SetOmega(0.5);
  p.interp->Update();
  EXPECT_EQ(p.delta(before), expect({"detail", "interp"}));

  before = p.runs;
  p.cage->SetCageKind(1);  // icosahedron
  p.interp->Update();
  EXPECT_EQ(p.delta(before), expect({"cage", "coords_s", "coords_t", "fit", "transfer", "detail", "interp"}));

  // Scrubbing frames re-executes the interpolation filter only, without
  // recomputing the path.
  const int paths = p.interp->GetPathComputations();
  before = p.runs;
  p.interp->SetFrameIndex(3);
  p.interp->Update();
  EXPECT_EQ(p.delta(before), expect({"interp"}));
  EXPECT_EQ(p.interp->GetPathComputations(), paths);
  EXPECT_EQ(p.interp->GetNumberOfComputedFrames(), 4);
  // The last frame is T_op.
  const Eigen::MatrixX3d last = cv::points_of(p.interp->GetOutput());
  const Eigen::MatrixX3d top = cv::points_of(p.detail->GetOutput());
  EXPECT_LT((last - top).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(StageFilters, QuadTargetStaysQuadAndIdentityPoseReproducesTarget) {
  // S1 = S0: the fitted cage is the rest cage, so T1 = T0 (MVC reproduce
  // linear functions), and quads stay quads through every stage.
  Pipeline p(kS0, kS0, kT0);
  p.transfer->Update();
  vtkPolyData* t1 = p.transfer->GetOutput();
  ASSERT_EQ(t1->GetNumberOfCells(), kT0.num_faces());
  for (vtkIdType c = 0; c < t1->GetNumberOfCells(); ++c) ASSERT_EQ(t1->GetCellType(c), VTK_QUAD);
  const double diag = cagex::bounding_box_diagonal(kT0.V);
  EXPECT_LT((cv::points_of(t1) - kT0.V).cwiseAbs().maxCoeff(), 1e-6 * diag);
  EXPECT_EQ(cv::field_scalar(t1, "inverted_face_count", -1), 0.0);
  p.interp->Update();
  EXPECT_EQ(p.interp->GetOutput()->GetCellType(0), VTK_QUAD);
}

TEST(StageFilters, BentSourceBendsTheTarget) {
  Pipeline p(kS0, cagex::test::bent(kS0, 3.0), kT0);
  p.transfer->Update();
  // The bend lifts the ends (large |x|) in +y: so does the target's.
  const Eigen::MatrixX3d T1 = cv::points_of(p.transfer->GetOutput());
  double lift_ends = 0, lift_middle = 0;
  int ends = 0, middle = 0;
  for (int v = 0; v < kT0.num_vertices(); ++v) {
    const double dy = T1(v, 1) - kT0.V(v, 1);
    if (std::abs(kT0.V(v, 0) - 0.1) > 0.8) lift_ends += dy, ++ends;
    else if (std::abs(kT0.V(v, 0) - 0.1) < 0.2) lift_middle += dy, ++middle;
  }
  ASSERT_GT(ends, 0);
  ASSERT_GT(middle, 0);
  EXPECT_GT(lift_ends / ends, lift_middle / middle + 0.02);
}

TEST(StageFilters, MissingInputIsAnErrorNotACrash) {
  auto fit = vtkSmartPointer<vtkCageFitFilter>::New();
  fit->SetInputData(cv::to_polydata(kS0));  // no coordinates attached
  fit->SetInputData(1, cv::to_polydata(kS0));
  fit->SetInputData(2, cv::to_polydata(cagex::test::icosphere(0, 5.0)));
  int errors = 0;
  auto c = vtkSmartPointer<vtkCallbackCommand>::New();
  c->SetClientData(&errors);
  c->SetCallback([](vtkObject*, unsigned long, void* n, void*) { ++*static_cast<int*>(n); });
  fit->AddObserver(vtkCommand::ErrorEvent, c);
  fit->Update();
  EXPECT_EQ(errors, 1);
}

}  // namespace

namespace {

// A stage reports its own warnings only: the upstream "warnings" array that a
// shallow copy of its input would bring along is dropped, and the input's
// array is not appended to.
TEST(StageFilters, WarningsBelongToTheStageThatRaisedThem) {
  auto t0 = producer(kT0);
  vtkSmartPointer<vtkPolyData> t1 = cv::to_polydata(cagex::test::bent(kT0, 3.0));
  cv::add_warning(t1, "upstream: 3 faces of T1 are inverted");
  auto t1p = vtkSmartPointer<vtkTrivialProducer>::New();
  t1p->SetOutput(t1);
  vtkNew<vtkDetailOptimizationFilter> detail;
  detail->SetInputConnection(t0->GetOutputPort());
  detail->SetTransferredConnection(t1p->GetOutputPort());
  detail->SetMaxIterations(1);  // and so it warns that it did not converge
  detail->Update();
  const std::vector<std::string> own = cv::warnings_of(detail->GetOutput());
  for (const std::string& w : own) EXPECT_EQ(w.find("upstream"), std::string::npos) << w;
  EXPECT_FALSE(own.empty());
  EXPECT_EQ(cv::warnings_of(t1), std::vector<std::string>{"upstream: 3 faces of T1 are inverted"});
}

}  // namespace
