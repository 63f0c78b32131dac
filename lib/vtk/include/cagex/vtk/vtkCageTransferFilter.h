// vtkCageTransferFilter (paper Eq. 4): T1 = A_t V_C1 (+ the Green face
// term). Inputs: port 0 T0 carrying its coordinates, port 1 the rest cage,
// port 2 the deformed cage. Output: T1 (T0's faces: quads stay quads).
// Field data: "inverted_face_count", "deformed_cage_self_intersections",
// "warnings" for the paper's failure case (Fig. 18).
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include <string>
#include <vector>

#include "cagex/pipeline/pipeline.h"
#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageTransferFilter : public vtkPolyDataAlgorithm {
 public:
  static vtkCageTransferFilter* New();
  vtkTypeMacro(vtkCageTransferFilter, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // The checks and warnings of the last run (cagex::transfer_target).
  const cagex::TransferCheck& GetCheck() const { return this->Check; }
  const std::vector<std::string>& GetWarnings() const { return this->Warnings; }
  void SetCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(1, o); }
  void SetDeformedCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(2, o); }

 protected:
  vtkCageTransferFilter();
  ~vtkCageTransferFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  cagex::TransferCheck Check;
  std::vector<std::string> Warnings;

 private:
  vtkCageTransferFilter(const vtkCageTransferFilter&) = delete;
  void operator=(const vtkCageTransferFilter&) = delete;
};
