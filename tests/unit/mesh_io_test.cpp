// Mesh file formats: round trips through every writable format, polygon
// faces preserved, and the features of each format the readers must accept.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/vtk/formats.h"
#include "test_support.h"

namespace {

// .vtp is read by lib/vtk, registered with the core's format table.
const bool kVtpRegistered = (cagex::vtk::register_formats(), true);

using cagex::SurfaceMesh;
namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// A closed pentagonal prism: 10 vertices, 5 quads and 2 pentagons, with
// coordinates that use all 53 bits of the mantissa at mixed scales.
SurfaceMesh pentagonal_prism(double scale = 1.0) {
  SurfaceMesh m;
  m.V.resize(10, 3);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (int ring = 0; ring < 2; ++ring)
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * M_PI * k / 5;
      m.V.row(5 * ring + k) << scale * (std::cos(a) + jitter(rng)), scale * (std::sin(a) + jitter(rng)),
          scale * (ring + jitter(rng) / 3.0);
    }
  m.add_face({4, 3, 2, 1, 0});
  m.add_face({5, 6, 7, 8, 9});
  for (int k = 0; k < 5; ++k) m.add_face({k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k});
  return m;
}

double max_relative_difference(const SurfaceMesh& a, const SurfaceMesh& b) {
  const double scale = cagex::bounding_box_diagonal(a.V);
  return (a.V - b.V).cwiseAbs().maxCoeff() / scale;
}

struct FormatCase {
  std::string extension;
  bool binary;
  bool keeps_polygons;  // STL triangulates
  bool exact_doubles;   // binary STL stores float32
};

void PrintTo(const FormatCase& c, std::ostream* os) { *os << c.extension << (c.binary ? " binary" : ""); }

class RoundTrip : public ::testing::TestWithParam<FormatCase> {};

TEST_P(RoundTrip, WriteReadWriteIsStable) {
  const FormatCase& c = GetParam();
  cagex::test::TempDir dir("cagex-roundtrip");
  for (double scale : {1.0, 1e-6, 1e6}) {
    SCOPED_TRACE("scale " + std::to_string(scale));
    const SurfaceMesh m0 = pentagonal_prism(scale);
    const fs::path f1 = dir / ("first" + c.extension), f2 = dir / ("second" + c.extension);
    cagex::write_mesh(f1, m0, {c.binary});
    const SurfaceMesh m1 = cagex::read_mesh(f1);
    cagex::write_mesh(f2, m1, {c.binary});
    const SurfaceMesh m2 = cagex::read_mesh(f2);

    // The second write reproduces the first byte for byte (binary: the
    // requirement; ASCII: %.17g is exact, so it holds there too).
    EXPECT_EQ(read_bytes(f1), read_bytes(f2));
    ASSERT_EQ(m1.num_vertices(), m0.num_vertices());
    ASSERT_EQ(m2.num_vertices(), m0.num_vertices());
    EXPECT_TRUE(m1.same_faces(m2));
    if (c.keeps_polygons) {
      EXPECT_TRUE(m1.same_faces(m0)) << "faces changed through " << c.extension;
      EXPECT_EQ(m1.max_face_size(), 5);
    } else {
      EXPECT_TRUE(m1.is_triangle_mesh());
      EXPECT_EQ(m1.num_faces(), 2 * 3 + 5 * 2);  // fan triangulation: n - 2 triangles per face
    }
    if (c.keeps_polygons) {  // same vertex order
      EXPECT_LE(max_relative_difference(m0, m1), 1e-12);
      if (c.binary) {
        EXPECT_TRUE(m0.V == m1.V) << "binary doubles must be bit-exact";
      }
    }
    // STL: the welded vertices, in order of first appearance in the
    // triangulation, are the original positions (float32-rounded if binary).
    if (!c.keeps_polygons) {
      const Eigen::MatrixX3i T0 = cagex::triangulate(m0), T1 = m1.triangles();
      for (int t = 0; t < T0.rows(); ++t)
        for (int k = 0; k < 3; ++k)
          for (int d = 0; d < 3; ++d) {
            const double want = c.exact_doubles ? m0.V(T0(t, k), d)
                                                : static_cast<double>(static_cast<float>(m0.V(T0(t, k), d)));
            EXPECT_EQ(m1.V(T1(t, k), d), want);
          }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(FormatCase{".obj", false, true, true}, FormatCase{".off", false, true, true},
                                           FormatCase{".ply", false, true, true}, FormatCase{".ply", true, true, true},
                                           FormatCase{".stl", false, false, true},
                                           FormatCase{".stl", true, false, false}),
                         [](const auto& test) {
                           return test.param.extension.substr(1) + (test.param.binary ? "_binary" : "_ascii");
                         });

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  cagex::test::TempDir dir;
  const SurfaceMesh m = pentagonal_prism();
  cagex::write_mesh(dir / "UPPER.OBJ", m);
  EXPECT_TRUE(cagex::read_mesh(dir / "UPPER.OBJ").same_faces(m));
}

TEST(MeshIo, WriteReplacesAnExistingFileAndLeavesNoTemporary) {
  cagex::test::TempDir dir;
  write_bytes(dir / "m.off", "old contents");
  cagex::write_mesh(dir / "m.off", pentagonal_prism());
  EXPECT_EQ(cagex::read_mesh(dir / "m.off").num_faces(), 7);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir.path())) (void)entry, ++files;
  EXPECT_EQ(files, 1);
}

TEST(Obj, NegativeIndicesSlashFormsCommentsCrlfAndPolygons) {
  cagex::test::TempDir dir;
  const std::string text =
      "# a comment\r\n"
      "mtllib none.mtl\r\n"
      "o square_and_triangles\r\n"
      "v 0 0 0\r\n"
      "v 1 0 0   # trailing comment\r\n"
      "v 1 1 0 1.0\r\n"
      "v\t0 1 0 0.5 0.5 0.5\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvt 0 1\r\n"
      "vn 0 0 1\r\n"
      "g group\r\nusemtl m\r\ns off\r\n"
      "f 1/1/1 2/2/1 3/3/1 4/4/1\r\n"  // a quad, v/vt/vn
      "f -4//1 -3//1 -1//1\r\n"        // relative, v//vn
      "f 2/2 3/3 4/4\r\n"              // v/vt
      "v 2 0 0\r\n"
      "v 2 1 0\r\n"
      "f 2 5 6 3\r\n"
      "f -4 -2 -1 -3\r\n"              // relative to the 6 vertices so far
      "l 1 2\r\n";
  write_bytes(dir / "features.obj", text);
  const SurfaceMesh m = cagex::read_mesh(dir / "features.obj");
  ASSERT_EQ(m.num_vertices(), 6);
  ASSERT_EQ(m.num_faces(), 5);
  const std::vector<std::vector<int>> want = {{0, 1, 2, 3}, {0, 1, 3}, {1, 2, 3}, {1, 4, 5, 2}, {2, 4, 5, 3}};
  for (int f = 0; f < 5; ++f) {
    const auto r = m.face(f);
    EXPECT_EQ(std::vector<int>(r.begin(), r.end()), want[f]) << "face " << f;
  }
  EXPECT_EQ(m.V(5, 0), 2.0);
  EXPECT_EQ(m.V(2, 1), 1.0);
}

TEST(Obj, FacesMayReferToVerticesDefinedLater) {
  cagex::test::TempDir dir;
  write_bytes(dir / "later.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const SurfaceMesh m = cagex::read_mesh(dir / "later.obj");
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.face(0)[2], 2);
}

// Beast.obj of the QMVC package starts with a line "28388 56772 0": bare
// counts, no keyword. Such a line before the first geometry is skipped.
TEST(Obj, CountHeaderBeforeTheGeometryIsSkipped) {
  cagex::test::TempDir dir;
  write_bytes(dir / "counted.obj",
              "# exported\r\n4 2 0\r\nmtllib m.mtl\r\n  28388\t56772  0 # counts\r\n"
              "v 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 1 3 4\r\n");
  const SurfaceMesh m = cagex::read_mesh(dir / "counted.obj");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.face(1)[2], 3);
}

// Free-form geometry and renderer statements that tools write are skipped;
// only the polygonal part (v, f) is read.
TEST(Obj, FreeFormAndRendererStatementsAreSkipped) {
  cagex::test::TempDir dir;
  const std::string text =
      "maplib a.map b.map\nusemap wood\nshadow_obj shadow.obj\ntrace_obj trace.obj\n"
      "c_interp on\nd_interp off\nlod 1\nbevel on\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
      "vp 0.5\nvp 0.25 0.5\nvp 0 0 1\n"
      "cstype rat bspline\ndeg 2\ncurv 0.0 1.0 1 2 3\nparm u 0 0 0 1 1 1\nend\n"
      "cstype bezier\ndeg 1 1\nsurf 0 1 0 1 1 2 3 4\nparm u 0 1\nparm v 0 1\n"
      "trim 0 1 1\nhole 0 1 1\nscrv 0 1 1\nsp 1\nend\n"
      "curv2 1 2 3\ncon 1 0 1 1 2 0 1 1\nbmat u 1 0 0 1\nstep 1 1\nmg 1 0.5\n"
      "ctech cparm 1\nstech cparma 1 1\n"
      "f 1 2 3\nf 1 3 4\n";
  write_bytes(dir / "freeform.obj", text);
  const SurfaceMesh m = cagex::read_mesh(dir / "freeform.obj");
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
}

TEST(Obj, NumbersInEveryNotation) {
  cagex::test::TempDir dir;
  write_bytes(dir / "n.obj", "v +1.5 -2e-3 3E+2\nv .5 1. -0\nv 1e-320 0x0 7\nf 1 2 3\n");
  // "0x0" is not a decimal number: rejected rather than read as 0.
  EXPECT_THROW(cagex::read_mesh(dir / "n.obj"), cagex::Error);
  write_bytes(dir / "n.obj", "v +1.5 -2e-3 3E+2\nv .5 1. -0\nv 1e-320 0 7\nf 1 2 3\n");
  const SurfaceMesh m = cagex::read_mesh(dir / "n.obj");
  EXPECT_EQ(m.V(0, 0), 1.5);
  EXPECT_EQ(m.V(0, 1), -2e-3);
  EXPECT_EQ(m.V(0, 2), 300.0);
  EXPECT_EQ(m.V(1, 0), 0.5);
  EXPECT_EQ(m.V(2, 0), 1e-320);  // subnormal, kept
}

// Decimals below the smallest double are finite: they read as (signed) zero
// in every ASCII reader. Only overflow to infinity is refused.
TEST(MeshIo, TinyDecimalsAreFiniteInEveryAsciiReader) {
  cagex::test::TempDir dir;
  const std::string tiny = "0." + std::string(400, '0') + "1";  // 1e-401 without an exponent
  const std::string x = tiny, y = "1e-400", z = "-" + tiny;
  const std::string vertex = x + " " + y + " " + z;
  const std::map<std::string, std::string> files = {
      {"tiny.obj", "v " + vertex + "\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"tiny.off", "OFF\n3 1 0\n" + vertex + "\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"tiny.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
       "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           vertex + "\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"tiny.stl", "solid t\nfacet normal 0 0 " + tiny + "\nouter loop\nvertex " + vertex +
                       "\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n"},
  };
  for (const auto& [file, text] : files) {
    SCOPED_TRACE(file);
    write_bytes(dir / file, text);
    SurfaceMesh m;
    ASSERT_NO_THROW(m = cagex::read_mesh(dir / file));
    ASSERT_EQ(m.num_vertices(), 3);
    EXPECT_EQ(m.V(0, 0), 0.0);
    EXPECT_EQ(m.V(0, 1), 0.0);
    EXPECT_EQ(m.V(0, 2), 0.0);
    if (file != "tiny.stl") {  // STL welding turns -0 into +0
      EXPECT_TRUE(std::signbit(m.V(0, 2))) << "-1e-401 underflows to -0";
    }
  }
}

TEST(Off, HeaderVariantsCommentsAndColours) {
  cagex::test::TempDir dir;
  write_bytes(dir / "a.off",
              "OFF # header\n# comment line\n\n4 2 5\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n4 0 1 2 3 255 0 0\n");
  SurfaceMesh a = cagex::read_mesh(dir / "a.off");
  EXPECT_EQ(a.num_vertices(), 4);
  EXPECT_EQ(a.face_size(0), 3);
  EXPECT_EQ(a.face_size(1), 4);

  write_bytes(dir / "b.off", "COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n");
  EXPECT_EQ(cagex::read_mesh(dir / "b.off").num_faces(), 1);

  write_bytes(dir / "c.off", "3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 2 1 0\n");  // no keyword
  EXPECT_EQ(cagex::read_mesh(dir / "c.off").face(0)[0], 2);
}

// Little helpers to build binary PLY bodies by hand.
template <class T>
void put(std::string& out, T v, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

TEST(Ply, BinaryBigEndianFloatWithExtraPropertiesAndElements) {
  cagex::test::TempDir dir;
  std::string s =
      "ply\nformat binary_big_endian 1.0\ncomment made by hand\n"
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "element face 2\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const float p[4][3] = {{0, 0, 0}, {1.5f, 0, 0}, {1, 1, -2.25f}, {0, 1, 0}};
  for (const auto& v : p) {
    for (float c : v) put(s, c, true);
    put<std::uint8_t>(s, 200, true);
  }
  put<std::uint8_t>(s, 1, true);
  put<std::uint8_t>(s, 4, true);
  for (int i : {0, 1, 2, 3}) put<std::int32_t>(s, i, true);
  put<std::uint8_t>(s, 1, true);
  put<std::uint8_t>(s, 3, true);
  for (int i : {3, 2, 1}) put<std::int32_t>(s, i, true);
  put<std::int32_t>(s, 0, true);
  put<std::int32_t>(s, 1, true);
  write_bytes(dir / "big.ply", s);
  const SurfaceMesh m = cagex::read_mesh(dir / "big.ply");
  ASSERT_EQ(m.num_vertices(), 4);
  ASSERT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.V(1, 0), 1.5);
  EXPECT_EQ(m.V(2, 2), -2.25);
  EXPECT_EQ(m.face_size(0), 4);
  EXPECT_EQ(m.face(1)[0], 3);
}

TEST(Ply, BinaryLittleEndianDoubleAlternativeNames) {
  cagex::test::TempDir dir;
  std::string s =
      "ply\r\nformat binary_little_endian 1.0\r\n"
      "element face 1\r\nproperty list uint8 uint32 vertex_index\r\n"
      "element vertex 3\r\nproperty float64 z\r\nproperty float64 y\r\nproperty float64 x\r\nend_header\r\n";
  put<std::uint8_t>(s, 3, false);
  for (std::uint32_t i : {0u, 1u, 2u}) put(s, i, false);
  const double xyz[3][3] = {{0.1, 0.2, 0.3}, {1.0 / 3, 0, 0}, {0, 1e-300, 7}};
  for (const auto& v : xyz)
    for (int k = 2; k >= 0; --k) put(s, v[k], false);  // z y x order as declared
  write_bytes(dir / "little.ply", s);
  const SurfaceMesh m = cagex::read_mesh(dir / "little.ply");
  ASSERT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.V(0, 0), 0.1);
  EXPECT_EQ(m.V(0, 2), 0.3);
  EXPECT_EQ(m.V(1, 0), 1.0 / 3);
  EXPECT_EQ(m.V(2, 1), 1e-300);
}

TEST(Ply, AsciiWithCommentsAndMixedFaces) {
  cagex::test::TempDir dir;
  write_bytes(dir / "a.ply",
              "ply\nformat ascii 1.0\ncomment hi\nelement vertex 5\nproperty float x\nproperty float y\n"
              "property float z\nproperty uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
              "end_header\n0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n0.5 2 0 5\n4 0 1 2 3\n3 3 2 4\n");
  const SurfaceMesh m = cagex::read_mesh(dir / "a.ply");
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.face_size(0), 4);
  EXPECT_EQ(m.face(1)[2], 4);
  EXPECT_EQ(m.V(4, 1), 2.0);
}

TEST(Ply, FacesLargerThan255UseAnIntCount) {
  cagex::test::TempDir dir;
  SurfaceMesh m;
  const int n = 300;
  m.V.resize(n, 3);
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) {
    m.V.row(i) << std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0;
    ring[i] = i;
  }
  m.add_face(ring);
  for (bool binary : {false, true}) {
    cagex::write_mesh(dir / "disk.ply", m, {binary});
    EXPECT_TRUE(cagex::read_mesh(dir / "disk.ply").same_faces(m));
  }
}

TEST(Stl, WeldsByExactPositionAcrossSolids) {
  cagex::test::TempDir dir;
  // A tetrahedron in two solids; -0 and +0 are the same point.
  const std::string text =
      "solid one\n"
      " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 1 0 0\n  endloop\n endfacet\n"
      " facet normal 0 -1 0\n  outer loop\n   vertex -0 0 0\n   vertex 1 0 0\n   vertex 0 0 1\n  endloop\n endfacet\n"
      "endsolid one\n"
      "solid two\n"
      " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n   vertex 0 1 0\n  endloop\n endfacet\n"
      " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n   vertex 0 0 1.0000000000000002\n"
      "  endloop\n endfacet\n"
      "endsolid two\n";
  write_bytes(dir / "tet.stl", text);
  const SurfaceMesh m = cagex::read_mesh(dir / "tet.stl");
  EXPECT_EQ(m.num_faces(), 4);
  // 0 0 1.0000000000000002 differs from 0 0 1 in the last bit: not welded.
  EXPECT_EQ(m.num_vertices(), 5);
  EXPECT_EQ(m.face(1)[0], 0);  // -0 welded to +0
}

TEST(Stl, BinaryWhoseHeaderStartsWithSolid) {
  cagex::test::TempDir dir;
  std::string s = "solid but binary";
  s.resize(80, '\0');
  put<std::uint32_t>(s, 1, false);
  for (float c : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(s, c, false);
  put<std::uint16_t>(s, 0, false);
  write_bytes(dir / "b.stl", s);
  const SurfaceMesh m = cagex::read_mesh(dir / "b.stl");
  EXPECT_EQ(m.num_vertices(), 3);
  EXPECT_EQ(m.num_faces(), 1);
  EXPECT_EQ(m.V(2, 1), 1.0);
}

const char* kVtp =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    " <PolyData>\n"
    "  <Piece NumberOfPoints=\"5\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
    "NumberOfPolys=\"2\">\n"
    "   <Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
    "     0 0 0  1 0 0  1 1 0  0 1 0  0.1234567890123456789 2 0\n"
    "   </DataArray></Points>\n"
    "   <Polys>\n"
    "    <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3 3 2 4</DataArray>\n"
    "    <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4 7</DataArray>\n"
    "   </Polys>\n"
    "  </Piece>\n"
    " </PolyData>\n"
    "</VTKFile>\n";

TEST(Vtp, AsciiPolygonsThroughVtk) {
  cagex::test::TempDir dir;
  write_bytes(dir / "m.vtp", kVtp);
  const SurfaceMesh m = cagex::read_mesh(dir / "m.vtp");
  ASSERT_EQ(m.num_vertices(), 5);
  ASSERT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.face_size(0), 4);
  EXPECT_EQ(m.face_size(1), 3);
  EXPECT_EQ(m.face(1)[2], 4);
  EXPECT_EQ(m.V(4, 0), 0.1234567890123456789);
}

TEST(Vtp, LinesAreRefusedNotDropped) {
  cagex::test::TempDir dir;
  std::string s = kVtp;
  s.replace(s.find("NumberOfLines=\"0\""), 17, "NumberOfLines=\"1\"");
  s.replace(s.find("   <Polys>"), 0,
            "   <Lines><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 4</DataArray>"
            "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">2</DataArray></Lines>\n");
  write_bytes(dir / "lines.vtp", s);
  try {
    cagex::read_mesh(dir / "lines.vtp");
    FAIL() << "a VTP file with line cells was accepted";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::ParseError);
    EXPECT_NE(std::string(e.what()).find("lines.vtp"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("line cells"), std::string::npos) << e.what();
  }
}

// VTP files as VTK writes them, in every data mode, compressor, header
// type, id type and byte order, are read back exactly and silently.
// A unit cube of 8 points and 6 quads, with point normals (a second array).
vtkNew<vtkPolyData> cube() {
  vtkNew<vtkPolyData> poly;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  for (int i = 0; i < 8; ++i)
    points->InsertNextPoint(i & 1, (i >> 1) & 1, (i >> 2) & 1 ? 0.1234567890123456 : 0);
  const vtkIdType quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  vtkNew<vtkCellArray> polys;
  for (const auto& q : quads) polys->InsertNextCell(4, q);
  vtkNew<vtkDoubleArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  for (int i = 0; i < 8; ++i) normals->InsertNextTuple3(0, 0, 1);
  poly->SetPoints(points);
  poly->SetPolys(polys);
  poly->GetPointData()->SetNormals(normals);
  return poly;
}

struct WriterMode {
  std::string label;
  int data_mode;  // vtkXMLWriter::Ascii, Binary, Appended
  int compressor;
  bool encode_appended = false;
  bool header64 = false;
  bool id32 = false;
  bool big_endian = false;
};

void PrintTo(const WriterMode& mode, std::ostream* os) { *os << mode.label; }

std::string written_by_vtk(const WriterMode& mode) {
  vtkNew<vtkXMLPolyDataWriter> writer;
  vtkNew<vtkPolyData> poly = cube();
  writer->SetInputData(poly);
  writer->SetDataMode(mode.data_mode);
  writer->SetCompressorType(mode.compressor);
  writer->SetEncodeAppendedData(mode.encode_appended);
  if (mode.header64) writer->SetHeaderTypeToUInt64();
  if (mode.id32) writer->SetIdTypeToInt32();
  if (mode.big_endian) writer->SetByteOrderToBigEndian();
  writer->WriteToOutputStringOn();
  writer->Write();
  return writer->GetOutputString();
}

class VtkWritten : public ::testing::TestWithParam<WriterMode> {};

TEST_P(VtkWritten, IsReadBackExactly) {
  cagex::test::TempDir dir("cagex-vtp");
  write_bytes(dir / "cube.vtp", written_by_vtk(GetParam()));
  testing::internal::CaptureStderr();
  SurfaceMesh m;
  EXPECT_NO_THROW(m = cagex::read_mesh(dir / "cube.vtp"));
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  ASSERT_EQ(m.num_vertices(), 8);
  ASSERT_EQ(m.num_faces(), 6);
  EXPECT_EQ(m.face_size(5), 4);
  EXPECT_EQ(m.face(5)[2], 7);
  EXPECT_EQ(m.V(7, 2), 0.1234567890123456);
  EXPECT_EQ(m.V(5, 0), 1.0);
}

INSTANTIATE_TEST_SUITE_P(
    Modes, VtkWritten,
    ::testing::Values(
        WriterMode{"ascii", vtkXMLWriter::Ascii, vtkXMLWriter::NONE},
        WriterMode{"binary", vtkXMLWriter::Binary, vtkXMLWriter::NONE},
        WriterMode{"binary_zlib", vtkXMLWriter::Binary, vtkXMLWriter::ZLIB},
        WriterMode{"binary_lz4_header64", vtkXMLWriter::Binary, vtkXMLWriter::LZ4, false, true},
        WriterMode{"binary_id32", vtkXMLWriter::Binary, vtkXMLWriter::NONE, false, false, true},
        WriterMode{"appended_raw", vtkXMLWriter::Appended, vtkXMLWriter::NONE},
        WriterMode{"appended_raw_big_endian_id32", vtkXMLWriter::Appended, vtkXMLWriter::NONE,
                   false, false, true, true},
        WriterMode{"binary_big_endian_header64", vtkXMLWriter::Binary, vtkXMLWriter::NONE, false,
                   true, false, true},
        WriterMode{"appended_raw_lzma", vtkXMLWriter::Appended, vtkXMLWriter::LZMA},
        WriterMode{"appended_base64", vtkXMLWriter::Appended, vtkXMLWriter::NONE, true},
        WriterMode{"appended_base64_zlib_header64", vtkXMLWriter::Appended, vtkXMLWriter::ZLIB,
                   true, true}),
    [](const auto& test) { return test.param.label; });

// While VTK reads, its log is off and its messages are collected; after the
// read they reach stderr again (here: a writer without input).
TEST(Vtp, VtkMessagesReachStderrAgainAfterARead) {
  cagex::test::TempDir dir;
  write_bytes(dir / "m.vtp", kVtp);
  EXPECT_EQ(cagex::read_mesh(dir / "m.vtp").num_faces(), 2);
  testing::internal::CaptureStderr();
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->WriteToOutputStringOn();
  writer->Write();
  EXPECT_NE(testing::internal::GetCapturedStderr(), "");
}

}  // namespace

namespace {
// OpenMesh's own format: read and written through OpenMesh, exact, polygon
// faces kept; a face OpenMesh cannot hold is refused, not dropped.
TEST(OpenMeshFormat, RoundTripKeepsPositionsAndPolygons) {
  cagex::test::TempDir dir("om");
  cagex::SurfaceMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1.0 / 3.0;
  m.add_face({0, 3, 2, 1});  // a quad base
  m.add_face({0, 1, 4});
  m.add_face({1, 2, 4});
  m.add_face({2, 3, 4});
  m.add_face({3, 0, 4});
  cagex::write_mesh(dir / "pyramid.om", m);
  const cagex::SurfaceMesh r = cagex::read_mesh(dir / "pyramid.om");
  EXPECT_TRUE(r.V == m.V);
  EXPECT_TRUE(r.same_faces(m));
  cagex::SurfaceMesh bad = m;
  bad.add_face({0, 1, 4});  // the same edge 0-1 a third time: non-manifold
  try {
    cagex::write_mesh(dir / "bad.om", bad);
    ADD_FAILURE() << "a non-manifold face was written";
  } catch (const cagex::Error& e) {
    EXPECT_NE(std::string(e.what()).find("face 5"), std::string::npos) << e.what();
  }
  // Garbage is one error naming the file.
  {
    std::ofstream out(dir / "garbage.om", std::ios::binary);
    out << "this is not an OpenMesh file";
  }
  EXPECT_THROW(cagex::read_mesh(dir / "garbage.om"), cagex::Error);
}
}  // namespace
