// vtkShapeInterpolationFilter (paper Sec. 3.4, Eq. 6): frames between two
// poses of one mesh (port 0 P0 = T0, port 1 P1 = T_op). Output: frame
// FrameIndex (0 = P0, NumberOfFrames + 1 = P1; clamped). The path is
// computed once per change of the inputs or of Method / NumberOfFrames /
// BlendRigid; changing FrameIndex only picks another cached frame. Field
// data: "frame_time" (t in [0, 1]), "edge_length_deviation_max".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <Eigen/Core>
#include <vector>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkShapeInterpolationFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkShapeInterpolationFilter* New();
  vtkTypeMacro(vtkShapeInterpolationFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::InterpolationMethod: 0 linear, 1 arap, 2 geodesic.
  void SetMethod(int method);
  vtkGetMacro(Method, int);
  void SetNumberOfFrames(int frames);  // intermediate frames n >= 0
  vtkGetMacro(NumberOfFrames, int);
  void SetBlendRigid(vtkTypeBool blend);
  vtkGetMacro(BlendRigid, vtkTypeBool);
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

  int Method = 1;
  int NumberOfFrames = 3;
  vtkTypeBool BlendRigid = 0;
  int FrameIndex = 0;
  vtkTimeStamp ParameterTime;  // Method / NumberOfFrames / BlendRigid changed
  vtkTimeStamp CacheTime;
  std::vector<Eigen::MatrixX3d> Cache;
  double CacheDeviation = 0.0;
  int PathComputations = 0;

 private:
  vtkShapeInterpolationFilter(const vtkShapeInterpolationFilter&) = delete;
  void operator=(const vtkShapeInterpolationFilter&) = delete;
};
