#include "provisional_stage_filter.h"

#include <vtkCubeSource.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTriangleFilter.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cagex::ui {

vtkStandardNewMacro(vtkProvisionalStageFilter);

vtkProvisionalStageFilter::vtkProvisionalStageFilter() { SetPorts(1, 1); }

void vtkProvisionalStageFilter::SetPorts(int inputs, int outputs) {
  SetNumberOfInputPorts(inputs);
  SetNumberOfOutputPorts(outputs);
}

void vtkProvisionalStageFilter::SetParameter(const std::string& name, double value) {
  auto it = Parameters.find(name);
  if (it != Parameters.end() && it->second == value) return;
  Parameters[name] = value;
  Modified();
}

double vtkProvisionalStageFilter::GetParameter(const std::string& name, double fallback) const {
  auto it = Parameters.find(name);
  return it == Parameters.end() ? fallback : it->second;
}

int vtkProvisionalStageFilter::RequestInformation(vtkInformation*, vtkInformationVector**,
                                                  vtkInformationVector* outputVector) {
  if (Mode != Blend) return 1;
  // Advertise the frames as time steps so that UpdateTimeStep(t) asks for one.
  std::vector<double> steps(FrameCount);
  for (int i = 0; i < FrameCount; ++i) steps[i] = double(i) / (FrameCount - 1);
  vtkInformation* out = outputVector->GetInformationObject(0);
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), FrameCount);
  double range[2] = {0.0, 1.0};
  out->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

int vtkProvisionalStageFilter::RequestData(vtkInformation*, vtkInformationVector** inputVector,
                                           vtkInformationVector* outputVector) {
  const int inputs = GetNumberOfInputPorts();
  auto input = [&](int port) { return vtkPolyData::GetData(inputVector[port], 0); };
  for (int port = 0; port < inputs; ++port) {
    if (!input(port)) {
      vtkErrorMacro("input " << port << ": no polygon data connected");
      return 0;
    }
  }
  UpdateProgress(0.0);
  if (Mode == BoundingCage) {
    double b[6];
    input(0)->GetBounds(b);
    vtkNew<vtkCubeSource> box;
    box->SetBounds(b[0] - 0.05 * (b[1] - b[0]), b[1] + 0.05 * (b[1] - b[0]),
                   b[2] - 0.05 * (b[3] - b[2]), b[3] + 0.05 * (b[3] - b[2]),
                   b[4] - 0.05 * (b[5] - b[4]), b[5] + 0.05 * (b[5] - b[4]));
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputConnection(box->GetOutputPort());
    triangles->Update();
    vtkPolyData::GetData(outputVector, 0)->ShallowCopy(triangles->GetOutput());
  } else if (Mode == Blend) {
    vtkPolyData* a = input(0);
    vtkPolyData* b = inputs > 1 ? input(1) : input(0);
    vtkInformation* out = outputVector->GetInformationObject(0);
    double t = out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                   ? out->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
                   : 1.0;
    t = std::clamp(t, 0.0, 1.0);
    vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
    output->ShallowCopy(a);
    if (b->GetNumberOfPoints() == a->GetNumberOfPoints()) {
      vtkNew<vtkPoints> points;
      points->SetDataTypeToDouble();
      points->SetNumberOfPoints(a->GetNumberOfPoints());
      for (vtkIdType i = 0; i < a->GetNumberOfPoints(); ++i) {
        double p[3], q[3];
        a->GetPoint(i, p);
        b->GetPoint(i, q);
        points->SetPoint(i, p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]),
                         p[2] + t * (q[2] - p[2]));
      }
      output->SetPoints(points);
    }
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), t);
  } else {
    for (int port = 0; port < GetNumberOfOutputPorts(); ++port) {
      const int from = GetNumberOfOutputPorts() == 1 ? PassInput : std::min(port, inputs - 1);
      vtkPolyData::GetData(outputVector, port)->ShallowCopy(input(from));
    }
  }
  UpdateProgress(1.0);
  return 1;
}

void vtkProvisionalStageFilter::PrintSelf(ostream& os, vtkIndent indent) {
  Superclass::PrintSelf(os, indent);
  os << indent << "Mode: " << Mode << "\n" << indent << "PassInput: " << PassInput << "\n"
     << indent << "FrameCount: " << FrameCount << "\n";
  for (const auto& [name, value] : Parameters) os << indent << name << ": " << value << "\n";
}

}  // namespace cagex::ui
