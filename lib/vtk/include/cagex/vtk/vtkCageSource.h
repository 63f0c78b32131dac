// vtkCageSource (paper Sec. 3.2): the cage around the models connected to
// input port 0 (repeatable: e.g. aligned S0 and T0; optional for a cage file).
// Output: a closed, outward triangle cage (cagex::build_cage). Field data:
// "cage_outside_counts" (per model), "cage_self_intersections", "warnings".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/cage/cage_builder.h"
#include "cagex/vtk/cagex_vtk_export.h"
#include "cagex/vtk/stage_options.h"

class CAGEX_VTK_EXPORT vtkCageSource : public vtkPolyDataAlgorithm {
 public:
  static vtkCageSource* New();
  vtkTypeMacro(vtkCageSource, vtkPolyDataAlgorithm)
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::CageKind: 0 box, 1 icosahedron, 2 sphere42, 3 sphere162, 4 file,
  // 5 custom, 6 joint.
  // lib/core's options (cagex::CageOptions); the cage and report of the last run.
  cagexStageOptionsMacro(cagex::CageOptions);
  const cagex::Cage& GetCage() const { return this->ResultCage; }
  const cagex::CageReport& GetReport() const { return this->Report; }

 protected:
  vtkCageSource();
  ~vtkCageSource() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  cagex::CageOptions Options;
  cagex::Cage ResultCage;
  cagex::CageReport Report;

 private:
  vtkCageSource(const vtkCageSource&) = delete;
  void operator=(const vtkCageSource&) = delete;
};
