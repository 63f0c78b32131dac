#include "cagex/vtk/convert.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <cmath>

#include "cagex/mesh/error.h"

namespace cagex::vtk {

vtkSmartPointer<vtkPolyData> to_polydata(const SurfaceMesh& mesh) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v) points->SetPoint(v, mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  auto polys = vtkSmartPointer<vtkCellArray>::New();
  polys->AllocateExact(mesh.num_faces(), mesh.num_corners());
  std::vector<vtkIdType> ids;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef r = mesh.face(f);
    ids.assign(r.begin(), r.end());
    polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  pd->SetPoints(points);
  pd->SetPolys(polys);
  return pd;
}

SurfaceMesh from_polydata(vtkPolyData* pd, const std::string& name) {
  if (!pd) throw Error(ErrorKind::InvalidArgument, name + ": no data");
  SurfaceMesh mesh;
  mesh.V = points_of(pd);
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (!mesh.V.row(v).allFinite())
      throw Error(ErrorKind::NonFinite, name + ": point " + std::to_string(v) + " is not finite");
  vtkCellArray* polys = pd->GetPolys();
  vtkCellArray* strips = pd->GetStrips();
  const vtkIdType npolys = polys ? polys->GetNumberOfCells() : 0;
  mesh.reserve_faces(static_cast<std::size_t>(npolys), polys ? polys->GetNumberOfConnectivityIds() : 0);
  std::vector<int> face;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  if (polys) {
    polys->InitTraversal();
    while (polys->GetNextCell(ids)) {
      face.resize(ids->GetNumberOfIds());
      for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) face[k] = static_cast<int>(ids->GetId(k));
      mesh.add_face(face);
    }
  }
  if (strips) {
    strips->InitTraversal();
    while (strips->GetNextCell(ids)) {
      for (vtkIdType k = 0; k + 2 < ids->GetNumberOfIds(); ++k) {
        const int a = static_cast<int>(ids->GetId(k)), b = static_cast<int>(ids->GetId(k + 1)),
                  c = static_cast<int>(ids->GetId(k + 2));
        if (k % 2 == 0) mesh.add_face({a, b, c});
        else mesh.add_face({b, a, c});
      }
    }
  }
  if (mesh.num_faces() == 0) throw Error(ErrorKind::NoFaces, name + ": no polygon faces");
  return mesh;
}

Eigen::MatrixX3d points_of(vtkPointSet* ps) {
  if (!ps || !ps->GetPoints()) return Eigen::MatrixX3d(0, 3);
  const vtkIdType n = ps->GetNumberOfPoints();
  Eigen::MatrixX3d V(n, 3);
  double p[3];
  for (vtkIdType i = 0; i < n; ++i) {
    ps->GetPoint(i, p);
    V.row(i) << p[0], p[1], p[2];
  }
  return V;
}

void set_points(vtkPointSet* output, const Eigen::MatrixX3d& V) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(V.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) points->SetPoint(i, V(i, 0), V(i, 1), V(i, 2));
  output->SetPoints(points);
}

namespace {

void set_field_string(vtkFieldData* fd, const std::string& name, const std::string& value) {
  auto s = vtkSmartPointer<vtkStringArray>::New();
  s->SetName(name.c_str());
  s->InsertNextValue(value);
  fd->RemoveArray(name.c_str());
  fd->AddArray(s);
}

std::string field_string(vtkFieldData* fd, const std::string& name) {
  auto* s = vtkStringArray::SafeDownCast(fd ? fd->GetAbstractArray(name.c_str()) : nullptr);
  return s && s->GetNumberOfValues() > 0 ? s->GetValue(0) : std::string();
}

}  // namespace

void attach_map(vtkPolyData* output, const QualityMap& map) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(map.name.c_str());
  a->SetNumberOfValues(map.values.size());
  for (Eigen::Index i = 0; i < map.values.size(); ++i) a->SetValue(i, map.values[i]);
  if (map.association == Association::Vertex) output->GetPointData()->AddArray(a);
  else output->GetCellData()->AddArray(a);
  vtkFieldData* fd = output->GetFieldData();
  auto range = vtkSmartPointer<vtkDoubleArray>::New();
  range->SetName((map.name + "_range").c_str());
  range->InsertNextValue(map.range.min);
  range->InsertNextValue(map.range.max);
  fd->RemoveArray(range->GetName());
  fd->AddArray(range);
  set_field_string(fd, map.name + "_colormap", map.colormap);
  set_field_string(fd, map.name + "_title", map.title);
}

bool map_metadata(vtkDataObject* data, const std::string& name, ScalarRange* range,
                  std::string* colormap, std::string* title) {
  auto* ds = vtkDataSet::SafeDownCast(data);
  if (!ds || (!ds->GetPointData()->GetArray(name.c_str()) && !ds->GetCellData()->GetArray(name.c_str())))
    return false;
  vtkFieldData* fd = data->GetFieldData();
  auto* r = vtkDoubleArray::SafeDownCast(fd->GetAbstractArray((name + "_range").c_str()));
  if (range) {
    if (r && r->GetNumberOfValues() == 2) *range = {r->GetValue(0), r->GetValue(1)};
    else {
      vtkDataArray* a = ds->GetPointData()->GetArray(name.c_str());
      if (!a) a = ds->GetCellData()->GetArray(name.c_str());
      double ab[2];
      a->GetRange(ab);
      *range = {ab[0], ab[1] > ab[0] ? ab[1] : ab[0] + 1.0};
    }
  }
  if (colormap) {
    *colormap = field_string(fd, name + "_colormap");
    if (colormap->empty()) *colormap = "viridis";
  }
  if (title) {
    *title = field_string(fd, name + "_title");
    if (title->empty()) *title = name;
  }
  return true;
}

void add_warning(vtkDataObject* output, const std::string& message) {
  vtkFieldData* fd = output->GetFieldData();
  auto* w = vtkStringArray::SafeDownCast(fd->GetAbstractArray("warnings"));
  if (!w) {
    auto n = vtkSmartPointer<vtkStringArray>::New();
    n->SetName("warnings");
    fd->AddArray(n);
    w = n;
  }
  w->InsertNextValue(message);
}

void shallow_copy_without_warnings(vtkDataObject* output, vtkDataObject* input) {
  output->ShallowCopy(input);
  // ShallowCopy gives output its own vtkFieldData sharing input's arrays:
  // removing the array here leaves input's untouched.
  if (output->GetFieldData()) output->GetFieldData()->RemoveArray("warnings");
}

std::vector<std::string> warnings_of(vtkDataObject* data) {
  std::vector<std::string> out;
  auto* w = vtkStringArray::SafeDownCast(data ? data->GetFieldData()->GetAbstractArray("warnings") : nullptr);
  if (w)
    for (vtkIdType i = 0; i < w->GetNumberOfValues(); ++i) out.push_back(w->GetValue(i));
  return out;
}

void set_field_scalar(vtkDataObject* output, const std::string& name, double value) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name.c_str());
  a->InsertNextValue(value);
  output->GetFieldData()->RemoveArray(name.c_str());
  output->GetFieldData()->AddArray(a);
}

double field_scalar(vtkDataObject* data, const std::string& name, double fallback) {
  auto* a = data ? vtkDataArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name.c_str())) : nullptr;
  return a && a->GetNumberOfTuples() > 0 ? a->GetComponent(0, 0) : fallback;
}

}  // namespace cagex::vtk
