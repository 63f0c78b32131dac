#include "cagex/vtk/vtkCageAlignmentFilter.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/fit/alignment.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageAlignmentFilter);

vtkCageAlignmentFilter::vtkCageAlignmentFilter() {
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(2);
}

int vtkCageAlignmentFilter::FillInputPortInformation(int port, vtkInformation* info) {
  // T0 only needs points.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 2 ? "vtkPointSet" : "vtkPolyData");
  return 1;
}

int vtkCageAlignmentFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* s0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* s1 = vtkPolyData::GetData(in[1]);
  vtkPointSet* t0 = vtkPointSet::GetData(in[2]);
  vtkPolyData* o0 = vtkPolyData::GetData(out, 0);
  vtkPolyData* o1 = vtkPolyData::GetData(out, 1);
  if (!s0 || !s1 || !t0) {
    vtkErrorMacro(<< "alignment: needs S0 (port 0), S1 (port 1) and T0 (port 2)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "alignment", [&] {
    namespace cv = cagex::vtk;
    const Eigen::MatrixX3d S0 = cv::points_of(s0), S1 = cv::points_of(s1);
    if (S0.rows() != S1.rows())
      throw cagex::Error(cagex::ErrorKind::Mismatch, "S0 has " + std::to_string(S0.rows()) + " points, S1 has " +
                                                         std::to_string(S1.rows()));
    cv::AlgorithmProgress progress(this);
    this->Result = cagex::compute_alignment(S0, cv::points_of(t0), this->Options, &progress);
    const cagex::Alignment& a = this->Result;
    cagex::vtk::shallow_copy_without_warnings(o0, s0);
    cagex::vtk::shallow_copy_without_warnings(o1, s1);
    cv::set_points(o0, cagex::apply_transform(a.transform, S0));
    cv::set_points(o1, cagex::apply_transform(a.transform, S1));
    for (vtkPolyData* o : {o0, o1}) {
      auto m = vtkSmartPointer<vtkDoubleArray>::New();
      m->SetName("alignment_transform");
      for (int i = 0; i < 16; ++i) m->InsertNextValue(a.transform(i / 4, i % 4));
      o->GetFieldData()->RemoveArray("alignment_transform");
      o->GetFieldData()->AddArray(m);
      cv::set_field_scalar(o, "alignment_mismatch", a.mismatch);
      cv::set_field_scalar(o, "alignment_scale", a.scale);
      if (o == o0)
        for (const std::string& w : a.warnings) cv::add_warning(o, w);
    }
  });
}

void vtkCageAlignmentFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << cagex::to_string(this->Options.mode) << "\n"
     << indent << "Flips: " << this->Options.flips[0] << " " << this->Options.flips[1] << " "
     << this->Options.flips[2] << "\n"
     << indent << "ScaleToTarget: " << this->Options.scale_to_target << "\n";
}
