// vtkShapeInterpolationFilter (paper Sec. 3.4, Eq. 6): frames between two
// poses of one mesh (port 0 P0 = T0, port 1 P1 = T_op). Output: frame
// FrameIndex (0 = P0, frames + 1 = P1; clamped). The path is computed once
// per change of the inputs or of the options; changing FrameIndex only picks
// another cached frame. Field
// data: "frame_time" (t in [0, 1]), "edge_length_deviation_max".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <Eigen/Core>
#include <vector>

#include "cagex/shape/interpolation.h"
#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkShapeInterpolationFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkShapeInterpolationFilter* New();
  vtkTypeMacro(vtkShapeInterpolationFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // lib/core's options (cagex::InterpolationOptions; frames = intermediate
  // frames n). With n = 0 there is no path: the output is P1.
  void SetOptions(const cagex::InterpolationOptions& options);
  const cagex::InterpolationOptions& GetOptions() const { return this->Options; }
  // The last computed path's report (its frames are the cache).
  const cagex::InterpolationResult& GetResult() const { return this->Result; }
  const std::vector<Eigen::MatrixX3d>& GetFrames() const { return this->Cache; }
  vtkSetClampMacro(FrameIndex, int, 0, VTK_INT_MAX);
  vtkGetMacro(FrameIndex, int);
  // Number of frames of the last computed path (n + 2), 0 before.
  int GetNumberOfComputedFrames() const { return static_cast<int>(this->Cache.size()); }
  // How often the path itself was computed (for tests and the GUI).
  int GetPathComputations() const { return this->PathComputations; }
  void SetTargetConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }

 protected:
  vtkShapeInterpolationFilter();
  ~vtkShapeInterpolationFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::InterpolationOptions Options;
  cagex::InterpolationResult Result;
  int FrameIndex = 0;
  vtkTimeStamp ParameterTime;  // Options changed
  vtkTimeStamp CacheTime;
  std::vector<Eigen::MatrixX3d> Cache;
  int PathComputations = 0;

 private:
  vtkShapeInterpolationFilter(const vtkShapeInterpolationFilter&) = delete;
  void operator=(const vtkShapeInterpolationFilter&) = delete;
};
