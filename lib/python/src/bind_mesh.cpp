// cagex.Mesh (SurfaceMesh: positions as a numpy view, polygon faces), the
// file formats, validation and the source pair check.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bindings.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "convert.h"

namespace cagex::python {

using namespace pybind11::literals;

py::array int_view(const int* data, std::size_t n, py::handle owner) {
  py::array_t<int> a({static_cast<py::ssize_t>(n)}, {static_cast<py::ssize_t>(sizeof(int))}, data, owner);
  a.attr("setflags")("write"_a = false);
  return std::move(a);
}

namespace {

void add_checked_face(SurfaceMesh& mesh, int f, const std::vector<int>& face) {
  const int n = mesh.num_vertices();
  if (face.size() < 3)
    throw Error(ErrorKind::DegenerateFace, "Mesh: face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                                               " vertices (at least 3 needed)");
  for (int i : face)
    if (i < 0 || i >= n)
      throw Error(ErrorKind::IndexOutOfRange, "Mesh: face " + std::to_string(f) + " refers to vertex " +
                                                  std::to_string(i) + ", but the mesh has " + std::to_string(n) +
                                                  " vertices");
  mesh.add_face(face);
}

SurfaceMesh make_mesh(const Eigen::MatrixX3d& V, const py::object& faces, const py::object& face_vertices,
                      const py::object& face_sizes) {
  SurfaceMesh mesh;
  mesh.V = V;
  if (!faces.is_none()) {
    if (!face_vertices.is_none() || !face_sizes.is_none())
      throw Error(ErrorKind::InvalidArgument, "Mesh: give faces, or face_vertices with face_sizes, not both");
    int f = 0;
    for (py::handle face : faces) add_checked_face(mesh, f++, py::cast<std::vector<int>>(face));
    return mesh;
  }
  if (face_vertices.is_none() != face_sizes.is_none())
    throw Error(ErrorKind::InvalidArgument, "Mesh: face_vertices and face_sizes go together");
  if (face_vertices.is_none()) return mesh;
  const auto corners = py::cast<std::vector<int>>(face_vertices);
  const auto sizes = py::cast<std::vector<int>>(face_sizes);
  std::size_t start = 0;
  std::vector<int> face;
  for (std::size_t f = 0; f < sizes.size(); ++f) {
    if (sizes[f] < 0 || start + static_cast<std::size_t>(sizes[f]) > corners.size())
      throw Error(ErrorKind::InvalidArgument, "Mesh: face_sizes add up to more than the " +
                                                  std::to_string(corners.size()) + " face_vertices");
    face.assign(corners.begin() + static_cast<std::ptrdiff_t>(start),
                corners.begin() + static_cast<std::ptrdiff_t>(start + sizes[f]));
    add_checked_face(mesh, static_cast<int>(f), face);
    start += sizes[f];
  }
  if (start != corners.size())
    throw Error(ErrorKind::InvalidArgument, "Mesh: face_sizes add up to " + std::to_string(start) + ", but there are " +
                                                std::to_string(corners.size()) + " face_vertices");
  return mesh;
}

py::list face_list(const SurfaceMesh& mesh) {
  py::list out;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    out.append(py::cast(std::vector<int>(face.begin(), face.end())));
  }
  return out;
}

}  // namespace

void bind_mesh(py::module_& m) {
  py::class_<SurfaceMesh>(m, "Mesh", R"doc(
A surface mesh: double positions and polygon faces of any size (triangles,
quads, mixed), several components, open boundaries allowed. Faces are kept
as given: a quad mesh stays a quad mesh.

Mesh(V, faces)                        faces: (F, k) int array or a list of index lists
Mesh(V, face_vertices=..., face_sizes=...)   concatenated corners and the size of each face

V  (N, 3) float64 vertex positions, in model units (a view, no copy: writing
   into mesh.V changes the mesh; assigning needs the same N).
)doc")
      .def(py::init(&make_mesh), "V"_a, "faces"_a = py::none(), py::kw_only(), "face_vertices"_a = py::none(),
           "face_sizes"_a = py::none())
      .def_property(
          "V", [](SurfaceMesh& mesh) -> Eigen::MatrixX3d& { return mesh.V; },
          [](SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
            if (V.rows() != mesh.V.rows())
              throw Error(ErrorKind::Mismatch, "Mesh.V: " + std::to_string(V.rows()) + " rows for a mesh of " +
                                                   std::to_string(mesh.V.rows()) + " vertices");
            mesh.V = V;
          },
          py::return_value_policy::reference_internal, "(N, 3) float64 vertex positions (a view, no copy)")
      .def_property_readonly("num_vertices", &SurfaceMesh::num_vertices)
      .def_property_readonly("num_faces", &SurfaceMesh::num_faces)
      .def_property_readonly("num_corners", &SurfaceMesh::num_corners)
      .def_property_readonly("faces", &face_list, "The faces as a list of vertex-index lists (a copy)")
      .def_property_readonly(
          "face_vertices",
          [](py::object self) {
            const auto& mesh = self.cast<const SurfaceMesh&>();
            return int_view(mesh.face_vertices().data(), mesh.face_vertices().size(), self);
          },
          "(corners,) int32, every face's vertex indices one after the other (a read-only view)")
      .def_property_readonly(
          "face_starts",
          [](py::object self) {
            const auto& mesh = self.cast<const SurfaceMesh&>();
            return int_view(mesh.face_starts().data(), mesh.face_starts().size(), self);
          },
          "(F + 1,) int32 offsets of each face in face_vertices (a read-only view)")
      .def("face_size", &SurfaceMesh::face_size, "f"_a)
      .def("is_triangle_mesh", &SurfaceMesh::is_triangle_mesh)
      .def("is_quad_mesh", &SurfaceMesh::is_quad_mesh)
      .def("triangles", &SurfaceMesh::triangles,
           "(F, 3) int32 triangles; raises InvalidArgument when a face is not a triangle (see triangulate)")
      .def("same_faces", &SurfaceMesh::same_faces, "other"_a, "Same face list as other (positions aside)")
      .def("copy", [](const SurfaceMesh& mesh) { return SurfaceMesh(mesh); })
      .def("__copy__", [](const SurfaceMesh& mesh) { return SurfaceMesh(mesh); })
      .def("__deepcopy__", [](const SurfaceMesh& mesh, py::dict) { return SurfaceMesh(mesh); }, "memo"_a)
      .def("__repr__", [](const SurfaceMesh& mesh) {
        return "<cagex.Mesh: " + std::to_string(mesh.num_vertices()) + " vertices, " +
               std::to_string(mesh.num_faces()) + " faces>";
      });

  m.def("read_mesh", &read_mesh, "path"_a, R"doc(
Reads a mesh by its extension (.obj .off .ply .stl .om .vtp, any case).
Raises a cagex.Error subclass naming the file, the line or element and the
reason (FileNotFound, ParseError, IndexOutOfRange, NonFinite, ...).)doc");
  m.def(
      "write_mesh",
      [](const std::filesystem::path& path, const SurfaceMesh& mesh, bool binary) {
        WriteOptions options;
        options.binary = binary;
        write_mesh(path, mesh, options);
      },
      "path"_a, "mesh"_a, "binary"_a = false, R"doc(
Writes a mesh by its extension (.obj .off .ply .stl .om), atomically.
ASCII coordinates with 17 digits (exact round trip); binary: PLY and STL
little-endian. Raises IoError when the file cannot be written.)doc");
  m.def(
      "validate", [](const SurfaceMesh& mesh) { return to_python(nlohmann::json(validate(mesh))); }, "mesh"_a,
      R"doc(
The validation report of `cagex info` as a dict: num_vertices, num_faces,
num_edges, face_sizes, num_components, boundary edges and loops, euler_
characteristic, closed, consistently_oriented, genus, non-manifold edges and
vertices, degenerate, duplicate and non-finite vertices (counts and the first
few indices), bbox_min, bbox_max, bbox_diagonal (model units).)doc");
  m.def(
      "validation_text", [](const SurfaceMesh& mesh) { return to_text(validate(mesh)); }, "mesh"_a,
      "The validation report as the lines `cagex info` prints");
  m.def("check_isomorphic", &check_isomorphic, "s0"_a, "name0"_a, "s1"_a, "name1"_a, R"doc(
Raises Mismatch unless s0 and s1 are one mesh in two poses (same vertex
count and face list), saying where they first differ.)doc");
  m.def("mesh_edges", &mesh_edges, "mesh"_a, "with_polygon_diagonals"_a = false,
        "(E, 2) int32 undirected edges (a < b, sorted); optionally one diagonal per quad and fan diagonals");
  m.def(
      "triangulate", [](const SurfaceMesh& mesh) {
        std::vector<int> face_of_triangle;
        Eigen::MatrixX3i F = triangulate(mesh, &face_of_triangle);
        return py::make_tuple(F, py::cast(face_of_triangle));
      },
      "mesh"_a, "Fan triangulation: ((T, 3) int32 triangles, list of the face each came from)");
  m.def("bounding_box_diagonal", &bounding_box_diagonal, "V"_a,
        "Length of the axis-aligned bounding box diagonal of V (N, 3), model units");
}

}  // namespace cagex::python
