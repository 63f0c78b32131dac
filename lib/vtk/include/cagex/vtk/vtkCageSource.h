// vtkCageSource (paper Sec. 3.2): the cage around the models connected to
// input port 0 (repeatable: e.g. aligned S0 and T0; optional for a cage file).
// Output: a closed, outward triangle cage (cagex::build_cage). Field data:
// "cage_outside_counts" (per model), "cage_self_intersections", "warnings".
#pragma once

#include <vtkPolyDataAlgorithm.h>

#include "cagex/vtk/cagex_vtk_export.h"

class CAGEX_VTK_EXPORT vtkCageSource : public vtkPolyDataAlgorithm {
 public:
  static vtkCageSource* New();
  vtkTypeMacro(vtkCageSource, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  // cagex::CageKind: 0 box, 1 icosahedron, 2 sphere42, 3 sphere162, 4 file,
  // 5 custom, 6 joint.
  vtkSetClampMacro(CageKind, int, 0, 6);
  vtkGetMacro(CageKind, int);
  vtkSetClampMacro(VertexBudget, int, 4, 100000);
  vtkGetMacro(VertexBudget, int);
  vtkSetClampMacro(Margin, double, 0.0, 10.0);
  vtkGetMacro(Margin, double);
  vtkSetStringMacro(FileName);  // CageKind file
  vtkGetStringMacro(FileName);

 protected:
  vtkCageSource();
  ~vtkCageSource() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int CageKind = 6;
  int VertexBudget = 40;
  double Margin = 0.1;
  char* FileName = nullptr;

 private:
  vtkCageSource(const vtkCageSource&) = delete;
  void operator=(const vtkCageSource&) = delete;
};
