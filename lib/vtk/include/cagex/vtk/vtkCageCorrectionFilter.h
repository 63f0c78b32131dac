// vtkCageCorrectionFilter: the user's correction of the fitted cage
// (cagex::CageCorrection, transfer.h; the window's cage editing) between the
// cage fit and the transfer. Input: the deformed cage (vtkCageFitFilter's
// output). Output: the same cage with the offsets added to its vertices
// (cagex::corrected_cage); without a correction, the input's points. A
// changed correction re-executes the transfer and what follows it, not the
// fit.
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/fit/transfer.h"
#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageCorrectionFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageCorrectionFilter* New();
  vtkTypeMacro(vtkCageCorrectionFilter,
               vtkPolyDataAlgorithm) void PrintSelf(ostream& os, vtkIndent indent) override;

  // Marks the filter modified only when the correction changes.
  void SetCorrection(const cagex::CageCorrection& correction);
  const cagex::CageCorrection& GetCorrection() const { return this->Correction; }

 protected:
  vtkCageCorrectionFilter() = default;
  ~vtkCageCorrectionFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::CageCorrection Correction;

 private:
  vtkCageCorrectionFilter(const vtkCageCorrectionFilter&) = delete;
  void operator=(const vtkCageCorrectionFilter&) = delete;
};
