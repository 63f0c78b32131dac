// vtkCurvatureFilter: per-vertex mean and Gaussian curvature (cotangent,
// Meyer et al. 2003) of a polygon surface, as point arrays
// "mean_curvature" and "gaussian_curvature" with their suggested ranges and
// colour maps in field data (see cagex/vtk/convert.h). The active scalars
// are the one chosen by CurvatureType. Faces pass through unchanged.
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCurvatureFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCurvatureFilter* New();
  vtkTypeMacro(vtkCurvatureFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum CurvatureTypes { MEAN = 0, GAUSSIAN = 1 };
  vtkSetClampMacro(CurvatureType, int, MEAN, GAUSSIAN);
  vtkGetMacro(CurvatureType, int);
  void SetCurvatureTypeToMean() { this->SetCurvatureType(MEAN); }
  void SetCurvatureTypeToGaussian() { this->SetCurvatureType(GAUSSIAN); }

 protected:
  vtkCurvatureFilter() = default;
  ~vtkCurvatureFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int CurvatureType = MEAN;

 private:
  vtkCurvatureFilter(const vtkCurvatureFilter&) = delete;
  void operator=(const vtkCurvatureFilter&) = delete;
};
