// vtkCageFitFilter (paper Eq. 4): the deformed cage that best explains the
// source pose change. Inputs: port 0 S0 carrying its coordinates (output of
// vtkCageCoordinatesFilter), port 1 S1 (aligned, same vertex order), port 2
// the rest cage. Output: the deformed cage (the rest cage's triangles, moved
// points). Field data: "fit_residual_relative", "fit_rank_deficient",
// "fit_rank", "warnings".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/fit/cage_fit.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkCageFitFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageFitFilter* New();
  vtkTypeMacro(vtkCageFitFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::FitMode: 0 paper, 1 displacement, 2 full.
  // lib/core's options (cagex::FitOptions); the result of the last run.
  cagexStageOptionsMacro(cagex::FitOptions);
  const cagex::FitResult& GetResult() const { return this->Result; }
  void SetSourcePoseConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  void SetCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(2, o); }

 protected:
  vtkCageFitFilter();
  ~vtkCageFitFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::FitOptions Options;
  cagex::FitResult Result;

 private:
  vtkCageFitFilter(const vtkCageFitFilter&) = delete;
  void operator=(const vtkCageFitFilter&) = delete;
};
