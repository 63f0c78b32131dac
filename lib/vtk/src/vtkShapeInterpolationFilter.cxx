#include "cagex/vtk/vtkShapeInterpolationFilter.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <algorithm>

#include "cagex/interpolation.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkShapeInterpolationFilter);

vtkShapeInterpolationFilter::vtkShapeInterpolationFilter() {
  this->SetNumberOfInputPorts(2);
  this->ParameterTime.Modified();
}

void vtkShapeInterpolationFilter::SetMethod(int method) {
  method = std::clamp(method, 0, 2);
  if (method == this->Method) return;
  this->Method = method;
  this->ParameterTime.Modified();
  this->Modified();
}

void vtkShapeInterpolationFilter::SetNumberOfFrames(int frames) {
  frames = std::clamp(frames, 0, 10000);
  if (frames == this->NumberOfFrames) return;
  this->NumberOfFrames = frames;
  this->ParameterTime.Modified();
  this->Modified();
}

void vtkShapeInterpolationFilter::SetBlendRigid(vtkTypeBool blend) {
  if (blend == this->BlendRigid) return;
  this->BlendRigid = blend;
  this->ParameterTime.Modified();
  this->Modified();
}

int vtkShapeInterpolationFilter::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) {
  vtkPolyData* p0 = vtkPolyData::GetData(in[0]);
  vtkPolyData* p1 = vtkPolyData::GetData(in[1]);
  vtkPolyData* output = vtkPolyData::GetData(out);
  if (!p0 || !p1) {
    vtkErrorMacro(<< "interpolation: needs P0 (port 0) and P1 (port 1)");
    return 0;
  }
  return cagex::vtk::run_stage(this, "interpolation", [&] {
    namespace cv = cagex::vtk;
    const bool stale = this->Cache.empty() || this->ParameterTime > this->CacheTime ||
                       p0->GetMTime() > this->CacheTime || p1->GetMTime() > this->CacheTime;
    if (stale) {
      this->Cache.clear();
      cagex::InterpolationOptions o;
      o.method = static_cast<cagex::InterpolationMethod>(this->Method);
      o.frames = this->NumberOfFrames;
      o.blend_rigid = this->BlendRigid != 0;
      cv::AlgorithmProgress progress(this);
      cagex::InterpolationResult r =
          cagex::interpolate(cv::from_polydata(p0, "P0"), cv::points_of(p1), o, &progress);
      this->Cache = std::move(r.frames);
      this->CacheDeviation = r.edge_length_deviation_max;
      this->CacheTime.Modified();
      ++this->PathComputations;
    }
    const int n = static_cast<int>(this->Cache.size());
    const int i = std::min(this->FrameIndex, n - 1);
    cagex::vtk::shallow_copy_without_warnings(output, p0);
    cv::set_points(output, this->Cache[i]);
    cv::set_field_scalar(output, "frame_time", n > 1 ? double(i) / (n - 1) : 0.0);
    cv::set_field_scalar(output, "edge_length_deviation_max", this->CacheDeviation);
  });
}

void vtkShapeInterpolationFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << cagex::to_string(static_cast<cagex::InterpolationMethod>(this->Method)) << "\n"
     << indent << "NumberOfFrames: " << this->NumberOfFrames << "\n"
     << indent << "BlendRigid: " << this->BlendRigid << "\n"
     << indent << "FrameIndex: " << this->FrameIndex << "\n";
}
