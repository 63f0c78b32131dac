#include "cagex/vtk/vtkCageFitFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/fit/cage_fit.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageFitFilter);

vtkCageFitFilter::vtkCageFitFilter() { this->SetNumberOfInputPorts(3); }

int vtkCageFitFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* s0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* s1 = vtkPolyData::GetData(in[1]);
  vtkPolyData* cage = vtkPolyData::GetData(in[2]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!s0 || !s1 || !cage) {
    vtkErrorMacro(<< "cage fit: needs S0 with coordinates (port 0), S1 (port 1) and the rest cage (port 2)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "cage fit", [&] {
    namespace cv = cagex::vtk;
    const cagex::Cage c = cv::cage_from_polydata(cage);
    const cagex::CageCoordinates coords = cv::coordinates_of(s0, "S0");
    cv::AlgorithmProgress progress(this);
    this->Result = cagex::fit_cage(coords, c, cv::points_of(s0), cv::points_of(s1), this->Options, &progress);
    const cagex::FitResult& r = this->Result;
    cagex::vtk::shallow_copy_without_warnings(output, cage);
    cv::set_points(output, r.deformed_cage_V);
    cv::set_field_scalar(output, "fit_residual_relative", r.residual_relative);
    cv::set_field_scalar(output, "fit_rank_deficient", r.rank_deficient ? 1.0 : 0.0);
    cv::set_field_scalar(output, "fit_rank", r.rank);
    for (const std::string& w : r.warnings) cv::add_warning(output, w);
  });
}

void vtkCageFitFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FitMode: " << cagex::to_string(this->Options.mode) << "\n"
     << indent << "Regularizer: " << cagex::to_string(this->Options.regularizer) << "\n"
     << indent << "Weight: " << this->Options.weight << "\n"
     << indent << "MaxIterations: " << this->Options.max_iterations << "\n";
}
