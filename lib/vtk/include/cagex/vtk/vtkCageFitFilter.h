// vtkCageFitFilter (paper Eq. 4): the deformed cage that best explains the
// source pose change. Inputs: port 0 S0 carrying its coordinates (output of
// vtkCageCoordinatesFilter), port 1 S1 (aligned, same vertex order), port 2
// the rest cage. Output: the deformed cage (the rest cage's triangles, moved
// points). Field data: "fit_residual_relative", "fit_rank_deficient",
// "fit_rank", "warnings".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageFitFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageFitFilter* New();
  vtkTypeMacro(vtkCageFitFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::FitMode: 0 paper, 1 displacement, 2 full.
  vtkSetClampMacro(FitMode, int, 0, 2);
  vtkGetMacro(FitMode, int);
  // cagex::Regularizer: 0 none, 1 tikhonov, 2 smoothness, 3 linear (the default), 4 affine.
  vtkSetClampMacro(Regularizer, int, 0, 4);
  vtkGetMacro(Regularizer, int);
  vtkSetClampMacro(Weight, double, 0.0, 1e6);
  vtkGetMacro(Weight, double);
  vtkSetClampMacro(MaxIterations, int, 1, 10000);
  vtkGetMacro(MaxIterations, int);
  void SetSourcePoseConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  void SetCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(2, o); }

 protected:
  vtkCageFitFilter();
  ~vtkCageFitFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FitMode = 2;
  int Regularizer = 3;
  double Weight = 0.1;
  int MaxIterations = 20;

 private:
  vtkCageFitFilter(const vtkCageFitFilter&) = delete;
  void operator=(const vtkCageFitFilter&) = delete;
};
