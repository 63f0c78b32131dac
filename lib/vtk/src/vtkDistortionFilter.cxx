#include "cagex/vtk/vtkDistortionFilter.h"

#include <vtkCellData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>

#include <exception>

#include "cagex/quality/quality.h"
#include "cagex/vtk/convert.h"

vtkStandardNewMacro(vtkDistortionFilter);

vtkDistortionFilter::vtkDistortionFilter() { this->SetNumberOfInputPorts(2); }

int vtkDistortionFilter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                     vtkInformationVector* outputVector) {
  vtkPolyData* deformed = vtkPolyData::GetData(inputVector[0]);
  vtkPolyData* rest = vtkPolyData::GetData(inputVector[1]);
  vtkPolyData* output = vtkPolyData::GetData(outputVector);
  if (!rest) {
    vtkErrorMacro(<< "distortion: no rest surface on input port 1");
    return 0;
  }
  try {
    const cagex::SurfaceMesh d = cagex::vtk::from_polydata(deformed, "deformed surface");
    const cagex::SurfaceMesh r = cagex::vtk::from_polydata(rest, "rest surface");
    this->UpdateProgress(0.1);
    const std::vector<cagex::QualityMap> maps = cagex::distortion_maps(r, d);
    cagex::vtk::shallow_copy_without_warnings(output, deformed);
    for (const cagex::QualityMap& m : maps) cagex::vtk::attach_map(output, m);
    const int inverted = static_cast<int>(maps[INVERTED].values.sum());
    cagex::vtk::set_field_scalar(output, "inverted_face_count", inverted);
    if (inverted > 0)
      cagex::vtk::add_warning(output, std::to_string(inverted) + " of " + std::to_string(d.num_faces()) +
                                          " faces are inverted against the rest surface");
    const cagex::QualityMap& active = maps[this->ActiveMeasure];
    if (active.association == cagex::Association::Vertex)
      output->GetPointData()->SetActiveScalars(active.name.c_str());
    else
      output->GetCellData()->SetActiveScalars(active.name.c_str());
    this->UpdateProgress(1.0);
  } catch (const std::exception& e) {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkDistortionFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ActiveMeasure: " << this->ActiveMeasure << "\n";
}
