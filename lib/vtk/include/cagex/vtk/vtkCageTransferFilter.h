// vtkCageTransferFilter (paper Eq. 4): T1 = A_t V_C1 (+ the Green face
// term). Inputs: port 0 T0 carrying its coordinates, port 1 the rest cage,
// port 2 the deformed cage; for local cages (SetLocalCages, enabled) also
// port 3 the aligned S0 carrying its coordinates and port 4 the aligned S1,
// and optionally port 5 the fitted cage before the user's correction (its
// residual ranks the parts, so that an edit of the cage does not change
// which parts are caged; without it, port 2's).
// Output: T1 (T0's faces: quads stay quads).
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
  // Local cages (cagex/pipeline/local_cages.h), as run_pipeline makes them:
  // the source's rigid parts of aligned S0 -> S1, each fitted with the run's
  // coordinate kind and fit options.
  void SetSourceConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(3, o); }
  void SetSourcePoseConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(4, o); }
  void SetFittedCageConnection(vtkAlgorithmOutput* o) { this->SetInputConnection(5, o); }
  void SetLocalCages(const cagex::LocalCageOptions& local, cagex::CoordinateKind kind,
                     const cagex::CoordinateOptions& coord_options, const cagex::FitOptions& fit);
  const cagex::LocalCageOptions& GetLocalCageOptions() const { return this->Local; }
  // The last run's local cages (valid when GetLocalApplied()), with their
  // positions on T0: blend_local_cages(GetLocalCages(), global T1) is T1.
  bool GetLocalApplied() const { return this->LocalApplied; }
  const cagex::LocalCages& GetLocalCages() const { return this->LocalResult; }

 protected:
  vtkCageTransferFilter();
  ~vtkCageTransferFilter() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  cagex::TransferCheck Check;
  std::vector<std::string> Warnings;
  cagex::LocalCageOptions Local;
  cagex::CoordinateKind Kind = cagex::PipelineParams{}.coords;
  cagex::CoordinateOptions CoordOptions;
  cagex::FitOptions Fit;
  bool LocalApplied = false;
  cagex::LocalCages LocalResult;

 private:
  vtkCageTransferFilter(const vtkCageTransferFilter&) = delete;
  void operator=(const vtkCageTransferFilter&) = delete;
};
