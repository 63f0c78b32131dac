#include "mesh_conversion.h"

#include <QFileInfo>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#ifdef CAGEX_UI_HAVE_READ_MESH
#include "cagex/mesh_io.h"
#else
#include <vtkOBJReader.h>
#include <vtkPLYReader.h>
#include <vtkSTLReader.h>
#include <vtkXMLPolyDataReader.h>
#endif

namespace cagex::ui {

vtkSmartPointer<vtkPolyData> read_polydata(const QString& path) {
  const QFileInfo info(path);
  if (!info.exists()) throw std::runtime_error(path.toStdString() + ": file not found");
  if (!info.isFile()) throw std::runtime_error(path.toStdString() + ": not a file");
  auto poly = vtkSmartPointer<vtkPolyData>::New();
#ifdef CAGEX_UI_HAVE_READ_MESH
  const SurfaceMesh mesh = read_mesh(path.toStdString());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.num_vertices());
  for (int i = 0; i < mesh.num_vertices(); ++i)
    points->SetPoint(i, mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  vtkNew<vtkCellArray> polys;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    polys->InsertNextCell(face.size);
    for (int v : face) polys->InsertCellPoint(v);
  }
  poly->SetPoints(points);
  poly->SetPolys(polys);
#else
  const std::string file = path.toStdString();
  const QString ext = info.suffix().toLower();
  auto run = [&](auto reader) {
    reader->SetFileName(file.c_str());
    reader->Update();
    poly->ShallowCopy(reader->GetOutput());
  };
  if (ext == "obj") run(vtkSmartPointer<vtkOBJReader>::New());
  else if (ext == "ply") run(vtkSmartPointer<vtkPLYReader>::New());
  else if (ext == "stl") run(vtkSmartPointer<vtkSTLReader>::New());
  else if (ext == "vtp") run(vtkSmartPointer<vtkXMLPolyDataReader>::New());
  else throw std::runtime_error(file + ": unknown format '." + ext.toStdString() + "'");
  if (poly->GetNumberOfPoints() == 0) throw std::runtime_error(file + ": no vertices could be read");
#endif
  if (poly->GetNumberOfPolys() == 0)
    throw std::runtime_error(path.toStdString() + ": the mesh has no faces");
  return poly;
}

}  // namespace cagex::ui
