#include "cagex/vtk/vtkCageCorrectionFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/vtk/convert.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageCorrectionFilter);

void vtkCageCorrectionFilter::SetCorrection(const cagex::CageCorrection& correction) {
  if (correction == this->Correction) return;
  this->Correction = correction;
  this->Modified();
}

int vtkCageCorrectionFilter::RequestData(vtkInformation*, vtkInformationVector** in,
                                         vtkInformationVector* out) {
  vtkPolyData* fitted = vtkPolyData::GetData(in[0]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!fitted) {
    vtkErrorMacro(<< "cage correction: needs the deformed cage (port 0)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "cage correction", [&] {
    namespace cv = cagex::vtk;
    // The fit's warnings stay on the fit's output (else the node would post them twice).
    cv::shallow_copy_without_warnings(output, fitted);
    if (!this->Correction.empty())
      cv::set_points(output, cagex::corrected_cage(cv::points_of(fitted), this->Correction));
  });
}

void vtkCageCorrectionFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Corrected vertices: " << this->Correction.size() << "\n";
}
