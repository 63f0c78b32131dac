// VTP through VTK's reader: files VTK itself writes, in every data mode,
// compressor and header type, are read back; broken or lying files (invalid
// base64, data shorter than its array header, counts far beyond the file
// size, a corrupt compressed block) are refused with one line that names
// the file, and nothing is printed on stderr.
#include <gtest/gtest.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "cagex/error.h"
#include "cagex/mesh_io.h"
#include "test_support.h"

namespace {

using cagex::ErrorKind;
using cagex::SurfaceMesh;
namespace fs = std::filesystem;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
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
    [](const auto& info) { return info.param.label; });

// A small VTP with inline arrays; the points array's text is given.
std::string vtp(const std::string& points,
                const std::string& piece = "NumberOfPoints=\"4\" NumberOfPolys=\"1\"",
                const std::string& offsets =
                    "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>",
                const std::string& vtkfile = "", const std::string& point_data = "") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\"" +
         vtkfile + ">\n <PolyData>\n  <Piece " + piece + ">\n" + point_data +
         "   <Points>\n    <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
         "format=\"binary\">\n" +
         points +
         "\n    </DataArray>\n   </Points>\n   <Polys>\n"
         "    <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 "
         "3</DataArray>\n    " +
         offsets + "\n   </Polys>\n  </Piece>\n </PolyData>\n</VTKFile>\n";
}

const std::string kSquare = bytes_of<double>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
const std::string kPoints = base64(bytes_of<std::uint32_t>({96}) + kSquare);

TEST(Vtp, HandWrittenBinaryIsRead) {
  cagex::test::TempDir dir("cagex-vtp");
  write_bytes(dir / "square.vtp", vtp(kPoints));
  const SurfaceMesh m = cagex::read_mesh(dir / "square.vtp");
  ASSERT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.V(2, 1), 1.0);
}

struct BadVtp {
  std::string label;
  std::string contents;
  ErrorKind kind;
  std::string element;  // must appear in the message
};

void PrintTo(const BadVtp& file, std::ostream* os) { *os << file.label; }

std::vector<BadVtp> bad_vtp_files() {
  std::string foreign = kPoints;
  foreign.replace(24, 4, "@@@@");  // in the coordinates: VTK read garbage and reported nothing
  const std::string half = base64(bytes_of<std::uint32_t>({96}) + kSquare.substr(0, 48));
  const std::string huge_offset =
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">1000000000000</DataArray>";
  // zlib: a header (1 block of 96 bytes, 40 compressed) and 40 bytes that are not zlib.
  const std::string zlib = " compressor=\"vtkZLibDataCompressor\"";
  const std::string not_zlib = base64(bytes_of<std::uint32_t>({1, 96, 96, 40})) +
                               base64(std::string(2, '\x78') + std::string(38, '\x55'));
  const std::string blocks =
      base64(bytes_of<std::uint32_t>({0xffffffffu, 96, 96, 40})) + base64(std::string(40, 'x'));
  const std::string wide_normals =
      "   <PointData><DataArray type=\"Float32\" Name=\"Normals\" "
      "NumberOfComponents=\"1000000000000\" "
      "format=\"ascii\">0</DataArray></PointData>\n";
  return {
      {"InvalidBase64", vtp(foreign), ErrorKind::ParseError,
       "line 7: the DataArray of <Points>: invalid base64"},
      {"Base64ShorterThanItsHeader", vtp(half), ErrorKind::Truncated,
       "declares 96 bytes, but only 48 follow"},
      {"Claims1e9Points", vtp(kPoints, "NumberOfPoints=\"1000000000\" NumberOfPolys=\"1\""),
       ErrorKind::TooLarge, "1000000000 points"},
      {"Claims1e12Points", vtp(kPoints, "NumberOfPoints=\"1000000000000\" NumberOfPolys=\"1\""),
       ErrorKind::TooLarge, "1000000000000 points"},
      {"Claims1e12Polygons", vtp(kPoints, "NumberOfPoints=\"4\" NumberOfPolys=\"1000000000000\""),
       ErrorKind::TooLarge, "1000000000000 polygons"},
      {"Claims1e12CompressedPoints",
       vtp(kPoints, "NumberOfPoints=\"1000000000000\" NumberOfPolys=\"1\"", "", zlib),
       ErrorKind::TooLarge, "1000000000000 points"},
      {"OffsetsClaim1e12Corners",
       vtp(kPoints, "NumberOfPoints=\"4\" NumberOfPolys=\"1\"", huge_offset), ErrorKind::TooLarge,
       "Polys offsets end at 1000000000000"},
      {"PointArrayWith1e12Components",
       vtp(kPoints, "NumberOfPoints=\"4\" NumberOfPolys=\"1\"", "", "", wide_normals),
       ErrorKind::TooLarge, "DataArray 'Normals'"},
      {"CompressedHeaderClaims4e9Blocks",
       vtp(blocks, "NumberOfPoints=\"4\" NumberOfPolys=\"1\"",
           "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>", zlib),
       ErrorKind::Truncated, "4294967295 compressed blocks"},
      {"CorruptZlibBlock",
       vtp(not_zlib, "NumberOfPoints=\"4\" NumberOfPolys=\"1\"",
           "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>", zlib),
       ErrorKind::ParseError, "VTK: "},
      {"NotPolyData",
       "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\"></VTKFile>\n",
       ErrorKind::ParseError, "line 2: a VTK XML 'UnstructuredGrid' file, not PolyData"},
  };
}

class BadVtpFile : public ::testing::TestWithParam<BadVtp> {};

TEST_P(BadVtpFile, IsRefusedInOneLineAndSilently) {
  const BadVtp& c = GetParam();
  cagex::test::TempDir dir("cagex-vtp");
  const fs::path path = dir / (c.label + ".vtp");
  write_bytes(path, c.contents);
  testing::internal::CaptureStderr();
  try {
    const SurfaceMesh m = cagex::read_mesh(path);
    ADD_FAILURE() << "read " << m.num_vertices() << " vertices, first (" << m.V(0, 0) << " "
                  << m.V(0, 1) << " " << m.V(0, 2) << "), no error";
  } catch (const cagex::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.kind(), c.kind) << "got '" << cagex::to_string(e.kind()) << "': " << what;
    EXPECT_EQ(what.rfind(path.string() + ": ", 0), 0u)
        << "the message must start with the file: " << what;
    EXPECT_NE(what.find(c.element), std::string::npos)
        << "missing '" << c.element << "' in: " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a cagex::Error: " << e.what();
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "VTK printed on stderr";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadVtpFile, ::testing::ValuesIn(bad_vtp_files()),
                         [](const auto& info) { return info.param.label; });

// The capture lasts for the read only: afterwards VTK's own messages (here a
// writer without input) reach stderr as before.
TEST(Vtp, VtkMessagesReachStderrAgainAfterARead) {
  cagex::test::TempDir dir("cagex-vtp");
  for (const BadVtp& c : bad_vtp_files())  // one that VTK reads and refuses
    if (c.label == "CorruptZlibBlock") write_bytes(dir / "bad.vtp", c.contents);
  EXPECT_THROW(cagex::read_mesh(dir / "bad.vtp"), cagex::Error);
  testing::internal::CaptureStderr();
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->WriteToOutputStringOn();
  writer->Write();
  EXPECT_NE(testing::internal::GetCapturedStderr(), "");
}

}  // namespace
