// vtkReferenceErrorFilter: per-vertex distance of a surface (port 0, e.g. T1)
// to a reference with the same vertex order (port 1, e.g. the known answer),
// divided by the reference's bounding-box diagonal: point array
// "reference_error" (active scalars), field scalars "reference_error_rms" and
// "reference_error_max" (same normalisation).
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkReferenceErrorFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkReferenceErrorFilter* New();
  vtkTypeMacro(vtkReferenceErrorFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void SetReferenceConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetReferenceData(vtkDataObject* data) { this->SetInputData(1, data); }

 protected:
  vtkReferenceErrorFilter();
  ~vtkReferenceErrorFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

 private:
  vtkReferenceErrorFilter(const vtkReferenceErrorFilter&) = delete;
  void operator=(const vtkReferenceErrorFilter&) = delete;
};
