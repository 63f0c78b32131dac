// read_mesh / write_mesh: checks on the path, dispatch by extension, atomic
// writes, and the checks shared by every format.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <mutex>
#include <random>
#include <system_error>
#include <utility>

#include "cagex/mesh/format_support.h"

namespace cagex {
namespace io {

void fail(ErrorKind kind, const std::string& file, const std::string& what) {
  throw Error(kind, file + ": " + what);
}

void fail_line(ErrorKind kind, const std::string& file, long line, const std::string& what) {
  throw Error(kind, file + ": line " + std::to_string(line) + ": " + what);
}

std::string quote(std::string_view token) {
  std::string s = "'";
  const std::size_t n = std::min<std::size_t>(token.size(), 32);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      s += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      s += buf;
    }
  }
  if (token.size() > n) s += "...";
  return s + "'";
}

void check_readable(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail(ErrorKind::FileNotFound, name, "no such file");
  if (std::filesystem::is_directory(status)) fail(ErrorKind::NotAFile, name, "is a directory, not a mesh file");
  if (!std::filesystem::is_regular_file(status)) fail(ErrorKind::NotAFile, name, "is not a regular file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec) fail(ErrorKind::EmptyFile, name, "file is empty (0 bytes)");
}

std::string load_file(const std::filesystem::path& path, const std::string& name) {
  check_readable(path, name);
  // Opened without blocking and checked again on the open file: should the
  // path become a FIFO or a device after check_readable, open() does not
  // wait for a writer and the read does not run forever.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(ErrorKind::IoError, name, std::string("cannot open: ") + std::strerror(errno));
  struct stat st;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    fail(ErrorKind::NotAFile, name, "is not a regular file");
  }
  std::string data;
  data.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  ssize_t got;
  while ((got = ::read(fd, buf, sizeof buf)) != 0) {
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int err = errno;
      ::close(fd);
      fail(ErrorKind::IoError, name, std::string("read error: ") + std::strerror(err));
    }
    data.append(buf, static_cast<std::size_t>(got));
  }
  ::close(fd);
  if (data.empty()) fail(ErrorKind::EmptyFile, name, "file is empty (0 bytes)");
  return data;
}

void set_positions(SurfaceMesh& mesh, const std::vector<double>& xyz) {
  const Eigen::Index n = static_cast<Eigen::Index>(xyz.size() / 3);
  mesh.V.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) mesh.V(i, k) = xyz[3 * i + k];
}

void check_faces(const SurfaceMesh& mesh, const std::string& file) {
  if (mesh.num_faces() == 0)
    fail(ErrorKind::NoFaces, file,
         "no faces (" + std::to_string(mesh.num_vertices()) + " vertices and 0 faces: a point cloud is not a surface mesh)");
  const int nv = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef r = mesh.face(f);
    if (r.size < 3)
      fail(ErrorKind::DegenerateFace, file,
           "face " + std::to_string(f) + " has " + std::to_string(r.size) + " vertices, at least 3 are needed");
    for (int v : r)
      if (v < 0 || v >= nv)
        fail(ErrorKind::IndexOutOfRange, file,
             "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + ", but the file has " +
                 std::to_string(nv) + " vertices");
  }
}

void append_ascii_body(std::string& out, const SurfaceMesh& mesh) {
  out.reserve(out.size() + static_cast<std::size_t>(mesh.num_vertices()) * 64 +
              static_cast<std::size_t>(mesh.num_corners()) * 8);
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k) out += ' ';
      append_double(out, mesh.V(i, k));
    }
    out += '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    append_int(out, mesh.face_size(f));
    for (int v : mesh.face(f)) {
      out += ' ';
      append_int(out, v);
    }
    out += '\n';
  }
}

void check_writable(const SurfaceMesh& mesh, const std::string& file) {
  for (int i = 0; i < mesh.num_vertices(); ++i)
    if (!mesh.V.row(i).allFinite())
      fail(ErrorKind::NonFinite, file, "cannot write vertex " + std::to_string(i) + ": non-finite coordinate");
  const int nv = mesh.num_vertices();
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef r = mesh.face(f);
    if (r.size < 3)
      fail(ErrorKind::DegenerateFace, file,
           "cannot write face " + std::to_string(f) + ": it has " + std::to_string(r.size) + " vertices");
    for (int v : r)
      if (v < 0 || v >= nv)
        fail(ErrorKind::IndexOutOfRange, file,
             "cannot write face " + std::to_string(f) + ": it refers to vertex " + std::to_string(v) +
                 ", but the mesh has " + std::to_string(nv) + " vertices");
  }
}

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace
}  // namespace io

namespace {

struct Reader {
  std::string extension;  // lower case, with the dot
  MeshReader read;
};

std::mutex& readers_mutex() {
  static std::mutex m;
  return m;
}

// The core's own formats, then those registered by other libraries.
std::vector<Reader>& readers() {
  static std::vector<Reader> table = {
      {".obj", [](const std::filesystem::path&, const std::string& name, std::string data) {
         return io::read_obj(name, data);
       }},
      {".off", [](const std::filesystem::path&, const std::string& name, std::string data) {
         return io::read_off(name, data);
       }},
      {".ply", [](const std::filesystem::path&, const std::string& name, std::string data) {
         return io::read_ply(name, data);
       }},
      {".stl", [](const std::filesystem::path&, const std::string& name, std::string data) {
         return io::read_stl(name, data);
       }},
      {".om", [](const std::filesystem::path&, const std::string& name, std::string data) {
         return io::read_om(name, data);
       }},
  };
  return table;
}

std::string extension_list(const std::vector<std::string>& extensions) {
  std::string out;
  for (const std::string& e : extensions) out += (out.empty() ? "" : " ") + e;
  return out;
}

}  // namespace

void register_mesh_reader(const std::string& extension, MeshReader reader) {
  std::string ext = extension;
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext.size() < 2 || ext[0] != '.' || !reader)
    throw Error(ErrorKind::InvalidArgument, "register_mesh_reader: '" + extension + "' is not an extension like .vtp");
  std::lock_guard<std::mutex> lock(readers_mutex());
  for (Reader& r : readers())
    if (r.extension == ext) {
      r.read = std::move(reader);
      return;
    }
  readers().push_back({ext, std::move(reader)});
}

std::vector<std::string> readable_extensions() {
  std::lock_guard<std::mutex> lock(readers_mutex());
  std::vector<std::string> out;
  for (const Reader& r : readers()) out.push_back(r.extension);
  return out;
}

SurfaceMesh read_mesh(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string ext = io::lower_extension(path);
  MeshReader read;
  {
    std::lock_guard<std::mutex> lock(readers_mutex());
    for (const Reader& r : readers())
      if (r.extension == ext) read = r.read;
  }
  if (!read) {
    // A missing file or a folder is reported as such, whatever its extension.
    io::check_readable(path, name);
    io::fail(ErrorKind::UnknownFormat, name,
             "unknown extension " + io::quote(ext.empty() ? std::string("(none)") : ext) + " (readable: " +
                 extension_list(readable_extensions()) + ")");
  }
  SurfaceMesh mesh = read(path, name, io::load_file(path, name));
  io::check_faces(mesh, name);
  return mesh;
}

void write_mesh(const std::filesystem::path& path, const SurfaceMesh& mesh, const WriteOptions& options) {
  const std::string name = path.string();
  const std::string ext = io::lower_extension(path);
  std::string out;
  if (ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl" || ext == ".om") {
    io::check_writable(mesh, name);
    if (ext == ".obj") io::write_obj(out, mesh);
    else if (ext == ".off") io::write_off(out, mesh);
    else if (ext == ".ply") io::write_ply(out, mesh, options.binary);
    else if (ext == ".om") io::write_om(out, mesh, name);
    else io::write_stl(out, mesh, options.binary);
  } else {
    io::fail(ErrorKind::UnknownFormat, name,
             "cannot write extension " + io::quote(ext.empty() ? std::string("(none)") : ext) +
                 " (writable: .obj .off .ply .stl .om)");
  }

  // Atomic: a temporary file beside the target, then rename over it.
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::random_device rd;
  const std::filesystem::path tmp =
      dir / ("." + path.filename().string() + ".tmp-" + std::to_string(rd()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) io::fail(ErrorKind::IoError, name, std::string("cannot create a file in ") + dir.string() + ": " + std::strerror(errno));
  const bool ok = std::fwrite(out.data(), 1, out.size(), f) == out.size();
  const bool closed = std::fclose(f) == 0;
  std::error_code ec;
  if (!ok || !closed) {
    std::filesystem::remove(tmp, ec);
    io::fail(ErrorKind::IoError, name, "write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ec2;
    std::filesystem::remove(tmp, ec2);
    io::fail(ErrorKind::IoError, name, "cannot replace the file: " + ec.message());
  }
}

}  // namespace cagex
