// OpenMesh's own binary format (.om), read and written through OpenMesh
// (users of OpenMesh-based tools have their meshes in it). OpenMesh holds
// polygon meshes as half-edge structures, so a face OpenMesh cannot add (a
// non-manifold or repeated-vertex face) is refused with its index instead of
// being dropped, and positions are doubles both ways (exact round trip).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <cstdint>
#include <cstring>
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

// The reader is our own, not OpenMesh's: OpenMesh 9.0's reader trusts the
// file (an assert on a chunk's dimension aborts the process, halfedge and
// vertex indices are used unchecked), so a corrupted .om crashed the program.
// This one follows the same format (OMFormat.hh: a 16-byte header, then
// chunks until the sentinel) and checks every count, size and index against
// the file before using it. It reads what a mesh needs: the vertex
// positions and the faces (version < 2.0: vertex indices per face; 2.0 and
// later: the halfedge topology, each face walked from its halfedge), and
// skips normals, colours, status, texture coordinates and custom
// properties by their declared sizes.
namespace {

class OmScanner {
 public:
  OmScanner(const std::string& name, const std::string& data) : name_(name), data_(data) {}

  size_t remaining() const { return data_.size() - pos_; }
  size_t position() const { return pos_; }
  bool at_end() const { return pos_ >= data_.size(); }

  [[noreturn]] void truncated(const std::string& what) const {
    fail(ErrorKind::Truncated, name_,
         "the file ends inside " + what + " (at byte " + std::to_string(pos_) + " of " +
             std::to_string(data_.size()) + ")");
  }
  [[noreturn]] void bad(const std::string& what) const {
    fail(ErrorKind::ParseError, name_, what + " (at byte " + std::to_string(pos_) + ")");
  }

  void need(size_t bytes, const std::string& what) const {
    if (bytes > remaining()) truncated(what);
  }
  void skip(size_t bytes, const std::string& what) {
    need(bytes, what);
    pos_ += bytes;
  }
  uint64_t unsigned_int(size_t bytes, const std::string& what) {
    need(bytes, what);
    uint64_t v = 0;
    for (size_t i = 0; i < bytes; ++i)
      v |= uint64_t(static_cast<unsigned char>(data_[pos_ + i])) << (8 * i);
    pos_ += bytes;
    return v;
  }
  // A signed integer of 1, 2, 4 or 8 bytes (little-endian, two's complement).
  int64_t signed_int(size_t bytes, const std::string& what) {
    const uint64_t u = unsigned_int(bytes, what);
    if (bytes == 8) return static_cast<int64_t>(u);
    const uint64_t sign = uint64_t(1) << (8 * bytes - 1);
    return static_cast<int64_t>(u ^ sign) - static_cast<int64_t>(sign);
  }
  double real(bool is_double, const std::string& what) {
    const uint64_t u = unsigned_int(is_double ? 8 : 4, what);
    if (is_double) {
      double d;
      std::memcpy(&d, &u, sizeof d);
      return d;
    }
    const uint32_t u32 = static_cast<uint32_t>(u);
    float f;
    std::memcpy(&f, &u32, sizeof f);
    return f;
  }
  std::string text(size_t bytes, const std::string& what) {
    need(bytes, what);
    std::string s = data_.substr(pos_, bytes);
    pos_ += bytes;
    return s;
  }

 private:
  const std::string& name_;
  const std::string& data_;
  size_t pos_ = 0;
};

// The 16 bits before each chunk (OMFormat::Chunk::Header, as GCC lays out
// its bit fields and OpenMesh stores them, little-endian).
struct OmChunk {
  bool named;
  unsigned entity;   // 0 vertex, 1 mesh, 2 face, 4 edge, 6 halfedge, 7 sentinel
  unsigned type;     // 0 pos, 1 normal, 2 texcoord, 3 status, 4 color, 6 custom, 7 topology
  bool is_float;
  unsigned dim;      // number of components, 1..8
  unsigned bits;     // size code: integers 1,2,4,8 bytes; floats 4,8,16 bytes
  size_t scalar_bytes() const { return is_float ? (size_t(4) << bits) : (size_t(1) << bits); }
};

OmChunk decode_chunk(uint64_t v) {
  OmChunk c;
  c.named = (v >> 1) & 1;
  c.entity = (v >> 2) & 7;
  c.type = (v >> 5) & 15;
  c.is_float = (v >> 10) & 1;
  c.dim = unsigned((v >> 11) & 7) + 1;
  c.bits = (v >> 14) & 3;
  return c;
}

const char* entity_name(unsigned entity) {
  switch (entity) {
    case 0: return "vertex";
    case 1: return "mesh";
    case 2: return "face";
    case 4: return "edge";
    case 6: return "halfedge";
    default: return "unknown";
  }
}

// a * b, refused when it cannot be the size of something in this file.
size_t checked_size(OmScanner& in, uint64_t count, size_t each, const std::string& what) {
  if (each != 0 && count > in.remaining() / each) in.truncated(what);
  return size_t(count) * each;
}

}  // namespace

SurfaceMesh read_om(const std::string& name, const std::string& data) {
  OmScanner in(name, data);
  if (data.size() < 16 || data[0] != 'O' || data[1] != 'M')
    fail(ErrorKind::ParseError, name, "not an .om file (it does not start with 'OM' and a 16-byte header)");
  in.skip(2, "the header");
  const char kind = static_cast<char>(in.unsigned_int(1, "the header"));
  if (kind != 'T' && kind != 'Q' && kind != 'P')
    in.bad("unknown .om mesh type " + quote(std::string(1, kind)) + " (expected T, Q or P)");
  const unsigned version = static_cast<unsigned>(in.unsigned_int(1, "the header"));
  const unsigned major = (version >> 5) & 7, minor = version & 31;
  if (major > 2 || (major == 2 && minor > 2))
    in.bad(".om version " + std::to_string(major) + "." + std::to_string(minor) +
           " is newer than the 2.2 this program reads");
  const uint64_t nv = in.unsigned_int(4, "the header");
  const uint64_t nf = in.unsigned_int(4, "the header");
  const uint64_t ne = in.unsigned_int(4, "the header");
  // Every vertex needs at least 12 bytes of position, every face and edge
  // at least one byte of topology: larger counts cannot be in this file.
  if (nv > data.size() / 12 || nf > data.size() || ne > data.size() || nv > uint64_t(INT32_MAX))
    fail(ErrorKind::TooLarge, name,
         "the header declares " + std::to_string(nv) + " vertices, " + std::to_string(nf) +
             " faces and " + std::to_string(ne) + " edges, more than a file of " +
             std::to_string(data.size()) + " bytes can hold");
  const bool halfedge_topology = major >= 2;

  std::vector<double> xyz;
  bool have_positions = false;
  std::vector<std::vector<int>> vertex_faces;     // version < 2.0
  std::vector<int64_t> face_halfedge;             // version >= 2.0: one halfedge per face
  std::vector<int64_t> he_next, he_to, he_face;   // 2 * ne halfedges
  bool have_faces = false;

  while (true) {
    if (in.at_end()) break;  // OpenMesh accepts a file that ends without the sentinel
    const OmChunk c = decode_chunk(in.unsigned_int(2, "a chunk header"));
    const std::string where = std::string(entity_name(c.entity)) + " chunk at byte " +
                              std::to_string(in.position() - 2);
    if (c.named) {
      const size_t length = static_cast<size_t>(in.unsigned_int(1, "a property name"));
      in.skip(length, "a property name");
    }
    if (c.entity == 7) break;  // sentinel
    uint64_t count = 0;
    switch (c.entity) {
      case 0: count = nv; break;
      case 1: count = 1; break;
      case 2: count = nf; break;
      case 4: count = ne; break;
      case 6: count = 2 * ne; break;
      default:
        in.bad("unknown chunk entity " + std::to_string(c.entity) + " in the " + where);
    }
    if (c.type == 6) {  // custom property: [type name,] a 32-bit block size, the block
      if (version > ((2u << 5) | 1u)) {
        const size_t length = static_cast<size_t>(in.unsigned_int(1, "a property type"));
        in.skip(length, "a property type");
      }
      const uint64_t block = in.unsigned_int(4, "a property block size");
      in.skip(checked_size(in, block, 1, "the " + where), "the " + where);
      continue;
    }
    if (c.type == 7) {  // topology
      // Indices of the size the bits field names; OpenMesh's writer may set
      // the float flag here, and its reader ignores it: so do we.
      const size_t ib = size_t(1) << c.bits;
      auto index = [&](const char* what) { return in.signed_int(ib, what); };
      if (c.entity == 0) {  // vertex -> outgoing halfedge: not needed
        in.skip(checked_size(in, nv, ib, "the " + where), "the " + where);
      } else if (c.entity == 2 && !halfedge_topology) {
        vertex_faces.assign(size_t(nf), {});
        const size_t fixed = kind == 'T' ? 3 : kind == 'Q' ? 4 : 0;
        for (uint64_t f = 0; f < nf; ++f) {
          const size_t n = fixed ? fixed : size_t(in.unsigned_int(2, "a face's vertex count"));
          checked_size(in, n, ib, "face " + std::to_string(f));
          auto& face = vertex_faces[size_t(f)];
          face.reserve(n);
          for (size_t j = 0; j < n; ++j) {
            const int64_t v = index("a face's vertex index");
            if (v < 0 || uint64_t(v) >= nv)
              fail(ErrorKind::IndexOutOfRange, name,
                   "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                       " of " + std::to_string(nv));
            face.push_back(int(v));
          }
        }
        have_faces = true;
      } else if (c.entity == 2) {
        checked_size(in, nf, ib, "the " + where);
        face_halfedge.resize(size_t(nf));
        for (auto& h : face_halfedge) h = index("a face's halfedge");
        have_faces = true;
      } else if (c.entity == 6) {
        checked_size(in, 2 * ne, 3 * ib, "the " + where);
        he_next.resize(size_t(2 * ne));
        he_to.resize(size_t(2 * ne));
        he_face.resize(size_t(2 * ne));
        for (size_t h = 0; h < he_next.size(); ++h) {
          he_next[h] = index("a halfedge");
          he_to[h] = index("a halfedge");
          he_face[h] = index("a halfedge");
        }
      } else {
        in.skip(checked_size(in, count, c.dim * c.scalar_bytes(), "the " + where), "the " + where);
      }
      continue;
    }
    if (c.entity == 0 && c.type == 0) {  // positions
      if (!c.is_float || c.dim != 3 || c.bits > 1)
        in.bad("the vertex positions are " + std::to_string(c.dim) + "-dimensional " +
               (c.is_float ? std::to_string(c.scalar_bytes() * 8) + "-bit floats"
                           : std::string("integers")) +
               "; this program reads 3-dimensional 32- or 64-bit floats");
      checked_size(in, nv, 3 * c.scalar_bytes(), "the vertex positions");
      xyz.resize(size_t(3 * nv));
      for (double& x : xyz) x = in.real(c.bits == 1, "the vertex positions");
      have_positions = true;
      continue;
    }
    // Normals, texture coordinates, colours, status: skipped by their size.
    in.skip(checked_size(in, count, c.dim * c.scalar_bytes(), "the " + where), "the " + where);
  }

  if (!have_positions && nv > 0)
    fail(ErrorKind::ParseError, name, "the file declares " + std::to_string(nv) +
                                          " vertices but has no vertex positions");
  if (!have_faces && nf > 0)
    fail(ErrorKind::ParseError, name, "the file declares " + std::to_string(nf) +
                                          " faces but has no face topology");
  SurfaceMesh mesh;
  set_positions(mesh, xyz);
  if (!halfedge_topology) {
    for (const auto& face : vertex_faces) mesh.add_face(face);
    return mesh;
  }
  if (nf > 0 && he_next.empty())
    fail(ErrorKind::ParseError, name, "the file has faces but no halfedge topology");
  const int64_t nh = static_cast<int64_t>(he_next.size());
  std::vector<int> corners;
  for (uint64_t f = 0; f < nf; ++f) {
    const std::string face = "face " + std::to_string(f);
    const int64_t h0 = face_halfedge[size_t(f)];
    if (h0 < 0 || h0 >= nh)
      fail(ErrorKind::IndexOutOfRange, name,
           face + " refers to halfedge " + std::to_string(h0) + " of " + std::to_string(nh));
    // OpenMesh's face-vertex order: the target vertex of each halfedge of the
    // loop, starting at the face's own halfedge.
    corners.clear();
    int64_t h = h0;
    do {
      if (he_face[size_t(h)] != int64_t(f))
        fail(ErrorKind::ParseError, name,
             face + ": halfedge " + std::to_string(h) + " of its loop belongs to face " +
                 std::to_string(he_face[size_t(h)]));
      const int64_t v = he_to[size_t(h)];
      if (v < 0 || uint64_t(v) >= nv)
        fail(ErrorKind::IndexOutOfRange, name,
             face + ": halfedge " + std::to_string(h) + " points to vertex " + std::to_string(v) +
                 " of " + std::to_string(nv));
      corners.push_back(int(v));
      if (int64_t(corners.size()) > nh)
        fail(ErrorKind::ParseError, name, face + ": its halfedge loop does not close");
      h = he_next[size_t(h)];
      if (h < 0 || h >= nh)
        fail(ErrorKind::IndexOutOfRange, name,
             face + ": a halfedge's next is " + std::to_string(h) + " of " + std::to_string(nh));
    } while (h != h0);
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
