// Reading a mesh file into vtkPolyData for the GUI. Uses lib/core's read_mesh
// (faces kept as read: quads stay quads) when it is built, VTK's readers
// otherwise. Throws std::runtime_error (cagex::Error from read_mesh) whose
// message names the file and the reason.
#pragma once

#include <QString>
#include <vtkSmartPointer.h>

class vtkPolyData;

namespace cagex::ui {

vtkSmartPointer<vtkPolyData> read_polydata(const QString& path);

}  // namespace cagex::ui
