// How the stage filters pass lib/core data along a VTK pipeline.
//   Cage: a vtkPolyData of triangles (Nc points, Fc cells).
//   Cage coordinates: field data of the model they belong to (not point data,
//   so that no downstream filter interpolates them):
//     "cage_phi"   vtkDoubleArray, N tuples of Nc components
//     "cage_psi"   vtkDoubleArray, N tuples of Fc components (Green only)
//     "cage_rest_face_normals"  Fc tuples of 3 (Green only)
//     "cage_coordinate_kind"    string "mvc" / "gc" / "hc"
//     "cage_outside"            vtkIdTypeArray of the outside point indices
#pragma once

#include <string>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/progress.h"

class vtkAlgorithm;
class vtkDataObject;
class vtkPolyData;

namespace cagex::vtk {

// Throws Error(InvalidCage) when the polydata has non-triangle cells.
Cage cage_from_polydata(vtkPolyData* polydata, const std::string& name = "cage");

void attach_coordinates(vtkDataObject* output, const CageCoordinates& coords);
// Throws Error(InvalidArgument) when data carries no coordinates.
CageCoordinates coordinates_of(vtkDataObject* data, const std::string& name = "input");

// lib/core's Progress reported through an algorithm: report -> UpdateProgress,
// cancelled <- GetAbortExecute (set by AbortExecuteOn, e.g. from a GUI thread).
class AlgorithmProgress : public Progress {
 public:
  explicit AlgorithmProgress(vtkAlgorithm* algorithm) : algorithm_(algorithm) {}
  void report(const std::string& stage, double fraction) override;
  bool cancelled() const override;

 private:
  vtkAlgorithm* algorithm_;
};

}  // namespace cagex::vtk
