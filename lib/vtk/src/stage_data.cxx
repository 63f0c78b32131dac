#include "cagex/vtk/stage_data.h"

#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include "cagex/mesh/error.h"
#include "cagex/vtk/convert.h"

namespace cagex::vtk {

Cage cage_from_polydata(vtkPolyData* pd, const std::string& name) {
  const SurfaceMesh m = from_polydata(pd, name);
  if (!m.is_triangle_mesh())
    throw Error(ErrorKind::InvalidCage, name + ": a cage must be a triangle mesh");
  Cage c;
  c.V = m.V;
  c.F = m.triangles();
  return c;
}

namespace {

vtkSmartPointer<vtkDoubleArray> to_array(const char* name, const Eigen::MatrixXd& M) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(static_cast<int>(std::max<Eigen::Index>(1, M.cols())));
  a->SetNumberOfTuples(M.cols() > 0 ? M.rows() : 0);
  for (Eigen::Index i = 0; i < M.rows() && M.cols() > 0; ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) a->SetComponent(i, static_cast<int>(j), M(i, j));
  return a;
}

Eigen::MatrixXd from_array(vtkDataArray* a) {
  if (!a) return Eigen::MatrixXd(0, 0);
  Eigen::MatrixXd M(a->GetNumberOfTuples(), a->GetNumberOfComponents());
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) M(i, j) = a->GetComponent(i, static_cast<int>(j));
  return M;
}

}  // namespace

void attach_coordinates(vtkDataObject* output, const CageCoordinates& c) {
  vtkFieldData* fd = output->GetFieldData();
  for (const char* n : {"cage_phi", "cage_psi", "cage_rest_face_normals", "cage_coordinate_kind", "cage_outside"})
    fd->RemoveArray(n);
  fd->AddArray(to_array("cage_phi", c.phi));
  if (c.psi.cols() > 0) fd->AddArray(to_array("cage_psi", c.psi));
  if (c.rest_face_normals.rows() > 0) fd->AddArray(to_array("cage_rest_face_normals", c.rest_face_normals));
  auto kind = vtkSmartPointer<vtkStringArray>::New();
  kind->SetName("cage_coordinate_kind");
  kind->InsertNextValue(to_string(c.kind));
  fd->AddArray(kind);
  auto outside = vtkSmartPointer<vtkIdTypeArray>::New();
  outside->SetName("cage_outside");
  for (int i : c.outside) outside->InsertNextValue(i);
  fd->AddArray(outside);
}

CageCoordinates coordinates_of(vtkDataObject* data, const std::string& name) {
  vtkFieldData* fd = data ? data->GetFieldData() : nullptr;
  auto* phi = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray("cage_phi")) : nullptr;
  auto* kind = fd ? vtkStringArray::SafeDownCast(fd->GetAbstractArray("cage_coordinate_kind")) : nullptr;
  if (!phi || !kind || kind->GetNumberOfValues() == 0)
    throw Error(ErrorKind::InvalidArgument,
                name + ": carries no cage coordinates (connect it through vtkCageCoordinatesFilter)");
  CageCoordinates c;
  c.kind = coordinate_kind_from_string(kind->GetValue(0));
  c.phi = from_array(phi);
  c.psi = from_array(vtkDataArray::SafeDownCast(fd->GetAbstractArray("cage_psi")));
  if (c.psi.size() == 0) c.psi.resize(c.phi.rows(), 0);
  const Eigen::MatrixXd n = from_array(vtkDataArray::SafeDownCast(fd->GetAbstractArray("cage_rest_face_normals")));
  c.rest_face_normals = n.cols() == 3 ? Eigen::MatrixX3d(n) : Eigen::MatrixX3d(0, 3);
  if (auto* o = vtkIdTypeArray::SafeDownCast(fd->GetAbstractArray("cage_outside")))
    for (vtkIdType i = 0; i < o->GetNumberOfValues(); ++i) c.outside.push_back(static_cast<int>(o->GetValue(i)));
  return c;
}

void AlgorithmProgress::report(const std::string&, double fraction) {
  algorithm_->UpdateProgress(std::min(1.0, std::max(0.0, fraction)));
}

bool AlgorithmProgress::cancelled() const { return algorithm_->GetAbortExecute() != 0; }

}  // namespace cagex::vtk
