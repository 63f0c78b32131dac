// PROVISIONAL, to be replaced by lib/vtk's stage filters (issue 6) as they
// land. A stand-in pipeline stage so that the GUI's pipeline machinery
// (execution on a worker thread, out-of-date tracking, cancel, per-node run
// counts) is a real VTK pipeline before the real filters exist. It computes
// nothing of the paper: it passes one input through (mode Pass), puts a box
// around input 0 (mode BoundingCage), or blends input 0 to input 1 by the
// requested time step (mode Blend, frames t = i / (FrameCount - 1)).
#pragma once

#include <map>
#include <string>

#include <vtkPolyDataAlgorithm.h>

namespace cagex::ui {

class vtkProvisionalStageFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkProvisionalStageFilter* New();
  vtkTypeMacro(vtkProvisionalStageFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Mode { Pass = 0, BoundingCage = 1, Blend = 2 };
  vtkSetClampMacro(Mode, int, Pass, Blend);
  vtkGetMacro(Mode, int);
  // Which input each output copies (mode Pass); default output j <- input j.
  void SetPorts(int inputs, int outputs);
  vtkSetMacro(PassInput, int);
  vtkGetMacro(PassInput, int);
  vtkSetClampMacro(FrameCount, int, 2, 1000);
  vtkGetMacro(FrameCount, int);

  // Named parameters standing in for the real filter's vtkSetMacro members;
  // Modified() only when the value changes, as vtkSetMacro does.
  void SetParameter(const std::string& name, double value);
  double GetParameter(const std::string& name, double fallback = 0.0) const;

 protected:
  vtkProvisionalStageFilter();
  ~vtkProvisionalStageFilter() override = default;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

 private:
  vtkProvisionalStageFilter(const vtkProvisionalStageFilter&) = delete;
  void operator=(const vtkProvisionalStageFilter&) = delete;
  int Mode = Pass;
  int PassInput = 0;
  int FrameCount = 10;
  std::map<std::string, double> Parameters;
};

}  // namespace cagex::ui
