// vtkCageAlignmentFilter (paper Sec. 3.1): moves the source poses onto the
// target. Inputs: port 0 S0, port 1 S1 (same vertex order as S0), port 2 T0.
// Outputs: port 0 aligned S0, port 1 aligned S1 (one similarity transform,
// cagex::compute_alignment). Field data on both: "alignment_transform" (16
// doubles, row-major 4x4), "alignment_mismatch", "alignment_scale".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageAlignmentFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageAlignmentFilter* New();
  vtkTypeMacro(vtkCageAlignmentFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::AlignMode: 0 none, 1 pca, 2 pca-flips, 3 matrix, 4 auto.
  vtkSetClampMacro(Mode, int, 0, 4);
  vtkGetMacro(Mode, int);
  // PcaFlips: flip about T0's principal axis 0, 1, 2 (non-zero = flip).
  vtkSetVector3Macro(Flips, int);
  vtkGetVector3Macro(Flips, int);
  // Matrix mode: row-major 4x4 acting on [x y z 1]^T.
  void SetMatrix(const double m[16]);
  const double* GetMatrix() const { return this->Matrix; }
  vtkSetMacro(ScaleToTarget, vtkTypeBool);
  vtkGetMacro(ScaleToTarget, vtkTypeBool);
  vtkBooleanMacro(ScaleToTarget, vtkTypeBool);

  void SetSourceRestConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(0, o); }
  void SetSourcePoseConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  void SetTargetConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(2, o); }

 protected:
  vtkCageAlignmentFilter();
  ~vtkCageAlignmentFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  int Mode = 4;
  int Flips[3] = {0, 0, 0};
  double Matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  vtkTypeBool ScaleToTarget = 0;

 private:
  vtkCageAlignmentFilter(const vtkCageAlignmentFilter&) = delete;
  void operator=(const vtkCageAlignmentFilter&) = delete;
};
