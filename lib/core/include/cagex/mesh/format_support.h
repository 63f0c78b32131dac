// Helpers shared by the format readers and writers: the core's own
// (lib/core/src/mesh/io) and those registered through register_mesh_reader
// (lib/vtk's .vtp reader). Messages start with the file as the caller named it.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/mesh_io.h"

namespace cagex::io {

// Every message starts with the file as the caller named it.
[[noreturn]] void fail(ErrorKind kind, const std::string& file, const std::string& what);
[[noreturn]] void fail_line(ErrorKind kind, const std::string& file, long line,
                            const std::string& what);

// Exists, is a regular file, is not empty; else the matching Error.
void check_readable(const std::filesystem::path& path, const std::string& name);
// The whole file in memory (checked: exists, regular file, readable).
std::string load_file(const std::filesystem::path& path, const std::string& name);

// Shows a token in a message: printable, at most 32 characters.
std::string quote(std::string_view token);

// Builds the mesh from interleaved xyz coordinates.
void set_positions(SurfaceMesh& mesh, const std::vector<double>& xyz);

// Checks that are the same for every format, after reading: at least one
// face; every index in range (face f, its index, the vertex count).
void check_faces(const SurfaceMesh& mesh, const std::string& file);

// Text scanning without allocation. A token is a run of non-space bytes.
inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// What a decimal number that std::from_chars found out of range stands for:
// +-0 if its magnitude is below 1 (underflow: "1e-400", or "0." followed by
// 400 zeros and a 1, which are finite), +-inf otherwise (overflow: "1e400",
// or 400 digits then "e-10", which are not). [p, end) is the matched number
// without a leading '+'. Told by the decimal exponent of the first non-zero
// digit, not by the sign of the written exponent, which says neither.
inline double out_of_range_value(const char* p, const char* end) {
  const bool negative = p < end && *p == '-';
  if (negative) ++p;
  long long lead = 0;  // decimal exponent of the first non-zero digit, before the 'e'
  bool nonzero = false, point = false;
  for (; p < end && *p != 'e' && *p != 'E'; ++p) {
    if (*p == '.') {
      point = true;
    } else if (!nonzero && *p != '0') {
      nonzero = true;
      lead = point ? lead - 1 : 0;
    } else if (!nonzero && point) {
      --lead;  // a zero between the point and the first non-zero digit
    } else if (nonzero && !point) {
      ++lead;  // another digit before the point
    }
  }
  long long exponent = 0;  // saturated: its sign and size past 10^15 do not matter
  if (p < end) {
    ++p;
    const bool negative_exponent = p < end && *p == '-';
    if (p < end && (*p == '-' || *p == '+')) ++p;
    for (; p < end && exponent < 1000000000000000LL; ++p) exponent = 10 * exponent + (*p - '0');
    if (negative_exponent) exponent = -exponent;
  }
  const bool underflow = lead + exponent < 0;
  const double magnitude = underflow ? 0.0 : HUGE_VAL;
  return negative ? -magnitude : magnitude;
}

// Parses [p, end) completely as a double; false if it is not a number.
// Leading '+' is accepted. Values too small for a double read as +-0
// (finite); values too large (1e400) read as +-inf, for the caller to refuse.
inline bool parse_double(const char* p, const char* end, double& value) {
  if (p < end && *p == '+') ++p;
  if (p == end) return false;
  auto r = std::from_chars(p, end, value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars leaves value untouched on overflow and on underflow alike.
    value = out_of_range_value(p, r.ptr);
    return r.ptr == end;
  }
  return r.ec == std::errc() && r.ptr == end;
}

template <class Int>
inline bool parse_int(const char* p, const char* end, Int& value) {
  if (p < end && *p == '+') ++p;
  if (p == end) return false;
  auto r = std::from_chars(p, end, value);
  return r.ec == std::errc() && r.ptr == end;
}

// Writers: "%.17g" formatting without the locale, appended to out.
inline void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17);
  out.append(buf, r.ptr);
}
inline void append_int(std::string& out, long long v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

// The body that ASCII OFF and PLY share: one "x y z" line per vertex, then
// one "n i1 ... in" line per face.
void append_ascii_body(std::string& out, const SurfaceMesh& mesh);

// Refuses to write what no reader would read back: non-finite coordinates,
// indices out of range, faces with fewer than 3 vertices.
void check_writable(const SurfaceMesh& mesh, const std::string& file);

// Format readers: name is the file as named in messages, data its bytes.
SurfaceMesh read_obj(const std::string& name, const std::string& data);
SurfaceMesh read_off(const std::string& name, const std::string& data);
SurfaceMesh read_ply(const std::string& name, const std::string& data);
SurfaceMesh read_stl(const std::string& name, const std::string& data);
SurfaceMesh read_om(const std::string& name, const std::string& data);
// Format writers: append the file's bytes to out.
void write_obj(std::string& out, const SurfaceMesh& mesh);
void write_off(std::string& out, const SurfaceMesh& mesh);
void write_ply(std::string& out, const SurfaceMesh& mesh, bool binary);
void write_om(std::string& out, const SurfaceMesh& mesh, const std::string& name);
void write_stl(std::string& out, const SurfaceMesh& mesh, bool binary);

}  // namespace cagex::io
