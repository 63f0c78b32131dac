// vtkShapeRefinementFilter (refinement.h): as-rigid-as-possible refinement
// of the transferred T1 towards T0's local shape with a weak pull to T1, and
// the local repair of the faces that stay inverted. Inputs: port 0 T0
// (rest), port 1 T1. Output: T_ref (T1's faces) with field data
// "refine_energy" (per iteration), "refine_iterations",
// "inverted_face_count" (after the repair) and "inverted_face_count_before".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkShapeRefinementFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkShapeRefinementFilter* New();
  vtkTypeMacro(vtkShapeRefinementFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // lib/core's options (cagex::RefineOptions). Disabled (the pipeline's
  // refine.enabled false), T1 passes through unchanged.
  cagexStageOptionsMacro(cagex::RefineOptions);
  void SetEnabled(bool enabled) {
    if (enabled != this->Enabled) {
      this->Enabled = enabled;
      this->Modified();
    }
  }
  bool GetEnabled() const { return this->Enabled; }
  // The last run (valid when enabled; its X is the output's points).
  const cagex::RefineResult& GetResult() const { return this->Result; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  void SetTransferredConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }

 protected:
  vtkShapeRefinementFilter();
  ~vtkShapeRefinementFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::RefineOptions Options;
  bool Enabled = cagex::PipelineParams{}.refine;
  cagex::RefineResult Result;
  std::vector<std::string> Warnings;

 private:
  vtkShapeRefinementFilter(const vtkShapeRefinementFilter&) = delete;
  void operator=(const vtkShapeRefinementFilter&) = delete;
};
