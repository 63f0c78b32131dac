// Reading and writing surface meshes. Formats by extension (case-insensitive):
// read  .obj .off .ply (ASCII and binary) .stl (ASCII and binary) .vtp
// write .obj .off .ply .stl
// Every failure throws cagex::Error naming the file, the element and the reason.
#pragma once

#include <filesystem>
#include <string>

#include "cagex/mesh.h"

namespace cagex {

SurfaceMesh read_mesh(const std::filesystem::path& path);

struct WriteOptions {
  bool binary = false;  // PLY and STL: binary little-endian instead of ASCII
};
// Writes atomically (temporary file in the same folder, then rename).
void write_mesh(const std::filesystem::path& path, const SurfaceMesh& mesh,
                const WriteOptions& options = {});

}  // namespace cagex
