// Reading a mesh file into vtkPolyData for the GUI: lib/core's read_mesh
// (faces kept as read: quads stay quads) and lib/vtk's conversion. Throws
// cagex::Error whose message names the file and the reason.
#pragma once

#include <QString>
#include <vtkSmartPointer.h>

class vtkPolyData;

namespace cagex::ui {

vtkSmartPointer<vtkPolyData> read_polydata(const QString& path);

}  // namespace cagex::ui
