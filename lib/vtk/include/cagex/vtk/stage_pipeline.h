// The paper's pipeline as one branch of lib/vtk's stage filters (align ->
// cage -> coordinates -> fit -> cage correction -> transfer -> refine -> detail ->
// interpolation), wired
// once here for the window and the tests, with lib/core's parameters
// (PipelineParams) going to the filters and the filters' results coming
// back as the PipelineResult that run_pipeline makes from the same inputs:
// the window's numbers and files are those of `cagex run`.
#pragma once

#include <vtkAlgorithmOutput.h>
#include <vtkSmartPointer.h>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/vtkCageAlignmentFilter.h"
#include "cagex/vtk/vtkCageCorrectionFilter.h"
#include "cagex/vtk/vtkCageCoordinatesFilter.h"
#include "cagex/vtk/vtkCageFitFilter.h"
#include "cagex/vtk/vtkCageSource.h"
#include "cagex/vtk/vtkCageTransferFilter.h"
#include "cagex/vtk/vtkDetailOptimizationFilter.h"
#include "cagex/vtk/vtkShapeInterpolationFilter.h"
#include "cagex/vtk/vtkShapeRefinementFilter.h"

namespace cagex::vtk {

struct StageBranch {
  vtkSmartPointer<vtkCageAlignmentFilter> align;
  vtkSmartPointer<vtkCageSource> cage;  // around aligned S0 and T0 (the joint cage's models)
  vtkSmartPointer<vtkCageCoordinatesFilter> coords_source, coords_target;
  vtkSmartPointer<vtkCageFitFilter> fit;
  vtkSmartPointer<vtkCageCorrectionFilter> correct;  // the fit plus the user's cage correction
  vtkSmartPointer<vtkCageTransferFilter> transfer;
  vtkSmartPointer<vtkShapeRefinementFilter> refine;  // T1 -> T_ref (a pass-through when disabled)
  vtkSmartPointer<vtkDetailOptimizationFilter> detail;
  vtkSmartPointer<vtkShapeInterpolationFilter> interpolate;
};

// One branch on the output ports of S0, S1 and T0, with the core's default
// parameters.
StageBranch make_stage_branch(vtkAlgorithmOutput* s0, vtkAlgorithmOutput* s1,
                              vtkAlgorithmOutput* t0);

// Every filter gets its stage's option struct from params (paths are not
// used: the inputs are the connected ports); a filter whose options did not
// change is not modified, so only what is downstream of a change re-runs.
void apply_parameters(StageBranch& branch, const PipelineParams& params);
// The branch's parameters as PipelineParams (no paths): the inverse.
PipelineParams branch_parameters(const StageBranch& branch);

// Frames the interpolation filter gives (both ends with a path; the result
// alone without one), and the filter updated to frame i.
int frame_count(const StageBranch& branch);
bool update_frame(StageBranch& branch, int i);

// After a successful update of the whole branch (every frame): the result
// run_pipeline makes for the same inputs and parameters with one target,
// from the filters' own results (stage_seconds empty). reference: the
// target's known answer, or null.
PipelineResult collect_result(const StageBranch& branch, const SurfaceMesh* reference = nullptr);

}  // namespace cagex::vtk
