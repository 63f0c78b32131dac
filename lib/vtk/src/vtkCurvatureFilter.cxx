#include "cagex/vtk/vtkCurvatureFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <exception>

#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"

vtkStandardNewMacro(vtkCurvatureFilter);

int vtkCurvatureFilter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                    vtkInformationVector* outputVector) {
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  try {
    const cagex::SurfaceMesh mesh = cagex::vtk::from_polydata(input, "curvature input");
    this->UpdateProgress(0.1);
    const std::vector<cagex::QualityMap> maps = cagex::curvature_maps(mesh);
    cagex::vtk::shallow_copy_without_warnings(output, input);
    for (const cagex::QualityMap& m : maps) cagex::vtk::attach_map(output, m);
    output->GetPointData()->SetActiveScalars(maps[this->CurvatureType].name.c_str());
    this->UpdateProgress(1.0);
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkCurvatureFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CurvatureType: " << (this->CurvatureType == MEAN ? "Mean" : "Gaussian") << "\n";
}
