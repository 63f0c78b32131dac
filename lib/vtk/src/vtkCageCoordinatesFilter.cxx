#include "cagex/vtk/vtkCageCoordinatesFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/coordinates.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageCoordinatesFilter);

vtkCageCoordinatesFilter::vtkCageCoordinatesFilter() { this->SetNumberOfInputPorts(2); }

int vtkCageCoordinatesFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* model = vtkPolyData::GetData(in[0]);
  vtkPolyData* cage = vtkPolyData::GetData(in[1]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!model || !cage) {
    vtkErrorMacro(<< "coordinates: needs the model (port 0) and the cage (port 1)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "coordinates", [&] {
    namespace cv = cagex::vtk;
    const cagex::Cage c = cv::cage_from_polydata(cage);
    cagex::CoordinateOptions o;
    o.threads = this->Threads;
    o.harmonic_resolution = this->HarmonicResolution;
    cv::AlgorithmProgress progress(this);
    const cagex::CageCoordinates coords = cagex::compute_coordinates(
        static_cast<cagex::CoordinateKind>(this->CoordinateKind), cv::points_of(model), c, o, &progress);
    cagex::vtk::shallow_copy_without_warnings(output, model);
    cv::attach_coordinates(output, coords);
    if (!coords.outside.empty())
      cv::add_warning(output, std::to_string(coords.outside.size()) + " of " +
                                  std::to_string(model->GetNumberOfPoints()) + " points are outside the cage");
  });
}

void vtkCageCoordinatesFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CoordinateKind: " << cagex::to_string(static_cast<cagex::CoordinateKind>(this->CoordinateKind))
     << "\n" << indent << "HarmonicResolution: " << this->HarmonicResolution << "\n"
     << indent << "Threads: " << this->Threads << "\n";
}
