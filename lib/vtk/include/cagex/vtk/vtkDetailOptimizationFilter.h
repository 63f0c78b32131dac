// vtkDetailOptimizationFilter (paper Eq. 5): restores T0's surface detail on
// the transferred T1. Inputs: port 0 T0 (rest), port 1 T1. Output: T_op (T1's
// faces) with point array "detail_loss" (| |Lx| - |L x0| |, colour-map
// metadata attached) and field data "detail_energy" (per iteration),
// "detail_iterations", "detail_converged".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <memory>
#include <string>
#include <vector>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkDetailOptimizationFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkDetailOptimizationFilter* New();
  vtkTypeMacro(vtkDetailOptimizationFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // lib/core's options (cagex::DetailOptions). Disabled (the pipeline's
  // detail.enabled false), T1 passes through unchanged.
  cagexStageOptionsMacro(cagex::DetailOptions);
  void SetEnabled(bool enabled) {
    if (enabled != this->Enabled) {
      this->Enabled = enabled;
      this->Modified();
    }
  }
  bool GetEnabled() const { return this->Enabled; }
  // The last run (valid when enabled; its T_op is the output's points).
  const cagex::DetailResult& GetResult() const { return this->Result; }
  int GetInvertedFaces() const { return this->InvertedFaces; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  void SetTransferredConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  // How many times RequestData built a new optimiser (Laplacian, analysis and
  // factorisation) and how many reused the last one: a run on the same T0
  // with another omega refactorises numerically only (the window's slider).
  int GetOptimizersBuilt() const { return this->OptimizersBuilt; }
  int GetOptimizersReused() const { return this->OptimizersReused; }

 protected:
  vtkDetailOptimizationFilter();
  ~vtkDetailOptimizationFilter() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::DetailOptions Options;
  bool Enabled = cagex::PipelineParams{}.optimize;
  cagex::DetailResult Result;
  int InvertedFaces = 0;
  std::vector<std::string> Warnings;
  // The last T0 and its optimiser (which refers to CachedT0).
  cagex::SurfaceMesh CachedT0;
  std::unique_ptr<cagex::DetailOptimizer> Optimizer;
  int OptimizersBuilt = 0, OptimizersReused = 0;

 private:
  vtkDetailOptimizationFilter(const vtkDetailOptimizationFilter&) = delete;
  void operator=(const vtkDetailOptimizationFilter&) = delete;
};
