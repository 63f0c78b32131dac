// PLY (Stanford polygon format): a strict hand-written reader for ASCII,
// binary little-endian and binary big-endian files, and a writer (ASCII with
// %.17g, or binary little-endian; positions as double, so nothing is lost).
//
// Read: element 'vertex' with scalar properties x, y, z of any numeric type;
// element 'face' with a list property 'vertex_indices' (or 'vertex_index'),
// any integer count and index types. Other properties and elements are read
// and skipped; a second vertex or face element, a repeated x, y or z and a
// second index list are refused (the reader would take one and drop the
// other). Before anything is allocated, the declared element counts are
// compared with the smallest number of bytes they need, so a header that
// claims 10^12 faces fails at once (TooLarge).
#include <climits>
#include <cstdint>

#include "cagex/mesh/format_support.h"

// 128-bit products for size checks that cannot overflow (a GCC/Clang
// extension: __extension__ keeps -Wpedantic quiet about it).
__extension__ typedef unsigned __int128 uint128;

namespace cagex::io {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

int type_size(Type t) {
  switch (t) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}
bool is_integer(Type t) { return t != Type::Float32 && t != Type::Float64; }

bool parse_type(std::string_view s, Type& t) {
  if (s == "char" || s == "int8") t = Type::Int8;
  else if (s == "uchar" || s == "uint8") t = Type::UInt8;
  else if (s == "short" || s == "int16") t = Type::Int16;
  else if (s == "ushort" || s == "uint16") t = Type::UInt16;
  else if (s == "int" || s == "int32") t = Type::Int32;
  else if (s == "uint" || s == "uint32") t = Type::UInt32;
  else if (s == "float" || s == "float32") t = Type::Float32;
  else if (s == "double" || s == "float64") t = Type::Float64;
  else return false;
  return true;
}

struct Property {
  std::string name;
  long line = 0;  // in the header
  bool is_list = false;
  Type count_type = Type::UInt8;
  Type type = Type::Float32;
};

struct Element {
  std::string name;
  long line = 0;  // in the header
  unsigned long long count = 0;
  std::vector<Property> props;
};

// The properties the reader takes the mesh from: x, y, z of 'vertex' and the
// index list of 'face'. A second one would silently replace the first.
bool is_mesh_property(const std::string& element, const std::string& property) {
  if (element == "vertex") return property == "x" || property == "y" || property == "z";
  return element == "face" && (property == "vertex_indices" || property == "vertex_index");
}

enum class Format { Ascii, BinaryLittle, BinaryBig };

bool host_is_little() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

// One binary scalar at p, byte-swapped when the file's order is not the host's.
template <class T>
inline T load(const char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

inline double load_as_double(Type t, const char* p, bool swap) {
  switch (t) {
    case Type::Int8: return load<std::int8_t>(p, swap);
    case Type::UInt8: return load<std::uint8_t>(p, swap);
    case Type::Int16: return load<std::int16_t>(p, swap);
    case Type::UInt16: return load<std::uint16_t>(p, swap);
    case Type::Int32: return load<std::int32_t>(p, swap);
    case Type::UInt32: return load<std::uint32_t>(p, swap);
    case Type::Float32: return load<float>(p, swap);
    case Type::Float64: return load<double>(p, swap);
  }
  return 0;
}

inline long long load_as_int(Type t, const char* p, bool swap) {
  switch (t) {
    case Type::Int8: return load<std::int8_t>(p, swap);
    case Type::UInt8: return load<std::uint8_t>(p, swap);
    case Type::Int16: return load<std::int16_t>(p, swap);
    case Type::UInt16: return load<std::uint16_t>(p, swap);
    case Type::Int32: return load<std::int32_t>(p, swap);
    case Type::UInt32: return load<std::uint32_t>(p, swap);
    default: return 0;  // not reached: list counts and indices are integers (checked in the header)
  }
}

// Reads the ASCII body token by token, counting lines for the messages.
class AsciiBody {
 public:
  AsciiBody(const char* p, const char* end, long line) : p_(p), end_(end), line_(line) {}
  bool next(std::string_view& tok) {
    while (p_ < end_ && (is_space(*p_) || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ == end_) return false;
    const char* b = p_;
    while (p_ < end_ && !is_space(*p_) && *p_ != '\n') ++p_;
    tok = std::string_view(b, static_cast<std::size_t>(p_ - b));
    return true;
  }
  long line() const { return line_; }

 private:
  const char* p_;
  const char* end_;
  long line_;
};

}  // namespace

SurfaceMesh read_ply(const std::string& name, const std::string& data) {
  const char* const begin = data.data();
  const char* const end = begin + data.size();
  if (data.size() < 4 || std::memcmp(begin, "ply", 3) != 0 || (begin[3] != '\n' && begin[3] != '\r'))
    fail(ErrorKind::ParseError, name, "not a PLY file: it does not start with the line 'ply'");

  // ---- header
  Format format = Format::Ascii;
  bool have_format = false;
  std::vector<Element> elements;
  const char* p = begin;
  long line = 0;
  const char* body = nullptr;
  while (p < end) {
    ++line;
    const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!eol) break;
    const char* q = p;
    const char* le = eol;
    p = eol + 1;
    if (le > q && le[-1] == '\r') --le;
    std::string_view words[6];
    int n = 0;
    while (n < 6) {
      while (q < le && is_space(*q)) ++q;
      if (q == le) break;
      const char* b = q;
      while (q < le && !is_space(*q)) ++q;
      words[n++] = std::string_view(b, static_cast<std::size_t>(q - b));
    }
    if (n == 0) continue;
    const std::string_view k = words[0];
    if (line == 1) continue;  // "ply"
    if (k == "comment" || k == "obj_info") continue;
    if (k == "end_header") {
      body = p;
      break;
    }
    if (k == "format") {
      if (n < 3) fail_line(ErrorKind::ParseError, name, line, "format line needs a format and a version");
      if (words[1] == "ascii") format = Format::Ascii;
      else if (words[1] == "binary_little_endian") format = Format::BinaryLittle;
      else if (words[1] == "binary_big_endian") format = Format::BinaryBig;
      else fail_line(ErrorKind::ParseError, name, line, "unknown PLY format " + quote(words[1]));
      have_format = true;
    } else if (k == "element") {
      if (n != 3) fail_line(ErrorKind::ParseError, name, line, "element line must be 'element NAME COUNT'");
      Element el;
      el.name = std::string(words[1]);
      el.line = line;
      // Only one element of each name is read; a second 'vertex' or 'face'
      // would be silently dropped (or mixed with the first).
      if (el.name == "vertex" || el.name == "face")
        for (const Element& other : elements)
          if (other.name == el.name)
            fail_line(ErrorKind::ParseError, name, line,
                      "a second '" + el.name + "' element (the first is declared on line " +
                          std::to_string(other.line) + "); the file must have one");
      if (!parse_int(words[2].data(), words[2].data() + words[2].size(), el.count))
        fail_line(ErrorKind::ParseError, name, line,
                  "element " + quote(words[1]) + ": count " + quote(words[2]) + " is not a non-negative integer");
      elements.push_back(std::move(el));
    } else if (k == "property") {
      if (elements.empty()) fail_line(ErrorKind::ParseError, name, line, "property before any element");
      Property prop;
      if (n >= 2 && words[1] == "list") {
        if (n != 5) fail_line(ErrorKind::ParseError, name, line, "list property must be 'property list COUNT_TYPE TYPE NAME'");
        prop.is_list = true;
        if (!parse_type(words[2], prop.count_type) || !parse_type(words[3], prop.type))
          fail_line(ErrorKind::ParseError, name, line, "unknown property type in " + quote(words[2]) + " " + quote(words[3]));
        if (!is_integer(prop.count_type))
          fail_line(ErrorKind::ParseError, name, line, "list count type " + quote(words[2]) + " is not an integer type");
        prop.name = std::string(words[4]);
      } else {
        if (n != 3) fail_line(ErrorKind::ParseError, name, line, "property must be 'property TYPE NAME'");
        if (!parse_type(words[1], prop.type))
          fail_line(ErrorKind::ParseError, name, line, "unknown property type " + quote(words[1]));
        prop.name = std::string(words[2]);
      }
      prop.line = line;
      const Element& owner = elements.back();
      if (is_mesh_property(owner.name, prop.name))
        for (const Property& other : owner.props)
          if (is_mesh_property(owner.name, other.name) &&
              (other.name == prop.name || owner.name == "face"))
            fail_line(ErrorKind::ParseError, name, line,
                      "element '" + owner.name + "': property '" + prop.name + "' repeats '" +
                          other.name + "' (declared on line " + std::to_string(other.line) + ")");
      elements.back().props.push_back(std::move(prop));
    } else {
      fail_line(ErrorKind::ParseError, name, line, "unknown header line " + quote(k));
    }
  }
  if (!body) fail(ErrorKind::Truncated, name, "the header has no 'end_header' line");
  if (!have_format) fail(ErrorKind::ParseError, name, "the header has no 'format' line");
  const long header_lines = line;

  // ---- which element and properties hold the mesh
  int vertex_el = -1, face_el = -1, xyz_prop[3] = {-1, -1, -1}, index_prop = -1;
  for (int e = 0; e < static_cast<int>(elements.size()); ++e) {
    const Element& el = elements[e];
    if (el.name == "vertex") {
      vertex_el = e;
      for (int i = 0; i < static_cast<int>(el.props.size()); ++i)
        for (int k = 0; k < 3; ++k)
          if (el.props[i].name == std::string(1, static_cast<char>('x' + k))) {
            if (el.props[i].is_list)
              fail(ErrorKind::ParseError, name, "vertex property " + el.props[i].name + " is a list");
            xyz_prop[k] = i;
          }
    } else if (el.name == "face") {
      face_el = e;
      for (int i = 0; i < static_cast<int>(el.props.size()); ++i)
        if (el.props[i].name == "vertex_indices" || el.props[i].name == "vertex_index") {
          if (!el.props[i].is_list || !is_integer(el.props[i].type))
            fail(ErrorKind::ParseError, name, "face property " + el.props[i].name + " is not a list of integers");
          index_prop = i;
        }
    }
  }
  if (vertex_el < 0) fail(ErrorKind::ParseError, name, "the header declares no 'vertex' element");
  for (int k = 0; k < 3; ++k)
    if (xyz_prop[k] < 0)
      fail(ErrorKind::ParseError, name, std::string("the vertex element has no property ") + static_cast<char>('x' + k));
  if (face_el >= 0 && index_prop < 0 && elements[face_el].count > 0)
    fail(ErrorKind::ParseError, name, "the face element has no list property 'vertex_indices'");

  // ---- fail fast on counts the file cannot hold
  const bool binary = format != Format::Ascii;
  const unsigned long long body_size = static_cast<unsigned long long>(end - body);
  uint128 need = 0;
  for (int e = 0; e < static_cast<int>(elements.size()); ++e) {
    const Element& el = elements[e];
    unsigned long long min_bytes = 0;
    for (int i = 0; i < static_cast<int>(el.props.size()); ++i) {
      const Property& pr = el.props[i];
      if (binary) {
        min_bytes += pr.is_list ? type_size(pr.count_type) : type_size(pr.type);
        if (e == face_el && i == index_prop) min_bytes += 3 * type_size(pr.type);
      } else {
        min_bytes += 2;  // "0 "
        if (e == face_el && i == index_prop) min_bytes += 6;
      }
    }
    need += static_cast<uint128>(el.count) * min_bytes;
  }
  // A file a little short of the need is read until it ends (Truncated, with
  // the element); a header that claims far more is refused here, so that
  // what is allocated stays within a few times the file size.
  if (need > 2 * static_cast<uint128>(body_size) + 4096) {
    std::string counts;
    for (const Element& el : elements) counts += (counts.empty() ? "" : ", ") + std::to_string(el.count) + " " + el.name;
    fail(ErrorKind::TooLarge, name,
         "the header declares " + counts + ", which needs at least " +
             (need > static_cast<uint128>(ULLONG_MAX) ? std::string("2^64")
                                                               : std::to_string(static_cast<unsigned long long>(need))) +
             " bytes, but the file has " + std::to_string(body_size) + " bytes after the header");
  }
  const unsigned long long nv = elements[vertex_el].count;
  if (nv > static_cast<unsigned long long>(INT_MAX)) fail(ErrorKind::TooLarge, name, "more than 2^31 vertices");

  // ---- body
  SurfaceMesh mesh;
  std::vector<double> xyz(3 * nv);
  if (face_el >= 0) mesh.reserve_faces(elements[face_el].count, 3 * elements[face_el].count);
  std::vector<int> corners;
  auto check_index = [&](long long idx, unsigned long long f, const std::string& where) {
    if (idx < 0 || static_cast<unsigned long long>(idx) >= nv)
      fail(ErrorKind::IndexOutOfRange, name,
           where + "face " + std::to_string(f) + " refers to vertex " + std::to_string(idx) + ", but the file has " +
               std::to_string(nv) + " vertices");
  };
  auto check_face_size = [&](long long count, unsigned long long f, const std::string& where) {
    if (count < 3)
      fail(ErrorKind::DegenerateFace, name,
           where + "face " + std::to_string(f) + " has " + std::to_string(count) + " vertices, at least 3 are needed");
  };
  auto check_coordinate = [&](double c, unsigned long long v, const std::string& where) {
    if (!std::isfinite(c))
      fail(ErrorKind::NonFinite, name, where + "vertex " + std::to_string(v) + " has a non-finite coordinate");
  };

  if (binary) {
    const bool swap = (format == Format::BinaryLittle) != host_is_little();
    const char* q = body;
    for (int e = 0; e < static_cast<int>(elements.size()); ++e) {
      const Element& el = elements[e];
      if (el.props.empty()) continue;
      for (unsigned long long r = 0; r < el.count; ++r) {
        if (e == face_el) corners.clear();
        for (int i = 0; i < static_cast<int>(el.props.size()); ++i) {
          const Property& pr = el.props[i];
          auto truncated = [&]() {
            fail(ErrorKind::Truncated, name,
                 el.name + " " + std::to_string(r) + ": the file ends inside property " + pr.name + " (" +
                     std::to_string(el.count) + " declared)");
          };
          if (!pr.is_list) {
            const int sz = type_size(pr.type);
            if (end - q < sz) truncated();
            if (e == vertex_el)
              for (int k = 0; k < 3; ++k)
                if (i == xyz_prop[k]) {
                  const double c = load_as_double(pr.type, q, swap);
                  check_coordinate(c, r, "");
                  xyz[3 * r + k] = c;
                }
            q += sz;
          } else {
            const int csz = type_size(pr.count_type), isz = type_size(pr.type);
            if (end - q < csz) truncated();
            const long long count = load_as_int(pr.count_type, q, swap);
            q += csz;
            if (count < 0)
              fail(ErrorKind::ParseError, name, el.name + " " + std::to_string(r) + ": negative list length");
            if (static_cast<unsigned long long>(end - q) / isz < static_cast<unsigned long long>(count)) truncated();
            if (e == face_el && i == index_prop) {
              check_face_size(count, r, "");
              for (long long k = 0; k < count; ++k, q += isz) {
                const long long idx = load_as_int(pr.type, q, swap);
                check_index(idx, r, "");
                corners.push_back(static_cast<int>(idx));
              }
            } else {
              q += count * isz;
            }
          }
        }
        if (e == face_el) mesh.add_face(corners);
      }
    }
    if (q != end)
      fail(ErrorKind::ParseError, name,
           std::to_string(end - q) + " bytes after the last declared element (wrong counts in the header?)");
  } else {
    AsciiBody in(body, end, header_lines + 1);
    std::string_view tok;
    for (int e = 0; e < static_cast<int>(elements.size()); ++e) {
      const Element& el = elements[e];
      if (el.props.empty()) continue;
      for (unsigned long long r = 0; r < el.count; ++r) {
        if (e == face_el) corners.clear();
        for (int i = 0; i < static_cast<int>(el.props.size()); ++i) {
          const Property& pr = el.props[i];
          auto next = [&]() {
            if (!in.next(tok))
              fail(ErrorKind::Truncated, name,
                   el.name + " " + std::to_string(r) + ": the file ends before property " + pr.name + " (" +
                       std::to_string(el.count) + " declared)");
            return tok;
          };
          auto where = [&]() { return "line " + std::to_string(in.line()) + ": "; };
          auto not_number = [&]() {
            fail(ErrorKind::ParseError, name,
                 where() + el.name + " " + std::to_string(r) + ": property " + pr.name + ": " + quote(tok) +
                     " is not " + (is_integer(pr.is_list ? pr.count_type : pr.type) ? "an integer" : "a number"));
          };
          auto read_int = [&](Type t) {
            next();
            long long v;
            if (is_integer(t)) {
              if (!parse_int(tok.data(), tok.data() + tok.size(), v)) not_number();
            } else {
              double d;
              if (!parse_double(tok.data(), tok.data() + tok.size(), d)) not_number();
              v = 0;
            }
            return v;
          };
          if (!pr.is_list) {
            next();
            double c;
            if (!parse_double(tok.data(), tok.data() + tok.size(), c)) not_number();
            if (e == vertex_el)
              for (int k = 0; k < 3; ++k)
                if (i == xyz_prop[k]) {
                  check_coordinate(c, r, where());
                  xyz[3 * r + k] = c;
                }
          } else {
            const long long count = read_int(pr.count_type);
            if (count < 0) fail(ErrorKind::ParseError, name, where() + el.name + " " + std::to_string(r) + ": negative list length");
            const bool indices = e == face_el && i == index_prop;
            if (indices) check_face_size(count, r, where());
            for (long long k = 0; k < count; ++k) {
              if (indices) {
                const long long idx = read_int(pr.type);
                check_index(idx, r, where());
                corners.push_back(static_cast<int>(idx));
              } else {
                next();
                double d;
                if (!parse_double(tok.data(), tok.data() + tok.size(), d)) not_number();
              }
            }
          }
        }
        if (e == face_el) mesh.add_face(corners);
      }
    }
    if (in.next(tok))
      fail(ErrorKind::ParseError, name,
           "line " + std::to_string(in.line()) + ": " + quote(tok) +
               " after the last declared element (wrong counts in the header?)");
  }
  set_positions(mesh, xyz);
  return mesh;
}

void write_ply(std::string& out, const SurfaceMesh& mesh, bool binary) {
  const bool wide = mesh.max_face_size() > 255;
  out += "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by Cage Explorer\nelement vertex ";
  append_int(out, mesh.num_vertices());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_int(out, mesh.num_faces());
  out += wide ? "\nproperty list int int vertex_indices\nend_header\n"
              : "\nproperty list uchar int vertex_indices\nend_header\n";
  if (!binary) {
    append_ascii_body(out, mesh);
    return;
  }
  const bool swap = !host_is_little();
  auto put = [&](auto value) {
    unsigned char b[sizeof(value)];
    std::memcpy(b, &value, sizeof(value));
    if (swap)
      for (std::size_t i = 0; i < sizeof(value) / 2; ++i) std::swap(b[i], b[sizeof(value) - 1 - i]);
    out.append(reinterpret_cast<const char*>(b), sizeof(value));
  };
  out.reserve(out.size() + static_cast<std::size_t>(mesh.num_vertices()) * 24 +
              static_cast<std::size_t>(mesh.num_faces()) * (wide ? 4 : 1) + mesh.num_corners() * 4);
  for (int i = 0; i < mesh.num_vertices(); ++i)
    for (int k = 0; k < 3; ++k) put(static_cast<double>(mesh.V(i, k)));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    if (wide) put(static_cast<std::int32_t>(mesh.face_size(f)));
    else put(static_cast<std::uint8_t>(mesh.face_size(f)));
    for (int v : mesh.face(f)) put(static_cast<std::int32_t>(v));
  }
}

}  // namespace cagex::io
