// Meshing the implicit body: sample the field on a grid, flying edges at the
// zero level, windowed-sinc smoothing, quadric decimation to the vertex
// budget, cleaning, largest component, consistent outward orientation.
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vtkCellArray.h>
#include <vtkCleanPolyData.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataConnectivityFilter.h>
#include <vtkPolyDataNormals.h>
#include <vtkQuadricDecimation.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>
#include <vtkWindowedSincPolyDataFilter.h>

#include "cagex/mesh/error.h"
#include "cagex/examples.h"
#include "internal.h"

namespace cagex::examples {

namespace {

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  void add(const Eigen::Vector3d& p, double r) {
    lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(r));
  }
};

Box part_box(const CreatureSpec& spec, const Part& part) {
  const Eigen::Vector3d a = spec.skeleton.joints[part.a].rest + part.offset_a;
  const Eigen::Vector3d b = spec.skeleton.joints[part.b].rest + part.offset_b;
  // Generous for both kinds: the ellipsoid's semi-axes are at most
  // |b - a| / 2 + ra, rb, rc about the midpoint.
  const double r = part.kind == Part::RoundCone
                       ? std::max(part.ra, part.rb)
                       : 0.5 * (b - a).norm() + std::max({part.ra, part.rb, part.rc});
  Box box;
  if (part.kind == Part::RoundCone) {
    box.add(a, r);
    box.add(b, r);
  } else {
    box.add(0.5 * (a + b), r);
  }
  return box;
}

SurfaceMesh to_surface_mesh(vtkPolyData* poly) {
  SurfaceMesh mesh;
  const vtkIdType n = poly->GetNumberOfPoints();
  mesh.V.resize(n, 3);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    poly->GetPoint(i, p);
    mesh.V.row(i) << p[0], p[1], p[2];
  }
  vtkCellArray* polys = poly->GetPolys();
  vtkNew<vtkIdList> ids;
  mesh.reserve_faces(static_cast<std::size_t>(polys->GetNumberOfCells()),
                     static_cast<std::size_t>(3 * polys->GetNumberOfCells()));
  for (polys->InitTraversal(); polys->GetNextCell(ids);) {
    if (ids->GetNumberOfIds() != 3) continue;
    const int a = static_cast<int>(ids->GetId(0)), b = static_cast<int>(ids->GetId(1)),
              c = static_cast<int>(ids->GetId(2));
    if (a == b || b == c || a == c) continue;  // collapsed by cleaning
    mesh.add_face({a, b, c});
  }
  return mesh;
}

// Drops vertices that no face uses, keeping the order of the others.
SurfaceMesh compact(const SurfaceMesh& in) {
  std::vector<int> remap(in.num_vertices(), -1);
  for (int v : in.face_vertices()) remap[v] = 0;
  int next = 0;
  for (int& r : remap)
    if (r == 0) r = next++;
  SurfaceMesh out;
  out.V.resize(next, 3);
  for (int i = 0; i < in.num_vertices(); ++i)
    if (remap[i] >= 0) out.V.row(remap[i]) = in.V.row(i);
  out.reserve_faces(in.num_faces(), in.num_corners());
  std::vector<int> f;
  for (int i = 0; i < in.num_faces(); ++i) {
    f.clear();
    for (int v : in.face(i)) f.push_back(remap[v]);
    out.add_face(f);
  }
  return out;
}

}  // namespace

SurfaceMesh generate_surface(const CreatureSpec& spec) {
  if (spec.parts.empty() || spec.grid_spacing <= 0)
    throw Error(ErrorKind::InvalidArgument, spec.name + ": no parts or non-positive grid spacing");
  Box box;
  std::vector<Box> boxes;
  for (const Part& part : spec.parts) {
    boxes.push_back(part_box(spec, part));
    box.add(boxes.back().lo, 0.0);
    box.add(boxes.back().hi, 0.0);
  }
  const double h = spec.grid_spacing;
  box.lo -= Eigen::Vector3d::Constant(4 * h);
  box.hi += Eigen::Vector3d::Constant(4 * h);
  const Eigen::Vector3i dims = ((box.hi - box.lo) / h).array().ceil().cast<int>() + 1;

  vtkNew<vtkImageData> image;
  image->SetDimensions(dims.x(), dims.y(), dims.z());
  image->SetOrigin(box.lo.x(), box.lo.y(), box.lo.z());
  image->SetSpacing(h, h, h);
  vtkNew<vtkFloatArray> field;
  field->SetName("field");
  field->SetNumberOfTuples(static_cast<vtkIdType>(dims.x()) * dims.y() * dims.z());
  // Each sample is independent, so the parallel loop is deterministic.
  tbb::parallel_for(0, dims.z(), [&](int k) {
    for (int j = 0; j < dims.y(); ++j)
      for (int i = 0; i < dims.x(); ++i) {
        const Eigen::Vector3d p = box.lo + h * Eigen::Vector3d(i, j, k);
        const vtkIdType id = i + static_cast<vtkIdType>(dims.x()) * (j + static_cast<vtkIdType>(dims.y()) * k);
        field->SetValue(id, static_cast<float>(body_field(spec, p)));
      }
  });
  image->GetPointData()->SetScalars(field);

  vtkNew<vtkFlyingEdges3D> mesher;
  mesher->SetInputData(image);
  mesher->SetValue(0, 0.0);
  mesher->ComputeNormalsOff();
  mesher->ComputeGradientsOff();
  mesher->ComputeScalarsOff();

  vtkNew<vtkPolyDataConnectivityFilter> largest;
  largest->SetInputConnection(mesher->GetOutputPort());
  largest->SetExtractionModeToLargestRegion();

  vtkNew<vtkWindowedSincPolyDataFilter> smooth;
  smooth->SetInputConnection(largest->GetOutputPort());
  smooth->SetNumberOfIterations(spec.smoothing_iterations);
  smooth->SetPassBand(0.05);
  smooth->NormalizeCoordinatesOn();
  smooth->FeatureEdgeSmoothingOff();
  smooth->BoundarySmoothingOff();
  smooth->NonManifoldSmoothingOn();
  smooth->Update();

  const vtkIdType dense_points = smooth->GetOutput()->GetNumberOfPoints();
  vtkNew<vtkQuadricDecimation> decimate;
  decimate->SetInputConnection(smooth->GetOutputPort());
  decimate->SetTargetReduction(
      std::clamp(1.0 - static_cast<double>(spec.vertex_budget) / std::max<vtkIdType>(dense_points, 1),
                 0.0, 0.99));
  decimate->VolumePreservationOn();

  // A light second smoothing evens out the decimated triangles.
  vtkNew<vtkWindowedSincPolyDataFilter> relax;
  relax->SetInputConnection(decimate->GetOutputPort());
  relax->SetNumberOfIterations(10);
  relax->SetPassBand(0.1);
  relax->NormalizeCoordinatesOn();
  relax->FeatureEdgeSmoothingOff();
  relax->BoundarySmoothingOff();

  vtkNew<vtkCleanPolyData> clean;
  clean->SetInputConnection(relax->GetOutputPort());
  clean->PointMergingOn();
  clean->SetTolerance(0.0);

  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputConnection(clean->GetOutputPort());
  triangles->PassLinesOff();
  triangles->PassVertsOff();

  vtkNew<vtkPolyDataConnectivityFilter> one;
  one->SetInputConnection(triangles->GetOutputPort());
  one->SetExtractionModeToLargestRegion();

  // Consistent winding, outward (AutoOrient needs a closed manifold surface).
  vtkNew<vtkPolyDataNormals> orient;
  orient->SetInputConnection(one->GetOutputPort());
  orient->ConsistencyOn();
  orient->AutoOrientNormalsOn();
  orient->SplittingOff();
  orient->ComputePointNormalsOff();
  orient->ComputeCellNormalsOff();
  orient->Update();

  SurfaceMesh mesh = compact(to_surface_mesh(orient->GetOutput()));
  if (mesh.num_faces() == 0)
    throw Error(ErrorKind::NumericalFailure, spec.name + ": the mesher produced no faces");
  // Outward: the enclosed signed volume must be positive (the winding is
  // consistent after vtkPolyDataNormals; only its global sign is fixed here).
  double volume = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef t = mesh.face(f);
    volume += mesh.V.row(t[0]).dot(mesh.V.row(t[1]).cross(mesh.V.row(t[2])));
  }
  if (volume < 0) {
    SurfaceMesh flipped;
    flipped.V = mesh.V;
    for (int f = 0; f < mesh.num_faces(); ++f) {
      const FaceRef t = mesh.face(f);
      flipped.add_face({t[0], t[2], t[1]});
    }
    mesh = std::move(flipped);
  }
  return mesh;
}

}  // namespace cagex::examples
