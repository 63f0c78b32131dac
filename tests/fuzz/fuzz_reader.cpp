// libFuzzer harness of one reader, chosen at compile time by
// CAGEX_FUZZ_FORMAT (obj, off, ply, stl, om, vtp, project, cage). A reader may
// refuse its input only with a cagex::Error; any other exception, a crash, a
// sanitizer report, a leak or a timeout is a finding (RELIABILITY.md).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/format_support.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "cagex/pipeline/project.h"
#include "cagex/vtk/formats.h"

#define CAGEX_STR2(x) #x
#define CAGEX_STR(x) CAGEX_STR2(x)

namespace {

const std::string kFormat = CAGEX_STR(CAGEX_FUZZ_FORMAT);

// The readers that take a path (VTK reads the file itself; projects and cage
// files are named by path) get the bytes through a file in /dev/shm.
std::filesystem::path scratch_file(const std::string& extension) {
  const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  return dir / ("cagex-fuzz-" + std::to_string(::getpid()) + extension);
}

void write_file(const std::filesystem::path& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) std::abort();
  std::fclose(f);
}

void read(const std::string& bytes) {
  using namespace cagex;
  const std::string name = "fuzz." + kFormat;
  const bool in_memory = kFormat == "obj" || kFormat == "off" || kFormat == "ply" || kFormat == "stl" || kFormat == "om";
  if (in_memory) {
    SurfaceMesh mesh;
    if (kFormat == "obj") mesh = io::read_obj(name, bytes);
    else if (kFormat == "off") mesh = io::read_off(name, bytes);
    else if (kFormat == "ply") mesh = io::read_ply(name, bytes);
    else if (kFormat == "stl") mesh = io::read_stl(name, bytes);
    else mesh = io::read_om(name, bytes);
    io::check_faces(mesh, name);  // as read_mesh does after every reader
    (void)validate(mesh);
    return;
  }
  const std::filesystem::path path =
      scratch_file(kFormat == "vtp" ? ".vtp" : kFormat == "project" ? ".json" : ".obj");
  write_file(path, bytes);
  try {
    if (kFormat == "vtp") (void)validate(read_mesh(path));
    else if (kFormat == "project") (void)read_project(path);
    else if (kFormat == "cage") (void)read_cage_file(path, nullptr);
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::filesystem::remove(path);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  cagex::vtk::register_formats();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    read(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const cagex::Error&) {
    // A refusal with the file, the element and the reason: the expected outcome.
  }
  return 0;
}
