// STL, ASCII and binary: a strict hand-written reader and a writer.
//
// STL stores a soup of triangles; the reader welds corners with exactly the
// same position (bit-equal after -0 == +0) into one vertex, numbered in order
// of first appearance. STL is triangles only: the writer fan-triangulates
// polygon faces (so a quad mesh comes back as triangles), and binary STL
// stores float32, so positions lose precision beyond ~1e-7 relative.
//
// Binary is recognised by its size (84 + 50 * count bytes); ASCII by the
// leading keyword 'solid' and text bytes (some binary files also begin with
// 'solid' in their 80-byte header).
#include <array>
#include <cstdint>
#include <unordered_map>

#include "cagex/mesh/format_support.h"

namespace cagex::io {
namespace {

struct PositionHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double c : p) {
      std::uint64_t b;
      std::memcpy(&b, &c, 8);
      h ^= b + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    }
    return static_cast<std::size_t>(h);
  }
};

// Welds triangle corners by exact position.
class Welder {
 public:
  explicit Welder(std::size_t triangles) {
    index_.reserve(triangles);
    xyz_.reserve(triangles * 3 / 2);
  }
  int add(double x, double y, double z) {
    // +0.0 turns -0.0 into +0.0: the same point.
    const std::array<double, 3> key{x + 0.0, y + 0.0, z + 0.0};
    auto [it, inserted] = index_.emplace(key, static_cast<int>(xyz_.size() / 3));
    if (inserted) xyz_.insert(xyz_.end(), key.begin(), key.end());
    return it->second;
  }
  const std::vector<double>& xyz() const { return xyz_; }

 private:
  std::unordered_map<std::array<double, 3>, int, PositionHash> index_;
  std::vector<double> xyz_;
};

bool looks_like_text(const std::string& data) {
  const std::size_t n = std::min<std::size_t>(data.size(), 4096);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    if (c < 0x09 || (c > 0x0d && c < 0x20) || c == 0x7f) return false;
  }
  return true;
}

SurfaceMesh read_binary_stl(const std::string& name, const std::string& data, std::uint32_t count) {
  const bool little = [] {
    const std::uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
  }();
  auto load_float = [&](const char* p) {
    unsigned char b[4];
    std::memcpy(b, p, 4);
    if (!little) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
    float v;
    std::memcpy(&v, b, 4);
    return static_cast<double>(v);
  };
  SurfaceMesh mesh;
  mesh.reserve_faces(count, 3 * static_cast<std::size_t>(count));
  Welder weld(count);
  const char* p = data.data() + 84;
  for (std::uint32_t t = 0; t < count; ++t, p += 50) {
    int c[3];
    for (int k = 0; k < 3; ++k) {
      const char* q = p + 12 + 12 * k;
      const double x = load_float(q), y = load_float(q + 4), z = load_float(q + 8);
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        fail(ErrorKind::NonFinite, name,
             "triangle " + std::to_string(t) + ": corner " + std::to_string(k) + " has a non-finite coordinate");
      c[k] = weld.add(x, y, z);
    }
    mesh.add_face(c, 3);
  }
  set_positions(mesh, weld.xyz());
  return mesh;
}

SurfaceMesh read_ascii_stl(const std::string& name, const std::string& data) {
  const char* p = data.data();
  const char* const end = p + data.size();
  long line = 1;
  std::string_view tok;
  auto next = [&]() {
    while (p < end && (is_space(*p) || *p == '\n')) {
      if (*p == '\n') ++line;
      ++p;
    }
    const char* b = p;
    while (p < end && !is_space(*p) && *p != '\n') ++p;
    tok = std::string_view(b, static_cast<std::size_t>(p - b));
    return !tok.empty();
  };
  auto skip_line = [&]() {
    while (p < end && *p != '\n') ++p;
  };
  auto expect = [&](std::string_view word, int face) {
    if (!next())
      fail_line(ErrorKind::Truncated, name, line,
                "facet " + std::to_string(face) + ": the file ends where " + quote(word) + " was expected");
    if (tok != word)
      fail_line(ErrorKind::ParseError, name, line,
                "facet " + std::to_string(face) + ": expected " + quote(word) + ", found " + quote(tok));
  };
  auto number = [&](int face, const char* what) {
    if (!next())
      fail_line(ErrorKind::Truncated, name, line,
                "facet " + std::to_string(face) + ": the file ends inside the " + what);
    double v;
    if (!parse_double(tok.data(), tok.data() + tok.size(), v))
      fail_line(ErrorKind::ParseError, name, line,
                "facet " + std::to_string(face) + ": " + what + ": " + quote(tok) + " is not a number");
    return v;
  };

  SurfaceMesh mesh;
  Welder weld(data.size() / 200);
  bool in_solid = false;
  int face = 0;
  while (next()) {
    if (!in_solid) {
      if (tok != "solid")
        fail_line(ErrorKind::ParseError, name, line, "expected 'solid', found " + quote(tok));
      skip_line();  // the solid's name
      in_solid = true;
      continue;
    }
    if (tok == "endsolid") {
      skip_line();
      in_solid = false;
      continue;
    }
    if (tok != "facet")
      fail_line(ErrorKind::ParseError, name, line,
                "facet " + std::to_string(face) + ": expected 'facet' or 'endsolid', found " + quote(tok));
    expect("normal", face);
    for (int k = 0; k < 3; ++k) number(face, "normal");  // recomputed by users; not checked
    expect("outer", face);
    expect("loop", face);
    int c[3];
    for (int k = 0; k < 3; ++k) {
      expect("vertex", face);
      double x[3];
      for (int i = 0; i < 3; ++i) {
        x[i] = number(face, "vertex");
        if (!std::isfinite(x[i]))
          fail_line(ErrorKind::NonFinite, name, line,
                    "facet " + std::to_string(face) + ": vertex " + std::to_string(k) +
                        " has a non-finite coordinate " + quote(tok));
      }
      c[k] = weld.add(x[0], x[1], x[2]);
    }
    if (!next())
      fail_line(ErrorKind::Truncated, name, line, "facet " + std::to_string(face) + ": the file ends before 'endloop'");
    if (tok == "vertex")
      fail_line(ErrorKind::ParseError, name, line,
                "facet " + std::to_string(face) + " has more than 3 vertices (STL facets are triangles)");
    if (tok != "endloop")
      fail_line(ErrorKind::ParseError, name, line,
                "facet " + std::to_string(face) + ": expected 'endloop', found " + quote(tok));
    expect("endfacet", face);
    mesh.add_face(c, 3);
    ++face;
  }
  if (in_solid) fail_line(ErrorKind::Truncated, name, line, "the file ends before 'endsolid'");
  set_positions(mesh, weld.xyz());
  return mesh;
}

}  // namespace

SurfaceMesh read_stl(const std::string& name, const std::string& data) {
  std::size_t first = 0;
  while (first < data.size() && (is_space(data[first]) || data[first] == '\n')) ++first;
  if (first == data.size()) fail(ErrorKind::EmptyFile, name, "nothing but white space");
  const bool solid = data.compare(first, 5, "solid") == 0;
  if (data.size() >= 84) {
    std::uint32_t count;
    const unsigned char* b = reinterpret_cast<const unsigned char*>(data.data() + 80);
    count = static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
            static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
    const unsigned long long expected = 84ull + 50ull * count;
    if (expected == data.size()) return read_binary_stl(name, data, count);
    if (!(solid && looks_like_text(data))) {
      if (expected > data.size())
        fail(ErrorKind::Truncated, name,
             "binary STL declares " + std::to_string(count) + " triangles (" + std::to_string(expected) +
                 " bytes), but the file has " + std::to_string(data.size()) + " bytes; triangle " +
                 std::to_string((data.size() - 84) / 50) + " is cut off");
      fail(ErrorKind::ParseError, name,
           "binary STL declares " + std::to_string(count) + " triangles (" + std::to_string(expected) +
               " bytes), but the file has " + std::to_string(data.size()) + " bytes");
    }
  } else if (!solid) {
    fail(ErrorKind::Truncated, name,
         "neither ASCII STL (no 'solid') nor binary STL (" + std::to_string(data.size()) +
             " bytes, shorter than the 84-byte header)");
  }
  return read_ascii_stl(name, data);
}

namespace {

// Unit normal of a triangle from float-rounded corners, so that writing the
// mesh read back from a binary STL reproduces the same bytes.
std::array<double, 3> facet_normal(const SurfaceMesh& mesh, int a, int b, int c, bool as_float) {
  auto pos = [&](int v, int k) {
    const double x = mesh.V(v, k);
    return as_float ? static_cast<double>(static_cast<float>(x)) : x;
  };
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) e1[k] = pos(b, k) - pos(a, k), e2[k] = pos(c, k) - pos(a, k);
  std::array<double, 3> n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0 && std::isfinite(len))
    for (double& x : n) x /= len;
  else
    n = {0, 0, 0};
  return n;
}

}  // namespace

void write_stl(std::string& out, const SurfaceMesh& mesh, bool binary) {
  const Eigen::MatrixX3i T = triangulate(mesh);
  if (!binary) {
    out.reserve(static_cast<std::size_t>(T.rows()) * 300);
    out += "solid cagex\n";
    for (Eigen::Index t = 0; t < T.rows(); ++t) {
      const auto n = facet_normal(mesh, T(t, 0), T(t, 1), T(t, 2), false);
      out += "  facet normal ";
      for (int k = 0; k < 3; ++k) {
        if (k) out += ' ';
        append_double(out, n[k]);
      }
      out += "\n    outer loop\n";
      for (int c = 0; c < 3; ++c) {
        out += "      vertex";
        for (int k = 0; k < 3; ++k) {
          out += ' ';
          append_double(out, mesh.V(T(t, c), k));
        }
        out += '\n';
      }
      out += "    endloop\n  endfacet\n";
    }
    out += "endsolid cagex\n";
    return;
  }
  const bool little = [] {
    const std::uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
  }();
  auto put = [&](auto value) {
    unsigned char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    if (!little)
      for (std::size_t i = 0; i < sizeof(value) / 2; ++i) std::swap(b[i], b[sizeof(value) - 1 - i]);
    out.append(reinterpret_cast<const char*>(b), sizeof(value));
  };
  std::string header = "binary STL written by Cage Explorer";
  header.resize(80, ' ');
  out.reserve(84 + static_cast<std::size_t>(T.rows()) * 50);
  out += header;
  put(static_cast<std::uint32_t>(T.rows()));
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    const auto n = facet_normal(mesh, T(t, 0), T(t, 1), T(t, 2), true);
    for (double x : n) put(static_cast<float>(x));
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) put(static_cast<float>(mesh.V(T(t, c), k)));
    put(static_cast<std::uint16_t>(0));
  }
}

}  // namespace cagex::io
