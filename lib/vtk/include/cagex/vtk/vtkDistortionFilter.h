// vtkDistortionFilter: distortion of a deformed surface (input port 0, e.g.
// T1 or T_op) against its rest surface (port 1, e.g. T0; same points count
// and faces). Output: the deformed surface with
//   cell  arrays "area_log2_ratio", "conformal_distortion", "inverted" (0/1)
//   point array  "edge_length_change"
// their ranges and colour maps in field data, field scalar
// "inverted_face_count", and a warning when faces are inverted. The active
// scalars are the ActiveMeasure's array.
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkDistortionFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkDistortionFilter* New();
  vtkTypeMacro(vtkDistortionFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // The rest surface on port 1.
  void SetRestConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }
  void SetRestData(vtkDataObject* data) { this->SetInputData(1, data); }

  enum Measures { AREA = 0, CONFORMAL = 1, EDGE_LENGTH = 2, INVERTED = 3 };
  vtkSetClampMacro(ActiveMeasure, int, AREA, INVERTED);
  vtkGetMacro(ActiveMeasure, int);

 protected:
  vtkDistortionFilter();
  ~vtkDistortionFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int ActiveMeasure = AREA;

 private:
  vtkDistortionFilter(const vtkDistortionFilter&) = delete;
  void operator=(const vtkDistortionFilter&) = delete;
};
