// Reading and writing surface meshes. Formats by extension (case-insensitive):
// read  .obj .off .ply (ASCII and binary) .stl (ASCII and binary) .om, and
//       what other libraries register (lib/vtk: .vtp, see cagex/vtk/formats.h)
// write .obj .off .ply .stl .om
// Every failure throws cagex::Error naming the file, the element and the reason.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex {

SurfaceMesh read_mesh(const std::filesystem::path& path);

// A reader for one extension: the path, the file as named in messages, and
// its bytes (already checked: a regular, non-empty file). It throws
// cagex::Error naming the file, the element and the reason; read_mesh then
// checks the faces as for every format (cagex/mesh/format_support.h has the
// helpers the core's readers use).
using MeshReader =
    std::function<SurfaceMesh(const std::filesystem::path& path, const std::string& name, std::string data)>;
// Adds (or replaces) the reader of an extension such as ".vtp" (case-insensitive).
void register_mesh_reader(const std::string& extension, MeshReader reader);
// ".obj", ".off", ... in the order read_mesh tries them.
std::vector<std::string> readable_extensions();

struct WriteOptions {
  bool binary = false;  // PLY and STL: binary little-endian instead of ASCII
};
// Writes atomically (temporary file in the same folder, then rename).
void write_mesh(const std::filesystem::path& path, const SurfaceMesh& mesh,
                const WriteOptions& options = {});

}  // namespace cagex
