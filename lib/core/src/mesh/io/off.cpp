// OFF (Geomview Object File Format), ASCII: a strict hand-written reader and
// a writer with %.17g coordinates.
//
// Read: optional header keyword [ST][C][N]OFF, then "nv nf ne" (on the same
// line or the next), nv vertex lines "x y z [extra numbers: normal, colour,
// texture]" and nf face lines "n i_1 .. i_n [colour]". '#' starts a comment.
// The counts are checked against the file size before anything is allocated.
// Not supported (an error, not a silent misreading): 4OFF, nOFF, binary OFF.
#include <climits>

#include "cagex/mesh/format_support.h"

namespace cagex::io {
namespace {

// Non-blank lines with comments removed, numbered from 1.
class LineReader {
 public:
  explicit LineReader(const std::string& data) : p_(data.data()), end_(data.data() + data.size()) {}
  // The next line with content: [b, e). False at the end of the file.
  bool next(const char*& b, const char*& e) {
    while (p_ < end_) {
      ++line_;
      const char* eol = static_cast<const char*>(std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_)));
      if (!eol) eol = end_;
      b = p_;
      p_ = eol < end_ ? eol + 1 : end_;
      const char* hash = static_cast<const char*>(std::memchr(b, '#', static_cast<std::size_t>(eol - b)));
      e = hash ? hash : eol;
      while (b < e && is_space(*b)) ++b;
      while (e > b && is_space(e[-1])) --e;
      if (b < e) return true;
    }
    return false;
  }
  long line() const { return line_; }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

 private:
  const char* p_;
  const char* end_;
  long line_ = 0;
};

inline bool token(const char*& p, const char* e, const char*& tb, const char*& te) {
  while (p < e && is_space(*p)) ++p;
  tb = p;
  while (p < e && !is_space(*p)) ++p;
  te = p;
  return tb < te;
}

}  // namespace

SurfaceMesh read_off(const std::string& name, const std::string& data) {
  LineReader lines(data);
  const char *b, *e, *tb, *te;
  if (!lines.next(b, e)) fail(ErrorKind::EmptyFile, name, "nothing but comments or white space");

  // Header keyword (optional) and its variants.
  bool has_normals = false, has_colours = false, has_texture = false;
  const char* p = b;
  token(p, e, tb, te);
  std::string_view head(tb, static_cast<std::size_t>(te - tb));
  if (head.size() >= 3 && head.substr(head.size() - 3) == "OFF") {
    std::string_view prefix = head.substr(0, head.size() - 3);
    if (prefix.substr(0, 2) == "ST") has_texture = true, prefix.remove_prefix(2);
    if (!prefix.empty() && prefix[0] == 'C') has_colours = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix[0] == 'N') has_normals = true, prefix.remove_prefix(1);
    if (!prefix.empty())
      fail_line(ErrorKind::ParseError, name, lines.line(),
                "OFF variant " + quote(head) + " is not supported (3D [ST][C][N]OFF only)");
    if (token(p, e, tb, te)) {
      if (std::string_view(tb, static_cast<std::size_t>(te - tb)) == "BINARY")
        fail_line(ErrorKind::ParseError, name, lines.line(), "binary OFF is not supported");
      p = tb;  // counts on the header line
    } else if (!lines.next(b, e)) {
      fail(ErrorKind::Truncated, name, "file ends after the OFF header, before the element counts");
    } else {
      p = b;
    }
  } else {
    p = b;  // no keyword: the counts come first
  }
  (void)has_normals, (void)has_colours, (void)has_texture;  // extra per-vertex numbers are skipped

  unsigned long long count[3] = {0, 0, 0};
  const char* names[3] = {"vertex", "face", "edge"};
  for (int i = 0; i < 3; ++i) {
    if (!token(p, e, tb, te)) {
      if (i == 2) break;  // the edge count is often left out
      fail_line(ErrorKind::ParseError, name, lines.line(),
                std::string("the header has no ") + names[i] + " count (expected 'nv nf ne')");
    }
    if (!parse_int(tb, te, count[i]))
      fail_line(ErrorKind::ParseError, name, lines.line(),
                std::string(names[i]) + " count " + quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) +
                    " is not a non-negative integer");
  }
  if (token(p, e, tb, te))
    fail_line(ErrorKind::ParseError, name, lines.line(),
              "unexpected " + quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " after the counts");

  // Fail fast on impossible counts: a vertex line takes at least 6 bytes
  // ("0 0 0\n"), a face line at least 8 ("3 0 1 2\n"). A file a little
  // short of that is read until it ends (Truncated, naming the element); one
  // that claims far more than it can hold is refused before any allocation,
  // which is so bounded by a few times the file size.
  const unsigned long long nv = count[0], nf = count[1];
  const unsigned long long avail = 2 * lines.remaining() + 4096;
  if (nv > avail || nf > avail || nv * 6 + nf * 8 > avail)
    fail_line(ErrorKind::TooLarge, name, lines.line(),
              "the header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                  " faces, but the " + std::to_string(data.size()) + "-byte file cannot hold them");
  if (nv > static_cast<unsigned long long>(INT_MAX))
    fail_line(ErrorKind::TooLarge, name, lines.line(), "more than 2^31 vertices");

  SurfaceMesh mesh;
  std::vector<double> xyz(3 * nv);
  for (unsigned long long v = 0; v < nv; ++v) {
    if (!lines.next(b, e))
      fail(ErrorKind::Truncated, name,
           "file ends after " + std::to_string(v) + " of the " + std::to_string(nv) + " declared vertices");
    p = b;
    for (int k = 0; k < 3; ++k) {
      if (!token(p, e, tb, te))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "vertex " + std::to_string(v) + " has " + std::to_string(k) + " coordinates, 3 are needed");
      double& c = xyz[3 * v + k];
      if (!parse_double(tb, te, c))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "vertex " + std::to_string(v) + ": " +
                      quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " is not a number");
      if (!std::isfinite(c))
        fail_line(ErrorKind::NonFinite, name, lines.line(),
                  "vertex " + std::to_string(v) + " has a non-finite coordinate " +
                      quote(std::string_view(tb, static_cast<std::size_t>(te - tb))));
    }
    while (token(p, e, tb, te)) {
      double extra;
      if (!parse_double(tb, te, extra))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "vertex " + std::to_string(v) + ": " +
                      quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " is not a number");
    }
  }

  mesh.reserve_faces(nf, 3 * nf);
  std::vector<int> corners;
  for (unsigned long long f = 0; f < nf; ++f) {
    if (!lines.next(b, e))
      fail(ErrorKind::Truncated, name,
           "file ends after " + std::to_string(f) + " of the " + std::to_string(nf) + " declared faces");
    p = b;
    long long n = 0;
    token(p, e, tb, te);
    if (!parse_int(tb, te, n) || n < 0)
      fail_line(ErrorKind::ParseError, name, lines.line(),
                "face " + std::to_string(f) + ": vertex count " +
                    quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " is not a non-negative integer");
    if (n < 3)
      fail_line(ErrorKind::DegenerateFace, name, lines.line(),
                "face " + std::to_string(f) + " has " + std::to_string(n) + " vertices, at least 3 are needed");
    corners.clear();
    for (long long k = 0; k < n; ++k) {
      long long idx;
      if (!token(p, e, tb, te))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "face " + std::to_string(f) + " declares " + std::to_string(n) + " vertices but lists " +
                      std::to_string(k));
      if (!parse_int(tb, te, idx))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "face " + std::to_string(f) + ": " +
                      quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " is not a vertex index");
      if (idx < 0 || static_cast<unsigned long long>(idx) >= nv)
        fail_line(ErrorKind::IndexOutOfRange, name, lines.line(),
                  "face " + std::to_string(f) + " refers to vertex " + std::to_string(idx) +
                      ", but the file has " + std::to_string(nv) + " vertices");
      corners.push_back(static_cast<int>(idx));
    }
    while (token(p, e, tb, te)) {  // optional colour
      double extra;
      if (!parse_double(tb, te, extra))
        fail_line(ErrorKind::ParseError, name, lines.line(),
                  "face " + std::to_string(f) + ": " +
                      quote(std::string_view(tb, static_cast<std::size_t>(te - tb))) + " is not a number");
    }
    mesh.add_face(corners);
  }
  if (lines.next(b, e))
    fail_line(ErrorKind::ParseError, name, lines.line(),
              "content after the " + std::to_string(nf) + " declared faces (wrong counts in the header?)");
  set_positions(mesh, xyz);
  return mesh;
}

void write_off(std::string& out, const SurfaceMesh& mesh) {
  out += "OFF\n";
  append_int(out, mesh.num_vertices());
  out += ' ';
  append_int(out, mesh.num_faces());
  out += " 0\n";
  append_ascii_body(out, mesh);
}

}  // namespace cagex::io
