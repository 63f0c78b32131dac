// The .om reader (our own, since OpenMesh's asserts on corrupted files):
// the same mesh as OpenMesh's reader on every valid file OpenMesh writes,
// version 1 files with per-face vertex indices, and one cagex::Error (never
// a crash) for every truncation and for random corruptions, including the
// fuzzer's crash input (a position chunk that declares 1 dimension).
#include <gtest/gtest.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <fstream>
#include <random>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "test_meshes.h"
#include "test_support.h"

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// What OpenMesh's own reader makes of a (valid) file, as a SurfaceMesh.
cagex::SurfaceMesh read_with_openmesh(const std::filesystem::path& p) {
  OmMesh om;
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
  EXPECT_TRUE(OpenMesh::IO::read_mesh(om, p.string(), opt)) << p;
  cagex::SurfaceMesh m;
  m.V.resize(om.n_vertices(), 3);
  for (const auto v : om.vertices())
    for (int k = 0; k < 3; ++k) m.V(v.idx(), k) = om.point(v)[k];
  std::vector<int> corners;
  for (const auto f : om.faces()) {
    corners.clear();
    for (const auto v : om.fv_range(f)) corners.push_back(v.idx());
    m.add_face(corners);
  }
  return m;
}

void expect_same(const cagex::SurfaceMesh& a, const cagex::SurfaceMesh& b) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_TRUE(a.V == b.V);
  EXPECT_TRUE(a.same_faces(b));
}

cagex::SurfaceMesh pyramid() {
  cagex::SurfaceMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1.0 / 3.0;
  m.add_face({0, 3, 2, 1});
  m.add_face({0, 1, 4});
  m.add_face({1, 2, 4});
  m.add_face({2, 3, 4});
  m.add_face({3, 0, 4});
  return m;
}

// The kind of error a corrupted file may give: any cagex::Error is fine;
// the test is that nothing else escapes and nothing aborts.
bool read_gives_error_or_mesh(const std::filesystem::path& p) {
  try {
    (void)cagex::read_mesh(p);
    return true;
  } catch (const cagex::Error& e) {
    EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    return false;
  }
}

TEST(OmReader, SameMeshAsOpenMeshOnValidFiles) {
  cagex::test::TempDir dir("omreader");
  const std::vector<std::pair<std::string, cagex::SurfaceMesh>> meshes = {
      {"pyramid", pyramid()},
      {"sphere", cagex::test::icosphere(3)},
      {"torus", cagex::test::quad_torus(12, 8)},
  };
  for (const auto& [name, m] : meshes) {
    const auto path = dir / (name + ".om");
    cagex::write_mesh(path, m);
    const cagex::SurfaceMesh ours = cagex::read_mesh(path);
    SCOPED_TRACE(name);
    expect_same(ours, read_with_openmesh(path));
    expect_same(ours, m);
  }
}

TEST(OmReader, SameMeshAsOpenMeshOnSharedMeshes) {
  CAGEX_REQUIRE_SHARED(horse, "sumner/horse/horse-01.obj");
  cagex::test::TempDir dir("omreader");
  const cagex::SurfaceMesh m = cagex::read_mesh(horse);
  cagex::write_mesh(dir / "horse.om", m);
  const cagex::SurfaceMesh ours = cagex::read_mesh(dir / "horse.om");
  expect_same(ours, read_with_openmesh(dir / "horse.om"));
  expect_same(ours, m);
}

// Version 1.0 (OpenMesh before 2.0): faces as vertex indices, a 16-bit
// valence per face for polygon meshes. Built by hand, byte by byte.
std::string version1_file(char kind) {
  std::string s = {'O', 'M', kind, char((1 << 5) | 0)};
  auto u = [&s](uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) s.push_back(char((v >> (8 * i)) & 0xff));
  };
  const bool poly = kind == 'P';
  u(4, 4);            // vertices
  u(poly ? 2 : 2, 4); // faces
  u(0, 4);            // edges
  // positions: vertex entity, pos type, signed, float, dim 3, 64 bits
  u((1u << 9) | (1u << 10) | (2u << 11) | (1u << 14), 2);
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5}};
  for (const auto& q : p)
    for (double x : q) {
      uint64_t b;
      std::memcpy(&b, &x, 8);
      u(b, 8);
    }
  // face topology, 32-bit indices
  u((2u << 2) | (7u << 5) | (2u << 14), 2);
  if (poly) {
    u(3, 2), u(0, 4), u(1, 4), u(2, 4);
    u(3, 2), u(0, 4), u(2, 4), u(3, 4);
  } else {
    u(0, 4), u(1, 4), u(2, 4);
    u(0, 4), u(2, 4), u(3, 4);
  }
  u(7u << 2, 2);  // sentinel
  return s;
}

TEST(OmReader, ReadsVersion1FacesByVertexIndex) {
  cagex::test::TempDir dir("omreader");
  for (char kind : {'T', 'P'}) {
    const auto path = dir / (std::string("v1_") + kind + ".om");
    spit(path, version1_file(kind));
    const cagex::SurfaceMesh ours = cagex::read_mesh(path);
    ASSERT_EQ(ours.num_vertices(), 4);
    ASSERT_EQ(ours.num_faces(), 2);
    EXPECT_EQ(ours.face(1)[2], 3);
    EXPECT_EQ(ours.V(3, 2), 0.5);
    expect_same(ours, read_with_openmesh(path));
  }
}

TEST(OmReader, OneDimensionalPositionsAreAnErrorNotAnAbort) {
  // The fuzzer's crash: the position chunk's dimension field changed. OpenMesh
  // 9.0 asserts (and aborts the program) on it.
  cagex::test::TempDir dir("omreader");
  cagex::write_mesh(dir / "ok.om", pyramid());
  std::string bytes = slurp(dir / "ok.om");
  ASSERT_EQ(bytes.substr(0, 2), "OM");
  // The first chunk after the 16-byte header is the vertex positions.
  uint16_t chunk = uint16_t(uint8_t(bytes[16]) | (uint8_t(bytes[17]) << 8));
  ASSERT_EQ((chunk >> 2) & 7, 0);  // vertex
  ASSERT_EQ((chunk >> 5) & 15, 0); // positions
  chunk = uint16_t(chunk & ~(7u << 11));  // dim 1
  bytes[16] = char(chunk & 0xff);
  bytes[17] = char(chunk >> 8);
  spit(dir / "dim1.om", bytes);
  try {
    (void)cagex::read_mesh(dir / "dim1.om");
    ADD_FAILURE() << "1-dimensional positions were read";
  } catch (const cagex::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("dim1.om"), std::string::npos) << what;
    EXPECT_NE(what.find("1-dimensional"), std::string::npos) << what;
  }
}

TEST(OmReader, EveryTruncationIsOneError) {
  cagex::test::TempDir dir("omreader");
  cagex::write_mesh(dir / "ok.om", pyramid());
  const std::string bytes = slurp(dir / "ok.om");
  int errors = 0;
  for (size_t n = 1; n < bytes.size(); ++n) {
    spit(dir / "cut.om", bytes.substr(0, n));
    if (!read_gives_error_or_mesh(dir / "cut.om")) ++errors;
  }
  // Only a cut inside the trailing sentinel may still give the whole mesh.
  EXPECT_GE(errors, int(bytes.size()) - 3);
}

TEST(OmReader, RandomCorruptionsNeverCrash) {
  cagex::test::TempDir dir("omreader");
  cagex::write_mesh(dir / "ok.om", cagex::test::quad_torus(6, 4));
  const std::string bytes = slurp(dir / "ok.om");
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> where(0, bytes.size() - 1);
  std::uniform_int_distribution<int> value(0, 255);
  int read = 0, refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string bad = bytes;
    const int flips = 1 + trial % 4;
    for (int i = 0; i < flips; ++i) bad[where(rng)] = char(value(rng));
    spit(dir / "bad.om", bad);
    if (read_gives_error_or_mesh(dir / "bad.om"))
      ++read;
    else
      ++refused;
  }
  EXPECT_GT(refused, 0);
  EXPECT_EQ(read + refused, 3000);
}

}  // namespace
