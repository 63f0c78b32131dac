// SurfaceMesh <-> vtkPolyData, and the small conventions by which the filters
// attach results to their outputs (named arrays, map metadata and warnings in
// field data). Polygon faces are kept as they are: a quad stays a quad cell.
#pragma once

#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cagex/mesh/mesh.h"
#include "cagex/quality/quality.h"

class vtkDataObject;
class vtkPointSet;
class vtkPolyData;

namespace cagex::vtk {

// Points as double, faces as polygon cells (one cell per face, same order).
vtkSmartPointer<vtkPolyData> to_polydata(const SurfaceMesh& mesh);

// Polygons (vtkPolyData::GetPolys) in cell order; triangle strips become
// triangles after them. Vertices and lines are ignored. Throws
// Error(NoFaces) when there is no polygon, Error(NonFinite) on a NaN point;
// name is used in messages.
SurfaceMesh from_polydata(vtkPolyData* polydata, const std::string& name = "input");

// #V by 3 positions of any point set (0 rows for null).
Eigen::MatrixX3d points_of(vtkPointSet* points);
// Replaces the point coordinates (double precision) of output; rows = #points.
void set_points(vtkPointSet* output, const Eigen::MatrixX3d& V);

// Field data conventions, read by the renderer, the GUI and the report:
//   array "<name>" in point data (Vertex) or cell data (Face)
//   field data "<name>_range"    2 doubles: suggested display range
//   field data "<name>_colormap" 1 string: colour-map name (quality.h)
//   field data "<name>_title"    1 string: human title
void attach_map(vtkPolyData* output, const QualityMap& map);
// Reads back what attach_map wrote. False when the array is not there.
bool map_metadata(vtkDataObject* data, const std::string& name, ScalarRange* range,
                  std::string* colormap, std::string* title = nullptr);

// Warnings as field data string array "warnings" (appended).
void add_warning(vtkDataObject* output, const std::string& message);
// output->ShallowCopy(input) without input's "warnings": a stage reports its
// own warnings only, and add_warning never appends to its input's (shared)
// array.
void shallow_copy_without_warnings(vtkDataObject* output, vtkDataObject* input);
std::vector<std::string> warnings_of(vtkDataObject* data);

// Field data scalar "<name>" (1 double); get returns fallback when absent.
void set_field_scalar(vtkDataObject* output, const std::string& name, double value);
double field_scalar(vtkDataObject* data, const std::string& name, double fallback = 0.0);

}  // namespace cagex::vtk
