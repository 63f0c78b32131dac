// VTK XML PolyData (.vtp) through VTK's vtkXMLPolyDataReader: the format is
// XML with inline/appended, base64 or raw, optionally compressed arrays, which
// is not worth re-implementing. This is the only translation unit of lib/core
// that includes VTK (IOXML, linked PRIVATE to cagex_mesh; no rendering).
//
// VTK's reader reports problems through error events and may still hand back
// a partial data set. Here every error or warning event is an error, and what
// was read is compared with what the file declares (points, polygons); cells
// that are not polygons (vertices, lines, strips) are refused rather than
// silently dropped.
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <climits>

#include "mesh_io_internal.h"

namespace cagex::io {
namespace {

// Collects VTK's error and warning messages instead of printing them.
class MessageCollector : public vtkCommand {
 public:
  static MessageCollector* New() { return new MessageCollector; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    std::string text = call_data ? static_cast<const char*>(call_data) : "unknown VTK error";
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    // VTK prefixes "ERROR: In file, line N\nvtkClass (0x...): "; keep the reason.
    const auto colon = text.rfind("): ");
    if (colon != std::string::npos) text = text.substr(colon + 3);
    for (char& c : text)
      if (c == '\n') c = ' ';
    if (first.empty()) first = text;
    ++count;
  }
  std::string first;
  int count = 0;
};

}  // namespace

SurfaceMesh read_vtp(const std::filesystem::path& path, const std::string& name) {
  vtkNew<vtkXMLPolyDataReader> reader;
  vtkNew<MessageCollector> messages;
  reader->AddObserver(vtkCommand::ErrorEvent, messages);
  reader->AddObserver(vtkCommand::WarningEvent, messages);
  reader->SetReaderErrorObserver(messages);
  reader->SetParserErrorObserver(messages);
  // The pipeline reports a failed request on its own object: silence it too.
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, messages);
  if (!reader->CanReadFile(path.c_str()))
    fail(ErrorKind::ParseError, name, "not a VTK XML PolyData file (no <VTKFile type=\"PolyData\">)");
  reader->SetFileName(path.c_str());
  reader->Update();
  if (messages.GetPointer()->count > 0) fail(ErrorKind::ParseError, name, "VTK: " + messages.GetPointer()->first);
  vtkPolyData* poly = reader->GetOutput();
  if (!poly) fail(ErrorKind::ParseError, name, "VTK read no data set");

  const vtkIdType declared_points = reader->GetNumberOfPoints();
  const vtkIdType declared_polys = reader->GetNumberOfPolys();
  const vtkIdType np = poly->GetNumberOfPoints();
  if (np != declared_points)
    fail(ErrorKind::Truncated, name,
         "the file declares " + std::to_string(declared_points) + " points, VTK read " + std::to_string(np));
  if (poly->GetNumberOfPolys() != declared_polys)
    fail(ErrorKind::Truncated, name,
         "the file declares " + std::to_string(declared_polys) + " polygons, VTK read " +
             std::to_string(poly->GetNumberOfPolys()));
  const vtkIdType others[3] = {poly->GetNumberOfVerts(), poly->GetNumberOfLines(), poly->GetNumberOfStrips()};
  const char* other_names[3] = {"vertex cells", "line cells", "triangle strips"};
  for (int i = 0; i < 3; ++i)
    if (others[i] > 0)
      fail(ErrorKind::ParseError, name,
           "the file has " + std::to_string(others[i]) + " " + other_names[i] +
               "; only polygon cells are read (convert them to polygons first)");
  if (np > INT_MAX) fail(ErrorKind::TooLarge, name, "more than 2^31 points");

  SurfaceMesh mesh;
  mesh.V.resize(np, 3);
  for (vtkIdType i = 0; i < np; ++i) {
    double x[3];
    poly->GetPoint(i, x);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(x[k]))
        fail(ErrorKind::NonFinite, name, "point " + std::to_string(i) + " has a non-finite coordinate");
      mesh.V(i, k) = x[k];
    }
  }
  vtkCellArray* polys = poly->GetPolys();
  mesh.reserve_faces(static_cast<std::size_t>(polys->GetNumberOfCells()),
                     static_cast<std::size_t>(polys->GetNumberOfConnectivityIds()));
  vtkNew<vtkIdList> ids;
  std::vector<int> corners;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c) {
    polys->GetCellAtId(c, ids);
    corners.clear();
    for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k) {
      const vtkIdType v = ids->GetId(k);
      if (v < 0 || v >= np)
        fail(ErrorKind::IndexOutOfRange, name,
             "face " + std::to_string(c) + " refers to point " + std::to_string(v) + ", but the file has " +
                 std::to_string(np) + " points");
      corners.push_back(static_cast<int>(v));
    }
    mesh.add_face(corners);
  }
  return mesh;
}

}  // namespace cagex::io
