// The bad-input corpus (issue 2): each case is a file the test writes, the
// exact ErrorKind read_mesh must throw, and the element the message must name
// (besides the file). Nothing may crash or allocate by a lying header.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <future>
#include <random>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "cagex/vtk/formats.h"
#include "test_support.h"

namespace {

// .vtp is read by lib/vtk, registered with the core's format table.
const bool kVtpRegistered = (cagex::vtk::register_formats(), true);

using cagex::ErrorKind;
using cagex::SurfaceMesh;
namespace fs = std::filesystem;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string garbage(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xff);
  s[0] = '\x01';  // not white space, not a comment: the content must be rejected, not skipped
  return s;
}

SurfaceMesh two_quads() {
  SurfaceMesh m;
  m.V.resize(6, 3);
  m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0;
  m.add_face({0, 1, 4, 3});
  m.add_face({1, 2, 5, 4});
  return m;
}

// A binary file written by our writer, then cut short.
std::string truncated_binary(const std::string& extension, std::size_t cut) {
  cagex::test::TempDir dir;
  cagex::write_mesh(dir / ("whole" + extension), two_quads(), {true});
  std::string s = read_bytes(dir / ("whole" + extension));
  s.resize(s.size() - cut);
  return s;
}

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

// kPlyHeader with more header lines before its end_header (line 9 on).
std::string ply_header_with(const std::string& more) {
  std::string s = kPlyHeader;
  return s.insert(s.rfind("end_header"), more);
}

std::string binary_ply_with_nan() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
      "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const double v[9] = {0, 0, 0, 1, 0, 0, 0, std::nan(""), 0};
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  s += '\x03';
  const std::int32_t f[3] = {0, 1, 2};
  s.append(reinterpret_cast<const char*>(f), sizeof f);
  return s;
}

std::string binary_ply_bad_index() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  s.append(reinterpret_cast<const char*>(v), sizeof v);
  const std::int32_t f0[3] = {0, 1, 2}, f1[3] = {0, 2, 3};
  s += '\x03';
  s.append(reinterpret_cast<const char*>(f0), sizeof f0);
  s += '\x03';
  s.append(reinterpret_cast<const char*>(f1), sizeof f1);
  return s;
}

std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = 0;
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    for (std::size_t k = 0; k < 3; ++k)
      v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? digits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

template <class T>
std::string bytes_of(std::initializer_list<T> values) {
  std::string s;
  for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof v);
  return s;
}

// The attributes of a VTP piece with these counts.
std::string pieces(const std::string& points, const std::string& polys) {
  return "NumberOfPoints=\"" + points + "\" NumberOfPolys=\"" + polys + "\"";
}

// A small VTP (4 points, 1 quad) around the given text of its binary points
// array; the piece attributes, the offsets array ("": ascii "4"), attributes
// of <VTKFile> and a <PointData> element may be given.
std::string vtp(const std::string& points, const std::string& piece = pieces("4", "1"),
                std::string offsets = "", const std::string& vtkfile = "",
                const std::string& point_data = "") {
  if (offsets.empty())
    offsets = "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>";
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\"" +
         vtkfile + ">\n <PolyData>\n  <Piece " + piece + ">\n" + point_data +
         "   <Points>\n    <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"binary\">\n" +
         points + "\n    </DataArray>\n   </Points>\n   <Polys>\n    <DataArray type=\"Int64\" "
         "Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>\n    " +
         offsets + "\n   </Polys>\n  </Piece>\n </PolyData>\n</VTKFile>\n";
}

// text without the first occurrence of part.
std::string without(std::string text, const std::string& part) {
  const std::size_t at = text.find(part);
  if (at != std::string::npos) text.erase(at, part.size());
  return text;
}

// The four points of a unit square as a VTK binary array: a UInt32 byte
// count, then 12 doubles.
std::string square_points() { return bytes_of<double>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}); }
std::string square_array() { return base64(bytes_of<std::uint32_t>({96}) + square_points()); }

struct BadFile {
  std::string label;     // test name
  std::string filename;  // written in a fresh folder (empty contents + is_dir: a folder)
  std::string contents;
  ErrorKind kind;
  std::string element;  // must appear in the message ("" when there is none)
  bool is_dir = false;
  bool create = true;
};

void PrintTo(const BadFile& file, std::ostream* os) { *os << file.label; }

std::vector<BadFile> corpus() {
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  // VTP: what VTK would have read as garbage, or allocated terabytes for.
  std::string foreign = square_array();
  foreign.replace(24, 4, "@@@@");  // in the coordinates: VTK read garbage and reported nothing
  const std::string half = base64(bytes_of<std::uint32_t>({96}) + square_points().substr(0, 48));
  const std::string huge_offset =
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">1000000000000</DataArray>";
  // zlib: a header (1 block of 96 bytes, 40 compressed) and 40 bytes that are not zlib.
  const std::string zlib = " compressor=\"vtkZLibDataCompressor\"";
  const std::string not_zlib = base64(bytes_of<std::uint32_t>({1, 96, 96, 40})) +
                               base64(std::string(2, '\x78') + std::string(38, '\x55'));
  const std::string blocks =
      base64(bytes_of<std::uint32_t>({0xffffffffu, 96, 96, 40})) + base64(std::string(40, 'x'));
  // Found by fuzz_vtp: a header whose last block claims 2 GB (VTK allocated it).
  const std::string big_last_block =
      base64(bytes_of<std::uint32_t>({1, 32768, 2147877504u, 40})) + base64(std::string(40, 'x'));
  const std::string big_block =
      base64(bytes_of<std::uint32_t>({1, 0x80000000u, 0, 40})) + base64(std::string(40, 'x'));
  const std::string wide_normals =
      "   <PointData><DataArray type=\"Float32\" Name=\"Normals\" "
      "NumberOfComponents=\"1000000000000\" format=\"ascii\">0</DataArray></PointData>\n";
  return {
      {"MissingFile", "missing.obj", "", ErrorKind::FileNotFound, "no such file", false, false},
      {"Directory", "folder.obj", "", ErrorKind::NotAFile, "directory", true},
      {"EmptyObj", "empty.obj", "", ErrorKind::EmptyFile, "empty"},
      {"EmptyPly", "empty.ply", "", ErrorKind::EmptyFile, "empty"},
      {"CommentsOnlyObj", "comments.obj", "# nothing\n\n   \r\n# here\n", ErrorKind::EmptyFile, "no vertices"},
      {"UnknownExtension", "mesh.xyz", tri + "f 1 2 3\n", ErrorKind::UnknownFormat, ".xyz"},
      {"GarbageObj", "garbage.obj", garbage(4096, 1), ErrorKind::ParseError, "line 1"},
      {"GarbagePly", "garbage.ply", garbage(4096, 2), ErrorKind::ParseError, "PLY"},
      {"GarbageOff", "garbage.off", garbage(4096, 3), ErrorKind::ParseError, "line 1"},
      {"GarbageVtp", "garbage.vtp", garbage(4096, 4), ErrorKind::ParseError, "VTK"},
      {"TruncatedBinaryPly", "cut.ply", truncated_binary(".ply", 6), ErrorKind::Truncated, "face 1"},
      {"TruncatedBinaryPlyInVertices", "cut2.ply", truncated_binary(".ply", 60), ErrorKind::Truncated, "vertex 4"},
      {"TruncatedBinaryStl", "cut.stl", truncated_binary(".stl", 20), ErrorKind::Truncated, "triangle 3"},
      {"TruncatedAsciiOff", "cut.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", ErrorKind::Truncated, "2 of the 4"},
      {"PlyWithoutEndHeader", "noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", ErrorKind::Truncated,
       "end_header"},
      {"OffClaims1e12Faces", "huge.off", "OFF\n3 1000000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       ErrorKind::TooLarge, "1000000000000 faces"},
      {"OffClaims1e12Vertices", "huge2.off", "OFF\n1000000000000 1 0\n0 0 0\n", ErrorKind::TooLarge,
       "1000000000000 vertices"},
      {"PlyClaims1e12Faces", "huge.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1000000000000\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string(36 + 13, '\0'),
       ErrorKind::TooLarge, "1000000000000 face"},
      {"AsciiPlyClaims1e12Vertices", "huge2.ply",
       "ply\nformat ascii 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n0 0 0\n",
       ErrorKind::TooLarge, "1000000000000 vertex"},
      {"ObjIndexOutOfRange", "range.obj", tri + "f 1 2 3\nf 1 2 4\n", ErrorKind::IndexOutOfRange,
       "line 5: face 1 refers to vertex 4"},
      {"ObjIndexZero", "zero.obj", tri + "f 0 1 2\n", ErrorKind::IndexOutOfRange, "line 4: face 0"},
      {"ObjNegativeIndexTooFar", "neg.obj", tri + "f -1 -2 -4\n", ErrorKind::IndexOutOfRange, "line 4: face 0"},
      {"ObjTextureIndexOutOfRange", "vt.obj", tri + "vt 0 0\nf 1/1 2/1 3/2\n", ErrorKind::IndexOutOfRange,
       "texture coordinate 2"},
      {"OffIndexOutOfRange", "range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", ErrorKind::IndexOutOfRange,
       "line 6: face 0 refers to vertex 3"},
      {"PlyIndexOutOfRange", "range.ply", binary_ply_bad_index(), ErrorKind::IndexOutOfRange,
       "face 1 refers to vertex 3"},
      {"PlyNegativeIndex", "neg.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
       ErrorKind::IndexOutOfRange, "face 0 refers to vertex -1"},
      {"ObjFaceWithTwoVertices", "two.obj", tri + "f 1 2\n", ErrorKind::DegenerateFace, "line 4: face 0 has 2"},
      {"OffFaceWithTwoVertices", "two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", ErrorKind::DegenerateFace,
       "line 6: face 0 has 2"},
      {"PlyFaceWithTwoVertices", "two.ply", std::string(kPlyHeader) + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       ErrorKind::DegenerateFace, "face 0 has 2"},
      {"ObjNonNumericCoordinate", "text.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n", ErrorKind::ParseError,
       "line 2: vertex 1: 'zero'"},
      {"ObjMissingCoordinate", "short.obj", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", ErrorKind::ParseError,
       "line 2: vertex 1 has 2"},
      {"OffNonNumericCoordinate", "text.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n", ErrorKind::ParseError,
       "line 5: vertex 2"},
      {"PlyNonNumericCoordinate", "text.ply", std::string(kPlyHeader) + "0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n",
       ErrorKind::ParseError, "line 11: vertex 1"},
      {"ObjNaN", "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", ErrorKind::NonFinite, "line 2: vertex 1"},
      {"ObjInf", "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 -inf\nf 1 2 3\n", ErrorKind::NonFinite, "line 3: vertex 2"},
      {"ObjOverflowIsInf", "big.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", ErrorKind::NonFinite,
       "line 2: vertex 1"},
      {"ObjOverflowWithNegativeExponent", "big2.obj",
       "v 0 0 0\nv 1" + std::string(400, '0') + "e-10 0 0\nv 0 1 0\nf 1 2 3\n",
       ErrorKind::NonFinite, "line 2: vertex 1"},
      {"OffOverflowIsInf", "big.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 -1e400 0\n3 0 1 2\n",
       ErrorKind::NonFinite, "line 5: vertex 2"},
      {"PlyAsciiOverflowIsInf", "big.ply",
       std::string(kPlyHeader) + "0 0 0\n1e400 0 0\n0 1 0\n3 0 1 2\n", ErrorKind::NonFinite,
       "line 11: vertex 1"},
      {"StlAsciiOverflowIsInf", "big.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1e400 0\n"
       "endloop\nendfacet\nendsolid s\n",
       ErrorKind::NonFinite, "line 6: facet 0"},
      {"OffNaN", "nan.off", "OFF\n3 1 0\n0 0 0\nNaN 0 0\n0 1 0\n3 0 1 2\n", ErrorKind::NonFinite, "line 4: vertex 1"},
      {"PlyBinaryNaN", "nan.ply", binary_ply_with_nan(), ErrorKind::NonFinite, "vertex 2"},
      {"StlAsciiInf", "inf.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 inf 0\nendloop\nendfacet\n"
       "endsolid s\n",
       ErrorKind::NonFinite, "line 6: facet 0"},
      {"StlFacetWithFourVertices", "quad.stl",
       "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
       "endfacet\nendsolid s\n",
       ErrorKind::ParseError, "facet 0 has more than 3"},
      {"PlyTwoVertexElements", "twov.ply",
       ply_header_with("element vertex 3\nproperty float x\nproperty float y\nproperty float z\n") +
           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n5 5 5\n6 5 5\n5 6 5\n",
       ErrorKind::ParseError,
       "line 9: a second 'vertex' element (the first is declared on line 3)"},
      {"PlyTwoFaceElements", "twof.ply",
       ply_header_with("element face 1\nproperty list uchar int vertex_indices\n") +
           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n",
       ErrorKind::ParseError, "line 9: a second 'face' element (the first is declared on line 7)"},
      {"PlyRepeatedCoordinate", "twox.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nproperty float x\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n"
       "0 0 0 9\n1 0 0 9\n0 1 0 9\n3 0 1 2\n",
       ErrorKind::ParseError,
       "line 7: element 'vertex': property 'x' repeats 'x' (declared on line 4)"},
      {"PlyTwoIndexLists", "twoi.ply",
       ply_header_with("property list uchar int vertex_index\n") +
           "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 3 2 1 0\n",
       ErrorKind::ParseError,
       "line 9: element 'face': property 'vertex_index' repeats 'vertex_indices'"},
      {"ObjZeroFaces", "points.obj", tri, ErrorKind::NoFaces, "0 faces"},
      {"PlyZeroFaces", "points.ply",
       "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
       ErrorKind::NoFaces, "0 faces"},
      {"StlZeroFacets", "none.stl", "solid empty\nendsolid empty\n", ErrorKind::NoFaces, "0 faces"},
      {"ObjUnknownStatement", "stmt.obj", tri + "face 1 2 3\n", ErrorKind::ParseError, "line 4: unknown statement"},
      {"ObjIntegerLineAfterTheVertices", "late.obj", tri + "3 1 0\nf 1 2 3\n",
       ErrorKind::ParseError, "line 4: unknown statement '3'"},
      {"ObjSignedIntegerHeader", "signed.obj", "3 -1 0\n" + tri + "f 1 2 3\n",
       ErrorKind::ParseError, "line 1: unknown statement '3'"},
      {"ObjCountHeaderOnly", "counts.obj", "3 1 0\n", ErrorKind::EmptyFile, "no vertices"},
      // Found by fuzz_vtp (a leak inside VTK's reader on this path).
      {"VtpPointsWithoutThreeComponents", "flat.vtp", without(vtp(square_array()), "NumberOfComponents=\"3\" "),
       ErrorKind::ParseError, "the DataArray of <Points>: NumberOfComponents='1', positions need 3"},
      {"VtpInvalidBase64", "foreign.vtp", vtp(foreign), ErrorKind::ParseError,
       "line 7: the DataArray of <Points>: invalid base64"},
      {"VtpBase64ShorterThanItsHeader", "half.vtp", vtp(half), ErrorKind::Truncated,
       "declares 96 bytes, but only 48 follow"},
      {"VtpClaims1e9Points", "huge.vtp", vtp(square_array(), pieces("1000000000", "1")),
       ErrorKind::TooLarge, "1000000000 points"},
      {"VtpClaims1e12Points", "huge2.vtp", vtp(square_array(), pieces("1000000000000", "1")),
       ErrorKind::TooLarge, "1000000000000 points"},
      {"VtpClaims1e12Polygons", "huge3.vtp", vtp(square_array(), pieces("4", "1000000000000")),
       ErrorKind::TooLarge, "1000000000000 polygons"},
      {"VtpClaims1e12CompressedPoints", "huge4.vtp",
       vtp(square_array(), pieces("1000000000000", "1"), "", zlib), ErrorKind::TooLarge,
       "1000000000000 points"},
      {"VtpOffsetsClaim1e12Corners", "corners.vtp",
       vtp(square_array(), pieces("4", "1"), huge_offset), ErrorKind::TooLarge,
       "Polys offsets end at 1000000000000"},
      {"VtpPointArrayWith1e12Components", "wide.vtp",
       vtp(square_array(), pieces("4", "1"), "", "", wide_normals), ErrorKind::TooLarge,
       "DataArray 'Normals'"},
      {"VtpCompressedHeaderClaims4e9Blocks", "blocks.vtp", vtp(blocks, pieces("4", "1"), "", zlib),
       ErrorKind::Truncated, "4294967295 compressed blocks"},
      {"VtpCompressedLastBlockLargerThanTheBlockSize", "lastblock.vtp", vtp(big_last_block, pieces("4", "1"), "", zlib),
       ErrorKind::ParseError, "the header's last block (2147877504 bytes) is larger than its block size (32768)"},
      {"VtpCompressedBlockOf2GBFrom40Bytes", "bigblock.vtp", vtp(big_block, pieces("4", "1"), "", zlib),
       ErrorKind::TooLarge, "2147483648 uncompressed bytes from 40 compressed ones"},
      {"VtpCorruptZlibBlock", "zlib.vtp", vtp(not_zlib, pieces("4", "1"), "", zlib),
       ErrorKind::ParseError, "VTK: "},
      {"VtpNotPolyData", "grid.vtp",
       "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"></VTKFile>\n",
       ErrorKind::ParseError, "line 2: a VTK XML 'UnstructuredGrid' file, not PolyData"},
      {"OffTooManyLines", "extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", ErrorKind::ParseError,
       "line 7"},
  };
}

class BadInput : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadInput, ThrowsTheRightKindNamingFileAndElement) {
  const BadFile& c = GetParam();
  cagex::test::TempDir dir("cagex-bad");
  const fs::path path = dir / c.filename;
  if (c.is_dir) fs::create_directory(path);
  else if (c.create) write_bytes(path, c.contents);
  testing::internal::CaptureStderr();  // nothing may be printed (VTK's log)
  try {
    const SurfaceMesh m = cagex::read_mesh(path);
    ADD_FAILURE() << c.label << ": read " << m.num_vertices() << " vertices and " << m.num_faces()
                  << " faces, no error";
  } catch (const cagex::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.kind(), c.kind) << "got '" << cagex::to_string(e.kind()) << "': " << what;
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u) << "the message must start with the file: " << what;
    if (!c.element.empty()) {
      EXPECT_NE(what.find(c.element), std::string::npos) << "missing '" << c.element << "' in: " << what;
    }
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a cagex::Error: " << e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "printed on stderr";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, ::testing::ValuesIn(corpus()),
                         [](const auto& test) { return test.param.label; });

TEST(BadInput, CorpusHasAtLeastTwentyCases) { EXPECT_GE(corpus().size(), 20u); }

// A FIFO or a device is refused before it is opened: opening a FIFO blocks
// until a writer comes, and /dev/zero never ends. Should a reader open it
// anyway, the test ends the wait by opening the FIFO for writing, so that it
// fails instead of hanging.
TEST(BadInput, FifoAndDevicesAreNotFiles) {
  cagex::test::TempDir dir("cagex-fifo");
  for (const char* ext : {".obj", ".off", ".ply", ".stl", ".vtp", ".xyz"}) {
    const fs::path fifo = dir / (std::string("pipe") + ext);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    auto reading = std::async(std::launch::async, [&] { return cagex::read_mesh(fifo); });
    if (reading.wait_for(std::chrono::seconds(3)) != std::future_status::ready) {
      ADD_FAILURE() << fifo << ": read_mesh opened the FIFO and waits for a writer";
      const int fd = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (fd >= 0) close(fd);
    }
    try {
      reading.get();
      ADD_FAILURE() << fifo << ": no error";
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::NotAFile) << e.what();
      EXPECT_EQ(std::string(e.what()), fifo.string() + ": is not a regular file");
    }
  }
  // Devices, by name and through a link with a mesh extension.
  fs::create_symlink("/dev/zero", dir / "zero.ply");
  for (const fs::path& device : {fs::path("/dev/null"), fs::path("/dev/zero"), dir / "zero.ply"}) {
    try {
      cagex::read_mesh(device);
      ADD_FAILURE() << device << ": no error";
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::NotAFile) << e.what();
      EXPECT_EQ(std::string(e.what()), device.string() + ": is not a regular file");
    }
  }
}

// The sources' pair check.
TEST(BadInput, PosesWithDifferentVertexCounts) {
  SurfaceMesh s0 = two_quads(), s1 = two_quads();
  s1.V.conservativeResize(7, 3);
  s1.V.row(6) << 5, 5, 5;
  try {
    cagex::check_isomorphic(s0, "S0.obj", s1, "S1.obj");
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("S1.obj has 7 vertices, S0.obj has 6"), std::string::npos) << e.what();
  }
}

TEST(BadInput, PosesWithTheSameCountButDifferentFaces) {
  SurfaceMesh s0 = two_quads(), s1;
  s1.V = s0.V;
  s1.add_face({0, 1, 4, 3});
  s1.add_face({1, 2, 4, 5});  // same vertices, other order
  try {
    cagex::check_isomorphic(s0, "S0.obj", s1, "S1.obj");
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("face 1: S0.obj has (1 2 5 4), S1.obj has (1 2 4 5)"), std::string::npos)
        << e.what();
  }
}

TEST(BadInput, WritingUnknownExtensionOrIntoAMissingFolder) {
  cagex::test::TempDir dir;
  try {
    cagex::write_mesh(dir / "m.xyz", two_quads());
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::UnknownFormat);
  }
  try {
    cagex::write_mesh(dir / "no" / "such" / "m.obj", two_quads());
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::IoError);
    EXPECT_NE(std::string(e.what()).find("m.obj"), std::string::npos);
  }
}

TEST(BadInput, WritingNonFiniteOrOutOfRangeIsRefused) {
  cagex::test::TempDir dir;
  SurfaceMesh m = two_quads();
  m.V(3, 1) = std::nan("");
  try {
    cagex::write_mesh(dir / "m.ply", m);
    FAIL() << "no error";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::NonFinite);
    EXPECT_NE(std::string(e.what()).find("vertex 3"), std::string::npos);
  }
  SurfaceMesh bad = two_quads();
  bad.add_face({0, 1, 9});
  EXPECT_THROW(cagex::write_mesh(dir / "m.obj", bad), cagex::Error);
  EXPECT_FALSE(fs::exists(dir / "m.obj"));
  EXPECT_FALSE(fs::exists(dir / "m.ply"));
}

}  // namespace
