// OpenMesh's own binary format (.om), read and written through OpenMesh
// (users of OpenMesh-based tools have their meshes in it). OpenMesh holds
// polygon meshes as half-edge structures, so a face OpenMesh cannot add (a
// non-manifold or repeated-vertex face) is refused with its index instead of
// being dropped, and positions are doubles both ways (exact round trip).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <mutex>
#include <sstream>

#include "cagex/mesh/format_support.h"

namespace cagex::io {
namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh reports failures on its own error stream: silence it while we
// read or write (the error we throw says what went wrong); one at a time.
class QuietOpenMesh {
 public:
  QuietOpenMesh() : lock_(mutex()) {
    omerr().disable();
    omout().disable();
    omlog().disable();
  }
  ~QuietOpenMesh() {
    omerr().enable();
    omout().enable();
    omlog().enable();
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
};

}  // namespace

SurfaceMesh read_om(const std::string& name, const std::string& data) {
  OmMesh om;
  {
    QuietOpenMesh quiet;
    std::istringstream in(data);
    OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
    if (!OpenMesh::IO::read_mesh(om, in, ".om", opt))
      fail(ErrorKind::ParseError, name, "OpenMesh could not read it as an .om file");
  }
  SurfaceMesh mesh;
  std::vector<double> xyz;
  xyz.reserve(3 * om.n_vertices());
  for (const auto v : om.vertices()) {
    const OpenMesh::Vec3d& p = om.point(v);
    xyz.insert(xyz.end(), {p[0], p[1], p[2]});
  }
  set_positions(mesh, xyz);
  std::vector<int> corners;
  for (const auto f : om.faces()) {
    corners.clear();
    for (const auto v : om.fv_range(f)) corners.push_back(v.idx());
    mesh.add_face(corners);
  }
  return mesh;
}

void write_om(std::string& out, const SurfaceMesh& mesh, const std::string& name) {
  OmMesh om;
  std::vector<OmMesh::VertexHandle> vs;
  vs.reserve(mesh.num_vertices());
  for (int v = 0; v < mesh.num_vertices(); ++v)
    vs.push_back(om.add_vertex(OpenMesh::Vec3d(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2))));
  QuietOpenMesh quiet;
  std::vector<OmMesh::VertexHandle> face;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef r = mesh.face(f);
    face.assign(r.size, OmMesh::VertexHandle());
    for (int i = 0; i < r.size; ++i) face[i] = vs[r[i]];
    if (!om.add_face(face).is_valid())
      fail(ErrorKind::InvalidArgument, name,
           "face " + std::to_string(f) +
               " is non-manifold or repeats a vertex: OpenMesh's .om cannot hold it "
               "(write .obj, .off or .ply instead)");
  }
  std::ostringstream os;
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
  if (!OpenMesh::IO::write_mesh(om, os, ".om", opt))
    fail(ErrorKind::IoError, name, "OpenMesh could not write it");
  out = os.str();
}

}  // namespace cagex::io
