// vtkDetailOptimizationFilter (paper Eq. 5): restores T0's surface detail on
// the transferred T1. Inputs: port 0 T0 (rest), port 1 T1. Output: T_op (T1's
// faces) with point array "detail_loss" (| |Lx| - |L x0| |, colour-map
// metadata attached) and field data "detail_energy" (per iteration),
// "detail_iterations", "detail_converged".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkDetailOptimizationFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkDetailOptimizationFilter* New();
  vtkTypeMacro(vtkDetailOptimizationFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetClampMacro(Omega, double, 1e-8, 1e8);
  vtkGetMacro(Omega, double);
  vtkSetClampMacro(MaxIterations, int, 1, 100000);
  vtkGetMacro(MaxIterations, int);
  vtkSetClampMacro(RelativeTolerance, double, 0.0, 1.0);
  vtkGetMacro(RelativeTolerance, double);
  void SetTransferredConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }

 protected:
  vtkDetailOptimizationFilter();
  ~vtkDetailOptimizationFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Omega = 0.1;
  int MaxIterations = 50;
  double RelativeTolerance = 1e-4;

 private:
  vtkDetailOptimizationFilter(const vtkDetailOptimizationFilter&) = delete;
  void operator=(const vtkDetailOptimizationFilter&) = delete;
};
