#include "cagex/vtk/vtkDetailOptimizationFilter.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/detail_optimization.h"
#include "cagex/quality.h"
#include "cagex/transfer.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkDetailOptimizationFilter);

vtkDetailOptimizationFilter::vtkDetailOptimizationFilter() { this->SetNumberOfInputPorts(2); }

int vtkDetailOptimizationFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* t0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* t1 = vtkPolyData::GetData(in[1]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!t0 || !t1) {
    vtkErrorMacro(<< "detail optimisation: needs T0 (port 0) and T1 (port 1)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "detail optimisation", [&] {
    namespace cv = cagex::vtk;
    const cagex::SurfaceMesh rest = cv::from_polydata(t0, "T0");
    cagex::DetailOptions o;
    o.omega = this->Omega;
    o.max_iterations = this->MaxIterations;
    o.relative_tolerance = this->RelativeTolerance;
    cv::AlgorithmProgress progress(this);
    const cagex::DetailResult r = cagex::optimize_detail(rest, cv::points_of(t1), o, &progress);
    cagex::vtk::shallow_copy_without_warnings(output, t1);
    cv::set_points(output, r.X);
    cv::attach_map(output, cagex::magnitude_map("detail_loss", "Detail loss | |Lx| - |L x0| |",
                                                cagex::detail_loss(rest, r.X, o.laplacian)));
    auto energy = vtkSmartPointer<vtkDoubleArray>::New();
    energy->SetName("detail_energy");
    for (double e : r.energy) energy->InsertNextValue(e);
    output->GetFieldData()->RemoveArray("detail_energy");
    output->GetFieldData()->AddArray(energy);
    cv::set_field_scalar(output, "detail_iterations", r.iterations);
    cv::set_field_scalar(output, "detail_converged", r.converged ? 1.0 : 0.0);
    const std::size_t inverted = cagex::inverted_faces(rest, r.X).size();
    cv::set_field_scalar(output, "inverted_face_count", static_cast<double>(inverted));
    if (inverted > 0)
      cv::add_warning(output, std::to_string(inverted) + " faces of T_op are inverted relative to T0");
    if (!r.converged)
      cv::add_warning(output, "detail optimisation stopped after " + std::to_string(r.iterations) +
                                  " iterations without converging");
  });
}

void vtkDetailOptimizationFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Omega: " << this->Omega << "\n"
     << indent << "MaxIterations: " << this->MaxIterations << "\n"
     << indent << "RelativeTolerance: " << this->RelativeTolerance << "\n";
}
