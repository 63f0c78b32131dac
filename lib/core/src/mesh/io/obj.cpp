// Wavefront OBJ: a strict hand-written reader (one pass over the bytes, no
// allocation per token) and a writer with %.17g coordinates.
//
// Read: 'v x y z [w | r g b]', 'f' with 'v', 'v/vt', 'v//vn', 'v/vt/vn' corners,
// positive (1-based) and negative (relative) indices, polygons of any size,
// '#' comments, CRLF line ends. Texture coordinates and normals are counted
// only to check the indices that refer to them. Other known statements (g, o,
// s, usemtl, mtllib, l, p, vp, free-form geometry, renderer statements) are
// skipped, and so is a count header: a line of bare non-negative integers
// before the first geometry statement, as some tools write ("28388 56772 0"
// in the QMVC package's Beast.obj). Anything else is an error, so that a
// binary file named .obj is not taken for an empty mesh.
#include <algorithm>
#include <array>
#include <climits>

#include "cagex/mesh/format_support.h"

namespace cagex::io {
namespace {

struct Token {
  const char* b;
  const char* e;
  std::string_view view() const { return {b, static_cast<std::size_t>(e - b)}; }
  bool empty() const { return b == e; }
};

// Next whitespace-separated token of [p, end); advances p.
inline Token next_token(const char*& p, const char* end) {
  while (p < end && is_space(*p)) ++p;
  const char* b = p;
  while (p < end && !is_space(*p)) ++p;
  return {b, p};
}

bool skipped_statement(std::string_view k) {
  static constexpr std::array<std::string_view, 30> known = {
      "g",      "o",     "s",      "usemtl", "mtllib", "l",      "p",         "vp",        "cstype", "deg",
      "bmat",   "step",  "curv",   "curv2",  "surf",   "parm",   "trim",      "hole",      "scrv",   "sp",
      "end",    "con",   "mg",     "bevel",  "c_interp", "d_interp", "lod", "maplib", "usemap", "shadow_obj"};
  if (std::find(known.begin(), known.end(), k) != known.end()) return true;
  return k == "trace_obj" || k == "ctech" || k == "stech" || k == "call" || k == "csh";
}

// True if [p, end) holds one or more tokens, each made only of decimal digits.
bool only_unsigned_integers(const char* p, const char* end) {
  bool any = false;
  for (Token t = next_token(p, end); !t.empty(); t = next_token(p, end), any = true)
    for (const char* c = t.b; c < t.e; ++c)
      if (*c < '0' || *c > '9') return false;
  return any;
}

// An index that refers to an element defined later in the file (legal in
// practice); checked against the final count when the file is read.
struct ForwardRef {
  long line;
  int face;
  long long index;  // 1-based as written
  char what;        // 'v', 't', 'n'
};

const char* element_name(char what) {
  return what == 'v' ? "vertex" : what == 't' ? "texture coordinate" : "normal";
}

}  // namespace

SurfaceMesh read_obj(const std::string& name, const std::string& data) {
  const char* p = data.data();
  const char* const end = p + data.size();
  std::vector<double> xyz;
  xyz.reserve(data.size() / 16);  // a vertex line is rarely shorter than ~24 bytes
  SurfaceMesh mesh;
  mesh.reserve_faces(data.size() / 32, data.size() / 10);
  std::vector<int> corners;
  std::vector<ForwardRef> forward;
  long long counts[3] = {0, 0, 0};  // v, vt, vn
  long line = 0;
  bool any_statement = false;
  bool any_geometry = false;  // v, vt, vn or f seen: a count header is no longer possible

  // Resolves one OBJ index (1-based or negative) to a 0-based index.
  auto resolve = [&](long long idx, char what, int face, const Token& tok) -> long long {
    const int slot = what == 'v' ? 0 : what == 't' ? 1 : 2;
    if (idx == 0)
      fail_line(ErrorKind::IndexOutOfRange, name, line,
                "face " + std::to_string(face) + ": " + element_name(what) +
                    " index 0 in " + quote(tok.view()) + " (OBJ indices start at 1)");
    if (idx < 0) {
      const long long r = counts[slot] + idx;
      if (r < 0)
        fail_line(ErrorKind::IndexOutOfRange, name, line,
                  "face " + std::to_string(face) + ": relative " + element_name(what) + " index " +
                      std::to_string(idx) + " in " + quote(tok.view()) + ", but only " +
                      std::to_string(counts[slot]) + " are defined before this line");
      return r;
    }
    if (idx > counts[slot]) forward.push_back({line, face, idx, what});
    return idx - 1;
  };

  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!eol) eol = end;
    const char* q = p;
    p = eol < end ? eol + 1 : end;
    // A comment runs to the end of the line.
    const char* hash = static_cast<const char*>(std::memchr(q, '#', static_cast<std::size_t>(eol - q)));
    const char* le = hash ? hash : eol;
    const Token key = next_token(q, le);
    if (key.empty()) continue;
    const std::string_view k = key.view();
    if (k == "v" || k == "vt" || k == "vn" || k == "f" || k == "fo") any_geometry = true;

    if (k == "v") {
      any_statement = true;
      double c[3];
      for (int i = 0; i < 3; ++i) {
        const Token t = next_token(q, le);
        if (t.empty())
          fail_line(ErrorKind::ParseError, name, line,
                    "vertex " + std::to_string(counts[0]) + " has " + std::to_string(i) +
                        " coordinates, 3 are needed");
        if (!parse_double(t.b, t.e, c[i]))
          fail_line(ErrorKind::ParseError, name, line,
                    "vertex " + std::to_string(counts[0]) + ": " + quote(t.view()) + " is not a number");
        if (!std::isfinite(c[i]))
          fail_line(ErrorKind::NonFinite, name, line,
                    "vertex " + std::to_string(counts[0]) + " has a non-finite coordinate " + quote(t.view()));
      }
      // Optional w or r g b: must be numbers, ignored.
      for (Token t = next_token(q, le); !t.empty(); t = next_token(q, le)) {
        double extra;
        if (!parse_double(t.b, t.e, extra))
          fail_line(ErrorKind::ParseError, name, line,
                    "vertex " + std::to_string(counts[0]) + ": " + quote(t.view()) + " is not a number");
      }
      xyz.insert(xyz.end(), c, c + 3);
      if (++counts[0] > INT_MAX) fail_line(ErrorKind::TooLarge, name, line, "more than 2^31 vertices");
    } else if (k == "vt" || k == "vn") {
      any_statement = true;
      const int slot = k == "vt" ? 1 : 2;
      int values = 0;
      for (Token t = next_token(q, le); !t.empty(); t = next_token(q, le), ++values) {
        double v;
        if (!parse_double(t.b, t.e, v))
          fail_line(ErrorKind::ParseError, name, line, std::string(k) + ": " + quote(t.view()) + " is not a number");
      }
      if (values == 0 || (slot == 2 && values != 3))
        fail_line(ErrorKind::ParseError, name, line,
                  std::string(k) + " has " + std::to_string(values) + " values");
      ++counts[slot];
    } else if (k == "f" || k == "fo") {
      any_statement = true;
      const int face = mesh.num_faces();
      corners.clear();
      for (Token t = next_token(q, le); !t.empty(); t = next_token(q, le)) {
        // v | v/vt | v//vn | v/vt/vn
        const char* s = t.b;
        long long idx[3] = {0, 0, 0};
        bool present[3] = {true, false, false};
        auto bad = [&]() {
          fail_line(ErrorKind::ParseError, name, line,
                    "face " + std::to_string(face) + ": " + quote(t.view()) +
                        " is not a vertex reference (v, v/vt, v//vn or v/vt/vn)");
        };
        for (int part = 0; part < 3; ++part) {
          if (part > 0) {
            if (s == t.e) break;
            if (*s != '/') bad();
            ++s;
            if (part == 1 && s < t.e && *s == '/') continue;  // v//vn: no vt
          }
          auto r = std::from_chars(s, t.e, idx[part]);
          if (r.ec != std::errc() || r.ptr == s) bad();
          present[part] = true;
          s = r.ptr;
        }
        if (s != t.e) bad();
        const long long v = resolve(idx[0], 'v', face, t);
        if (present[1]) resolve(idx[1], 't', face, t);
        if (present[2]) resolve(idx[2], 'n', face, t);
        corners.push_back(static_cast<int>(std::min<long long>(v, INT_MAX)));
      }
      if (corners.size() < 3)
        fail_line(ErrorKind::DegenerateFace, name, line,
                  "face " + std::to_string(face) + " has " + std::to_string(corners.size()) +
                      " vertices, at least 3 are needed");
      mesh.add_face(corners);
    } else if (skipped_statement(k)) {
      any_statement = true;
    } else if (!any_geometry && only_unsigned_integers(key.b, le)) {
      // A count header ("nv nf ne"): not checked, the statements are counted.
    } else {
      fail_line(ErrorKind::ParseError, name, line,
                "unknown statement " + quote(k) + " (is this an OBJ file?)");
    }
  }

  if (!any_statement) fail(ErrorKind::EmptyFile, name, "no vertices and no faces (only comments or white space)");
  for (const ForwardRef& r : forward) {
    const int slot = r.what == 'v' ? 0 : r.what == 't' ? 1 : 2;
    if (r.index > counts[slot])
      fail_line(ErrorKind::IndexOutOfRange, name, r.line,
                "face " + std::to_string(r.face) + " refers to " + element_name(r.what) + " " +
                    std::to_string(r.index) + ", but the file has " + std::to_string(counts[slot]) + " " +
                    (r.what == 'v' ? "vertices" : r.what == 't' ? "texture coordinates" : "normals"));
  }
  set_positions(mesh, xyz);
  return mesh;
}

void write_obj(std::string& out, const SurfaceMesh& mesh) {
  out.reserve(static_cast<std::size_t>(mesh.num_vertices()) * 64 + mesh.num_corners() * 8);
  out += "# written by Cage Explorer\n";
  for (int i = 0; i < mesh.num_vertices(); ++i) {
    out += "v";
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_double(out, mesh.V(i, k));
    }
    out += '\n';
  }
  for (int f = 0; f < mesh.num_faces(); ++f) {
    out += 'f';
    for (int v : mesh.face(f)) {
      out += ' ';
      append_int(out, v + 1);
    }
    out += '\n';
  }
}

}  // namespace cagex::io
