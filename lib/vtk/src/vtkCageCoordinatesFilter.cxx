#include "cagex/vtk/vtkCageCoordinatesFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/coordinates/coordinates.h"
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
    cv::AlgorithmProgress progress(this);
    const cagex::CageCoordinates coords =
        cagex::compute_coordinates(this->Kind, cv::points_of(model), c, this->Options, &progress);
    cagex::vtk::shallow_copy_without_warnings(output, model);
    cv::attach_coordinates(output, coords);
    this->Outside = static_cast<int>(coords.outside.size());
    this->Warnings.clear();
    if (this->ReportOutside)
      this->Warnings = cagex::outside_warnings(this->Kind, this->Outside,
                                               static_cast<int>(model->GetNumberOfPoints()), "source");
    for (const std::string& w : this->Warnings) cv::add_warning(output, w);
  });
}

void vtkCageCoordinatesFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CoordinateKind: " << cagex::to_string(this->Kind) << "\n"
     << indent << "HarmonicResolution: " << this->Options.harmonic_resolution << "\n"
     << indent << "Threads: " << this->Options.threads << "\n";
}
