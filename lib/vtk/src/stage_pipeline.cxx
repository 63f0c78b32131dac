#include "cagex/vtk/stage_pipeline.h"

#include <vtkExecutive.h>
#include <vtkPolyData.h>

#include "cagex/vtk/convert.h"

namespace cagex::vtk {

StageBranch make_stage_branch(vtkAlgorithmOutput* s0, vtkAlgorithmOutput* s1,
                              vtkAlgorithmOutput* t0) {
  StageBranch b;
  b.align = vtkSmartPointer<vtkCageAlignmentFilter>::New();
  b.align->SetSourceRestConnection(s0);
  b.align->SetSourcePoseConnection(s1);
  b.align->SetTargetConnection(t0);
  b.cage = vtkSmartPointer<vtkCageSource>::New();
  b.cage->AddInputConnection(0, b.align->GetOutputPort(0));
  b.cage->AddInputConnection(0, t0);
  b.coords_source = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  b.coords_source->SetInputConnection(0, b.align->GetOutputPort(0));
  b.coords_source->SetCageConnection(b.cage->GetOutputPort());
  b.coords_target = vtkSmartPointer<vtkCageCoordinatesFilter>::New();
  b.coords_target->SetInputConnection(0, t0);
  b.coords_target->SetCageConnection(b.cage->GetOutputPort());
  b.coords_target->SetReportOutside(false);  // the transfer reports the target's
  b.fit = vtkSmartPointer<vtkCageFitFilter>::New();
  b.fit->SetInputConnection(0, b.coords_source->GetOutputPort());
  b.fit->SetSourcePoseConnection(b.align->GetOutputPort(1));
  b.fit->SetCageConnection(b.cage->GetOutputPort());
  b.correct = vtkSmartPointer<vtkCageCorrectionFilter>::New();
  b.correct->SetInputConnection(0, b.fit->GetOutputPort());
  b.transfer = vtkSmartPointer<vtkCageTransferFilter>::New();
  b.transfer->SetInputConnection(0, b.coords_target->GetOutputPort());
  b.transfer->SetCageConnection(b.cage->GetOutputPort());
  b.transfer->SetDeformedCageConnection(b.correct->GetOutputPort());
  b.transfer->SetSourceConnection(b.coords_source->GetOutputPort());
  b.transfer->SetSourcePoseConnection(b.align->GetOutputPort(1));
  b.transfer->SetFittedCageConnection(b.fit->GetOutputPort());
  b.refine = vtkSmartPointer<vtkShapeRefinementFilter>::New();
  b.refine->SetInputConnection(0, t0);
  b.refine->SetTransferredConnection(b.transfer->GetOutputPort());
  b.detail = vtkSmartPointer<vtkDetailOptimizationFilter>::New();
  b.detail->SetInputConnection(0, t0);
  b.detail->SetTransferredConnection(b.refine->GetOutputPort());
  b.interpolate = vtkSmartPointer<vtkShapeInterpolationFilter>::New();
  b.interpolate->SetInputConnection(0, t0);
  b.interpolate->SetTargetConnection(b.detail->GetOutputPort());
  apply_parameters(b, PipelineParams{});
  return b;
}

void apply_parameters(StageBranch& b, const PipelineParams& p) {
  b.align->SetOptions(p.align);
  b.cage->SetOptions(p.cage);
  for (vtkCageCoordinatesFilter* c : {b.coords_source.Get(), b.coords_target.Get()}) {
    c->SetCoordinateKind(p.coords);
    c->SetOptions(p.coord_options);
  }
  b.fit->SetOptions(p.fit);
  b.correct->SetCorrection(p.cage_correction);
  b.transfer->SetLocalCages(p.local_cages, p.coords, p.coord_options, p.fit);
  b.refine->SetEnabled(p.refine);
  b.refine->SetOptions(p.refinement);
  b.detail->SetEnabled(p.optimize);
  b.detail->SetOptions(p.detail);
  b.interpolate->SetOptions(p.interpolation);
}

PipelineParams branch_parameters(const StageBranch& b) {
  PipelineParams p;
  p.align = b.align->GetOptions();
  p.cage = b.cage->GetOptions();
  p.coords = b.coords_source->GetCoordinateKind();
  p.coord_options = b.coords_source->GetOptions();
  p.fit = b.fit->GetOptions();
  p.cage_correction = b.correct->GetCorrection();
  p.local_cages = b.transfer->GetLocalCageOptions();
  p.refine = b.refine->GetEnabled();
  p.refinement = b.refine->GetOptions();
  p.optimize = b.detail->GetEnabled();
  p.detail = b.detail->GetOptions();
  p.interpolation = b.interpolate->GetOptions();
  return p;
}

int frame_count(const StageBranch& b) {
  const int n = b.interpolate->GetOptions().frames;
  return n > 0 ? n + 2 : 1;
}

bool update_frame(StageBranch& b, int i) {
  b.interpolate->SetFrameIndex(i);
  return b.interpolate->GetExecutive()->Update() != 0;
}

namespace {
SurfaceMesh output_mesh(vtkAlgorithm* alg, int port, const char* name) {
  return from_polydata(vtkPolyData::SafeDownCast(alg->GetOutputDataObject(port)), name);
}
}  // namespace

PipelineResult collect_result(const StageBranch& b, const SurfaceMesh* reference) {
  PipelineResult r;
  r.alignment = b.align->GetAlignment();
  r.S0_aligned = output_mesh(b.align, 0, "aligned S0");
  r.S1_aligned = output_mesh(b.align, 1, "aligned S1");
  r.cage = b.cage->GetCage();
  r.cage_report = b.cage->GetReport();
  r.cage_report.outside = {b.coords_source->GetNumberOfOutsidePoints(),
                           b.coords_target->GetNumberOfOutsidePoints()};
  r.coordinate_warnings = b.coords_source->GetWarnings();
  r.fit = b.fit->GetResult();
  r.deformed_cage_V = points_of(vtkPolyData::SafeDownCast(b.correct->GetOutputDataObject(0)));
  r.num_source_points = r.S0_aligned.num_vertices();
  TargetResult t;
  t.T1 = output_mesh(b.transfer, 0, "T1");
  t.check = b.transfer->GetCheck();
  t.transfer_warnings = b.transfer->GetWarnings();
  t.local = b.transfer->GetLocalApplied();
  if (t.local) {
    t.local_cages = b.transfer->GetLocalCages();
    t.local_cages.positions.clear();  // as run_pipeline's result
  }
  t.refined = b.refine->GetEnabled();
  if (t.refined) {
    t.T_ref = output_mesh(b.refine, 0, "T_ref");
    t.refine = b.refine->GetResult();
    t.refine_warnings = b.refine->GetWarnings();
  }
  t.optimized = b.detail->GetEnabled();
  if (t.optimized) {
    t.T_op = output_mesh(b.detail, 0, "T_op");
    t.detail = b.detail->GetResult();
    t.T_op_inverted_faces = b.detail->GetInvertedFaces();
    t.detail_warnings = b.detail->GetWarnings();
  }
  if (b.interpolate->GetOptions().frames > 0) {
    t.frames = b.interpolate->GetFrames();
    t.interpolation = b.interpolate->GetResult();
  }
  if (reference && reference->num_vertices() > 0) {
    t.error = reference_error(t.T1.V, reference->V);
    if (t.refined) t.error_refined = reference_error(t.T_ref.V, reference->V);
    if (t.optimized) t.error_optimized = reference_error(t.T_op.V, reference->V);
    t.do_nothing_error = reference_error(
        from_polydata(vtkPolyData::SafeDownCast(b.detail->GetInputDataObject(0, 0)), "T0").V,
        reference->V);
  }
  r.targets.push_back(std::move(t));
  return r;
}

}  // namespace cagex::vtk
