#include "cagex/vtk/vtkCageSource.h"

#include <vtkAlgorithmOutput.h>
#include <vtkIntArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include "cagex/cage_builder.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkCageSource);

vtkCageSource::vtkCageSource() { this->SetNumberOfInputPorts(1); }
vtkCageSource::~vtkCageSource() { this->SetFileName(nullptr); }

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
    cagex::CageOptions o;
    o.kind = static_cast<cagex::CageKind>(this->CageKind);
    o.vertex_budget = this->VertexBudget;
    o.margin = this->Margin;
    if (this->FileName) o.file = this->FileName;
    if (o.kind == cagex::CageKind::File && o.file.empty())
      throw cagex::Error(cagex::ErrorKind::InvalidArgument, "cage kind 'file' needs a FileName");
    if (models.empty() && o.kind != cagex::CageKind::File)
      throw cagex::Error(cagex::ErrorKind::InvalidArgument, "no models connected to build the cage around");
    cv::AlgorithmProgress progress(this);
    cagex::CageReport report;
    const cagex::Cage cage = cagex::build_cage(models, o, &report, &progress);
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
  os << indent << "CageKind: " << cagex::to_string(static_cast<cagex::CageKind>(this->CageKind)) << "\n"
     << indent << "VertexBudget: " << this->VertexBudget << "\n"
     << indent << "Margin: " << this->Margin << "\n"
     << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
