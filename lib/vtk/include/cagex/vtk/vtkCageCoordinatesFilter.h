// vtkCageCoordinatesFilter (paper Eq. 1-3): cage coordinates of the points
// of the model on port 0 with respect to the cage on port 1 (MVC, GC or HC,
// cagex::compute_coordinates). Output: the model, unchanged, carrying the
// coordinates in field data (cagex/vtk/stage_data.h), and a warning when
// points lie outside the cage.
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkCageCoordinatesFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageCoordinatesFilter* New();
  vtkTypeMacro(vtkCageCoordinatesFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // lib/core's coordinate kind and options.
  void SetCoordinateKind(cagex::CoordinateKind kind) {
    if (kind != this->Kind) {
      this->Kind = kind;
      this->Modified();
    }
  }
  cagex::CoordinateKind GetCoordinateKind() const { return this->Kind; }
  cagexStageOptionsMacro(cagex::CoordinateOptions);
  // The source's coordinates warn about points outside the cage; a target's
  // are reported by the transfer (cagex::transfer_target).
  vtkSetMacro(ReportOutside, bool);
  vtkGetMacro(ReportOutside, bool);
  // Points outside the cage in the last run.
  int GetNumberOfOutsidePoints() const { return this->Outside; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  void SetCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }

 protected:
  vtkCageCoordinatesFilter();
  ~vtkCageCoordinatesFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::CoordinateKind Kind = cagex::PipelineParams{}.coords;
  cagex::CoordinateOptions Options;
  bool ReportOutside = true;
  int Outside = 0;
  std::vector<std::string> Warnings;

 private:
  vtkCageCoordinatesFilter(const vtkCageCoordinatesFilter&) = delete;
  void operator=(const vtkCageCoordinatesFilter&) = delete;
};
