#include "mesh_conversion.h"

#include <vtkPolyData.h>

#include "cagex/mesh/mesh_io.h"
#include "cagex/vtk/convert.h"

namespace cagex::ui {

vtkSmartPointer<vtkPolyData> read_polydata(const QString& path) {
  // read_mesh names the file and the reason on every failure (missing file,
  // directory, bad content, no faces); polygon faces pass through unchanged.
  return cagex::vtk::to_polydata(read_mesh(path.toStdString()));
}

}  // namespace cagex::ui
