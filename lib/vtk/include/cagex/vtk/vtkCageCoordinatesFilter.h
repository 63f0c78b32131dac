// vtkCageCoordinatesFilter (paper Eq. 1-3): cage coordinates of the points
// of the model on port 0 with respect to the cage on port 1 (MVC, GC or HC,
// cagex::compute_coordinates). Output: the model, unchanged, carrying the
// coordinates in field data (cagex/vtk/stage_data.h), and a warning when
// points lie outside the cage.
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageCoordinatesFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageCoordinatesFilter* New();
  vtkTypeMacro(vtkCageCoordinatesFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::CoordinateKind: 0 mean value, 1 Green, 2 harmonic.
  vtkSetClampMacro(CoordinateKind, int, 0, 2);
  vtkGetMacro(CoordinateKind, int);
  vtkSetClampMacro(HarmonicResolution, double, 1e-4, 1.0);
  vtkGetMacro(HarmonicResolution, double);
  vtkSetClampMacro(Threads, int, 0, 1024);  // 0: all hardware threads
  vtkGetMacro(Threads, int);
  void SetCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }

 protected:
  vtkCageCoordinatesFilter();
  ~vtkCageCoordinatesFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int CoordinateKind = 0;
  double HarmonicResolution = 0.03;
  int Threads = 0;

 private:
  vtkCageCoordinatesFilter(const vtkCageCoordinatesFilter&) = delete;
  void operator=(const vtkCageCoordinatesFilter&) = delete;
};
