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

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_pipeline.h"
#include "cagex/vtk/vtkCageAlignmentFilter.h"
#include "cagex/vtk/vtkCageCoordinatesFilter.h"
#include "cagex/vtk/vtkCageFitFilter.h"
#include "cagex/vtk/vtkCageSource.h"
#include "cagex/vtk/vtkCageTransferFilter.h"
#include "cagex/vtk/vtkDetailOptimizationFilter.h"
#include "cagex/vtk/vtkShapeInterpolationFilter.h"
#include "test_meshes.h"
#include "test_support.h"

namespace {

namespace cv = cagex::vtk;
using cagex::SurfaceMesh;

vtkSmartPointer<vtkTrivialProducer> producer(const SurfaceMesh& m) {
  auto p = vtkSmartPointer<vtkTrivialProducer>::New();
  p->SetOutput(cv::to_polydata(m));
  return p;
}

// The window's wiring (cagex::vtk::make_stage_branch) on three producers.
struct Pipeline {
  vtkSmartPointer<vtkTrivialProducer> s0, s1, t0;
  cagex::PipelineParams params;
  cv::StageBranch branch;
  vtkCageAlignmentFilter* align;
  vtkCageSource* cage;
  vtkCageCoordinatesFilter *coords_s, *coords_t;
  vtkCageFitFilter* fit;
  vtkCageTransferFilter* transfer;
  vtkDetailOptimizationFilter* detail;
  vtkShapeInterpolationFilter* interp;
  std::map<std::string, int> runs;
  std::vector<vtkSmartPointer<vtkCallbackCommand>> observers;

  Pipeline(const SurfaceMesh& S0, const SurfaceMesh& S1, const SurfaceMesh& T0)
      : s0(producer(S0)), s1(producer(S1)), t0(producer(T0)),
        branch(cv::make_stage_branch(s0->GetOutputPort(), s1->GetOutputPort(), t0->GetOutputPort())) {
    align = branch.align, cage = branch.cage, coords_s = branch.coords_source, coords_t = branch.coords_target;
    fit = branch.fit, transfer = branch.transfer, detail = branch.detail, interp = branch.interpolate;
    params.align.mode = cagex::AlignMode::None;  // the procedural inputs share a frame
    params.cage.kind = cagex::CageKind::Box;
    params.fit.mode = cagex::FitMode::Displacement;  // identity-preserving
    params.interpolation.method = cagex::InterpolationMethod::Linear;
    params.interpolation.frames = 2;
    cv::apply_parameters(branch, params);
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
  p.params.detail.omega = 0.5;
  cv::apply_parameters(p.branch, p.params);
  p.interp->Update();
  EXPECT_EQ(p.delta(before), expect({"detail", "interp"}));

  before = p.runs;
  p.params.cage.kind = cagex::CageKind::Icosahedron;
  cv::apply_parameters(p.branch, p.params);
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
  // Measured: ends 0.197, middle 0.183 with the default local cages (6
  // parts: one caged); 0.204 and 0.183 with the global cage alone.
  EXPECT_GT(lift_ends / ends, lift_middle / middle + 0.01);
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
  cagex::DetailOptions o;
  o.max_iterations = 1;  // and so it warns that it did not converge
  detail->SetOptions(o);
  detail->Update();
  const std::vector<std::string> own = cv::warnings_of(detail->GetOutput());
  for (const std::string& w : own) EXPECT_EQ(w.find("upstream"), std::string::npos) << w;
  EXPECT_FALSE(own.empty());
  EXPECT_EQ(cv::warnings_of(t1), std::vector<std::string>{"upstream: 3 faces of T1 are inverted"});
}

// Issue 18: an omega change (the window's slider) keeps the optimiser of the
// same T0 and only refactorises; the result equals a fresh optimisation bit
// for bit. Another T0 builds a new one.
TEST(StageFilters, DetailFilterReusesItsOptimiserForAnotherOmega) {
  auto t0 = producer(kT0);
  const SurfaceMesh T1 = cagex::test::bent(kT0, 3.0);
  auto t1p = producer(T1);
  vtkNew<vtkDetailOptimizationFilter> detail;
  detail->SetInputConnection(t0->GetOutputPort());
  detail->SetTransferredConnection(t1p->GetOutputPort());
  detail->Update();
  EXPECT_EQ(detail->GetOptimizersBuilt(), 1);
  cagex::DetailOptions o;
  for (double omega : {0.3, 0.05}) {
    o.omega = omega;
    detail->SetOptions(o);
    detail->Update();
    const cagex::DetailStage fresh = cagex::optimize_target(kT0, T1, o);
    EXPECT_TRUE(cv::from_polydata(detail->GetOutput(), "T_op").V == fresh.T_op.V) << "omega " << omega;
    EXPECT_EQ(detail->GetResult().iterations, fresh.detail.iterations);
  }
  EXPECT_EQ(detail->GetOptimizersBuilt(), 1);
  EXPECT_EQ(detail->GetOptimizersReused(), 2);
  SurfaceMesh other = kT0;
  other.V *= 2.0;
  auto t0b = producer(other);
  detail->SetInputConnection(t0b->GetOutputPort());
  detail->Update();
  EXPECT_EQ(detail->GetOptimizersBuilt(), 2);
}

}  // namespace

namespace {

// Issue 11: the window's pipeline (the filters) and `cagex run`'s
// (run_pipeline) give the same result for the same parameters, to the last
// bit, and the same metrics apart from the stage times.
void expect_same_run(const SurfaceMesh& S0, const SurfaceMesh& S1, const SurfaceMesh& T0, const SurfaceMesh& R,
                     const cagex::PipelineParams& params) {
  Pipeline p(S0, S1, T0);
  cv::apply_parameters(p.branch, params);
  for (int i = 0; i < cv::frame_count(p.branch); ++i) ASSERT_TRUE(cv::update_frame(p.branch, i));
  const cagex::PipelineResult filters = cv::collect_result(p.branch, &R);
  cagex::PipelineInputs in;
  in.s0 = S0, in.s1 = S1, in.t0 = {T0}, in.references = {R};
  const cagex::PipelineResult core = cagex::run_pipeline(in, params);
  ASSERT_EQ(filters.targets.size(), 1u);
  const cagex::TargetResult &a = filters.targets[0], &b = core.targets[0];
  EXPECT_TRUE(a.T1.V == b.T1.V) << "T1 differs";
  EXPECT_TRUE(a.T1.same_faces(b.T1));
  EXPECT_EQ(a.optimized, b.optimized);
  EXPECT_TRUE(a.T_op.V == b.T_op.V) << "T_op differs";
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) EXPECT_TRUE(a.frames[f] == b.frames[f]) << "frame " << f;
  EXPECT_TRUE(filters.deformed_cage_V == core.deformed_cage_V);
  // metrics.json without the times.
  auto strip = [](nlohmann::json m) {
    m.erase("stage_seconds");
    m.erase("total_seconds");
    m["run"].erase("date");  // the two runs can straddle a second
    for (auto& t : m["targets"]) {
      if (t.contains("local_cages")) t["local_cages"].erase("seconds");
      for (const char* k : {"refine", "optimize", "interpolation"})
        if (t.contains(k))
          for (const char* s : {"seconds", "seconds_factorize", "seconds_solve", "seconds_start",
                                "seconds_preconditioner", "seconds_refine", "seconds_repair"})
            t[k].erase(s);
    }
    for (const char* k : {"refine", "optimize", "interpolation"}) m.erase(k);
    return m;
  };
  EXPECT_EQ(strip(cagex::metrics_json(params, filters)).dump(1), strip(cagex::metrics_json(params, core)).dump(1));
}

TEST(StageFilters, FiltersAndRunPipelineGiveTheSameResult) {
  cagex::PipelineParams params;
  params.align.mode = cagex::AlignMode::None;
  const SurfaceMesh S1 = cagex::test::bent(kS0, 3.0);
  const SurfaceMesh R = cagex::test::bent(kT0, 3.0);
  expect_same_run(kS0, S1, kT0, R, params);  // the defaults: every stage
  params.coords = cagex::CoordinateKind::Green;
  params.cage.kind = cagex::CageKind::Sphere42;
  params.interpolation.method = cagex::InterpolationMethod::Arap;
  params.optimize = false;
  expect_same_run(kS0, S1, kT0, R, params);
  params.refine = false;  // the refinement filter passes T1 through
  expect_same_run(kS0, S1, kT0, R, params);
}

TEST(StageFilters, ExamplesThroughTheFiltersEqualRunPipeline) {
  const std::filesystem::path ex = cagex::test::source_dir() / "resources/examples";
  if (!std::filesystem::exists(ex / "quadruped-rest.obj")) GTEST_SKIP() << "no examples in " << ex;
  expect_same_run(cagex::read_mesh(ex / "quadruped-rest.obj"), cagex::read_mesh(ex / "quadruped-gallop.obj"),
                  cagex::read_mesh(ex / "longneck-rest.obj"), cagex::read_mesh(ex / "longneck-gallop-reference.obj"),
                  cagex::PipelineParams{});
}

// Local cages (issue 15) through the window's filters: the same T1 and
// metrics (with their local_cages block) as run_pipeline.
TEST(StageFilters, LocalCagesThroughTheFiltersEqualRunPipeline) {
  const std::filesystem::path ex = cagex::test::source_dir() / "resources/examples";
  if (!std::filesystem::exists(ex / "quadruped-rest.obj")) GTEST_SKIP() << "no examples in " << ex;
  cagex::PipelineParams params;
  params.local_cages.enabled = true;
  params.interpolation.frames = 0;
  const SurfaceMesh S0 = cagex::read_mesh(ex / "quadruped-rest.obj"), S1 = cagex::read_mesh(ex / "quadruped-gallop.obj"),
                    T0 = cagex::read_mesh(ex / "longneck-rest.obj"),
                    R = cagex::read_mesh(ex / "longneck-gallop-reference.obj");
  expect_same_run(S0, S1, T0, R, params);
  Pipeline p(S0, S1, T0);
  cv::apply_parameters(p.branch, params);
  ASSERT_TRUE(cv::update_frame(p.branch, 0));
  EXPECT_TRUE(p.branch.transfer->GetLocalApplied());
  EXPECT_GT(p.branch.transfer->GetLocalCages().caged_parts, 0);
  EXPECT_TRUE(cv::branch_parameters(p.branch).local_cages.enabled);
  params.coords = cagex::CoordinateKind::Green;
  expect_same_run(S0, S1, T0, R, params);
}

// No filter states a default of its own: a new branch carries the core's.
TEST(StageFilters, FilterDefaultsAreTheCoreDefaults) {
  auto a = producer(kS0), b = producer(kS0), c = producer(kT0);
  vtkNew<vtkCageAlignmentFilter> align;
  vtkNew<vtkCageSource> cage;
  vtkNew<vtkCageCoordinatesFilter> coords;
  vtkNew<vtkCageFitFilter> fit;
  vtkNew<vtkDetailOptimizationFilter> detail;
  vtkNew<vtkShapeInterpolationFilter> interp;
  cagex::PipelineParams p;
  p.align = align->GetOptions();
  p.cage = cage->GetOptions();
  p.coords = coords->GetCoordinateKind();
  p.coord_options = coords->GetOptions();
  p.fit = fit->GetOptions();
  p.optimize = detail->GetEnabled();
  p.detail = detail->GetOptions();
  p.interpolation = interp->GetOptions();
  const cv::StageBranch branch = cv::make_stage_branch(a->GetOutputPort(), b->GetOutputPort(), c->GetOutputPort());
  for (const cagex::ParameterInfo& info : cagex::parameter_table()) {
    EXPECT_EQ(info.get(p), cagex::parameter_default(info)) << info.key;
    EXPECT_EQ(info.get(cv::branch_parameters(branch)), cagex::parameter_default(info)) << info.key;
  }
}

}  // namespace
