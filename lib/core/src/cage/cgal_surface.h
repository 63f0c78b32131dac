// Private to cagex_pipeline (cage_builder.cpp, cage_checks.cpp): the CGAL
// types of the cage code and the conversion of an indexed triangle mesh.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Core>

namespace cagex::cgal_internal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using CgalMesh = CGAL::Surface_mesh<Point>;

// (V, F) as a Surface_mesh. Throws Error(IndexOutOfRange) for a face index
// outside V and Error(InvalidCage) for a face that would make the surface
// non-manifold, naming the face.
CgalMesh to_cgal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace cagex::cgal_internal
