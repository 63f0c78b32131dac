#include "cagex/vtk/vtkShapeInterpolationFilter.h"

#include "cagex/pipeline/option_equality.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

#include <algorithm>

#include "cagex/shape/interpolation.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "stage_common.h"

vtkStandardNewMacro(vtkShapeInterpolationFilter);

vtkShapeInterpolationFilter::vtkShapeInterpolationFilter() {
  this->SetNumberOfInputPorts(2);
  this->ParameterTime.Modified();
}

void vtkShapeInterpolationFilter::SetOptions(const cagex::InterpolationOptions& options) {
  if (options == this->Options) return;
  this->Options = options;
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
      cv::AlgorithmProgress progress(this);
      if (this->Options.frames > 0) {
        this->Result = cagex::interpolate(cv::from_polydata(p0, "P0"), cv::points_of(p1), this->Options, &progress);
        this->Cache = std::move(this->Result.frames);
        this->Result.frames.clear();
      } else {
        this->Result = cagex::InterpolationResult{};
        this->Cache = {cv::points_of(p1)};
      }
      this->CacheTime.Modified();
      ++this->PathComputations;
    }
    const int n = static_cast<int>(this->Cache.size());
    const int i = std::min(this->FrameIndex, n - 1);
    cagex::vtk::shallow_copy_without_warnings(output, p0);
    cv::set_points(output, this->Cache[i]);
    cv::set_field_scalar(output, "frame_time", n > 1 ? double(i) / (n - 1) : 0.0);
    cv::set_field_scalar(output, "edge_length_deviation_max", this->Result.edge_length_deviation_max);
  });
}

void vtkShapeInterpolationFilter::PrintSelf(ostream& os, vtkIndent indent) {
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Method: " << cagex::to_string(this->Options.method) << "\n"
     << indent << "Frames: " << this->Options.frames << "\n"
     << indent << "BlendRigid: " << this->Options.blend_rigid << "\n"
     << indent << "FrameIndex: " << this->FrameIndex << "\n";
}
