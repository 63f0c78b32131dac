#include "cagex/vtk/vtkShapeRefinementFilter.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkShapeRefinementFilter);

vtkShapeRefinementFilter::vtkShapeRefinementFilter() { this->SetNumberOfInputPorts(2); }

int vtkShapeRefinementFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* t0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* t1 = vtkPolyData::GetData(in[1]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!t0 || !t1) {
    vtkErrorMacro(<< "refinement: needs T0 (port 0) and T1 (port 1)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "refinement", [&] {
    namespace cv = cagex::vtk;
    cv::shallow_copy_without_warnings(output, t1);
    this->Result = cagex::RefineResult{};
    this->Warnings.clear();
    if (!this->Enabled) return;
    const cagex::SurfaceMesh rest = cv::from_polydata(t0, "T0");
    cv::AlgorithmProgress progress(this);
    // The transfer filter's count of T1's inverted faces, when it is upstream.
    const int t1_inverted = static_cast<int>(cv::field_scalar(t1, "inverted_face_count", -1.0));
    cagex::RefineStage st =
        cagex::refine_target(rest, cv::from_polydata(t1, "T1"), this->Options, &progress, t1_inverted);
    cv::set_points(output, st.T_ref.V);
    auto energy = vtkSmartPointer<vtkDoubleArray>::New();
    energy->SetName("refine_energy");
    for (double e : st.refine.energy) energy->InsertNextValue(e);
    output->GetFieldData()->RemoveArray("refine_energy");
    output->GetFieldData()->AddArray(energy);
    cv::set_field_scalar(output, "refine_iterations", st.refine.iterations);
    cv::set_field_scalar(output, "inverted_face_count_before", static_cast<double>(st.refine.inverted_before));
    cv::set_field_scalar(output, "inverted_face_count", static_cast<double>(st.refine.inverted_after));
    for (const std::string& w : st.warnings) cv::add_warning(output, w);
    this->Result = std::move(st.refine);
    this->Warnings = std::move(st.warnings);
  });
}

void vtkShapeRefinementFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Enabled: " << this->Enabled << "\n"
     << indent << "Weight: " << this->Options.weight << "\n"
     << indent << "MaxIterations: " << this->Options.max_iterations << "\n"
     << indent << "RelativeTolerance: " << this->Options.relative_tolerance << "\n"
     << indent << "RepairFolds: " << this->Options.repair_folds << "\n";
}
