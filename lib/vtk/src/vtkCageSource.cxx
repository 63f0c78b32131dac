#include "cagex/vtk/vtkCageSource.h"

#include <vtkAlgorithmOutput.h>
#include <vtkIntArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/cage/cage_builder.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageSource);

vtkCageSource::vtkCageSource() { this->SetNumberOfInputPorts(1); }

int vtkCageSource::FillInputPortInformation(int, vtkInformation* info) {
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkCageSource::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* output = vtkPolyData::GetData(out);
  return cagex::vtk::run_stage(this, "cage", [&] {
    namespace cv = cagex::vtk;
    std::vector<Eigen::MatrixX3d> models;
    for (int i = 0; i < in[0]->GetNumberOfInformationObjects(); ++i)
      models.push_back(cv::points_of(vtkPointSet::GetData(in[0], i)));
    const cagex::CageOptions& o = this->Options;
    if (o.kind == cagex::CageKind::File && o.file.empty())
      throw cagex::Error(cagex::ErrorKind::InvalidArgument, "cage kind 'file' needs a cage file (cage.file)");
    if (models.empty() && o.kind != cagex::CageKind::File)
      throw cagex::Error(cagex::ErrorKind::InvalidArgument, "no models connected to build the cage around");
    cv::AlgorithmProgress progress(this);
    this->Report = cagex::CageReport{};
    this->ResultCage = cagex::build_cage(models, o, &this->Report, &progress);
    const cagex::Cage& cage = this->ResultCage;
    const cagex::CageReport& report = this->Report;
    output->ShallowCopy(cv::to_polydata(cagex::SurfaceMesh::from_triangles(cage.V, cage.F)));
    auto outside = vtkSmartPointer<vtkIntArray>::New();
    outside->SetName("cage_outside_counts");
    for (int n : report.outside) outside->InsertNextValue(n);
    output->GetFieldData()->AddArray(outside);
    cv::set_field_scalar(output, "cage_self_intersections", report.self_intersecting_pairs);
    for (const std::string& w : report.warnings) cv::add_warning(output, w);
  });
}

void vtkCageSource::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CageKind: " << cagex::to_string(this->Options.kind) << "\n"
     << indent << "VertexBudget: " << this->Options.vertex_budget << "\n"
     << indent << "Margin: " << this->Options.margin << "\n"
     << indent << "File: " << this->Options.file.string() << "\n";
}
