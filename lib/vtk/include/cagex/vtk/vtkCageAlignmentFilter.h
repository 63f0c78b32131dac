// vtkCageAlignmentFilter (paper Sec. 3.1): moves the source poses onto the
// target. Inputs: port 0 S0, port 1 S1 (same vertex order as S0), port 2 T0.
// Outputs: port 0 aligned S0, port 1 aligned S1 (one similarity transform,
// cagex::compute_alignment). Field data on both: "alignment_transform" (16
// doubles, row-major 4x4), "alignment_mismatch", "alignment_scale".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/fit/alignment.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkCageAlignmentFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageAlignmentFilter* New();
  vtkTypeMacro(vtkCageAlignmentFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // lib/core's options (cagex::AlignOptions); the result of the last run.
  cagexStageOptionsMacro(cagex::AlignOptions);
  const cagex::Alignment& GetAlignment() const { return this->Result; }

  void SetSourceRestConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(0, o); }
  void SetSourcePoseConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  void SetTargetConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(2, o); }

 protected:
  vtkCageAlignmentFilter();
  ~vtkCageAlignmentFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  cagex::AlignOptions Options;
  cagex::Alignment Result;

 private:
  vtkCageAlignmentFilter(const vtkCageAlignmentFilter&) = delete;
  void operator=(const vtkCageAlignmentFilter&) = delete;
};
