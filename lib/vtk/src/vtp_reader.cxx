// VTK XML PolyData (.vtp) through VTK's vtkXMLPolyDataReader: the format is
// XML with inline/appended, base64 or raw, optionally compressed arrays, which
// is not worth re-implementing. The core knows no VTK: this reader lives in
// lib/vtk and is registered with the core's format table by
// cagex::vtk::register_formats() (cagex/vtk/formats.h).
//
// VTK's reader trusts the file: a header that claims 10^12 points makes it
// allocate terabytes, base64 with a foreign character or shorter than its
// array header is read as garbage or leaves the array uninitialised, and an
// array header claiming 2^32 compressed blocks makes it loop for minutes.
// So before VTK sees the bytes, a scan of the XML (check_vtp) checks the
// declared counts against the file size and every binary array's header
// against the data that follows it. VTK then reads the file (and it must
// still have the size that was checked). Every error or warning VTK reports,
// through the reader's events or the output window, is an error, and what
// was read is compared with what the file declares (points, polygons); cells
// that are not polygons (vertices, lines, strips) are refused rather than
// silently dropped.
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkIdList.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <climits>
#include <map>
#include <mutex>
#include <new>
#include <thread>

#include "cagex/mesh/format_support.h"
#include "cagex/vtk/formats.h"

// 128-bit products for size checks that cannot overflow (a GCC/Clang
// extension: __extension__ keeps -Wpedantic quiet about it).
__extension__ typedef unsigned __int128 uint128;

namespace cagex::io {
namespace {

// ---- the scan before VTK: the XML header and the binary array headers

long line_at(const std::string& data, std::size_t pos) {
  return 1 +
         static_cast<long>(std::count(data.begin(), data.begin() + static_cast<long>(pos), '\n'));
}

bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// One start tag: its name, its attributes, where it ends.
struct Tag {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::size_t begin = 0;    // the '<'
  std::size_t content = 0;  // after the '>'
  bool self_closing = false;
  std::string attribute(const std::string& key, const std::string& fallback = "") const {
    auto it = attributes.find(key);
    return it == attributes.end() ? fallback : it->second;
  }
};

// Start tags of [pos, end) in order; comments, declarations and end tags are
// passed over. A scan for our checks, not a parser: expat (in VTK) checks the
// XML itself afterwards.
class TagScanner {
 public:
  TagScanner(const std::string& data, std::size_t end) : data_(data), end_(end) {}
  bool next(Tag& tag) {
    while (true) {
      const std::size_t lt = data_.find('<', pos_);
      if (lt == std::string::npos || lt >= end_) return false;
      if (data_.compare(lt, 4, "<!--") == 0) {
        pos_ = skip_to(lt, "-->");
        continue;
      }
      if (data_.compare(lt, 2, "<?") == 0 || data_.compare(lt, 2, "<!") == 0 ||
          data_.compare(lt, 2, "</") == 0) {
        pos_ = skip_to(lt, ">");
        continue;
      }
      return read_tag(lt, tag);
    }
  }
  std::size_t position() const { return pos_; }
  void seek(std::size_t pos) { pos_ = pos; }

 private:
  std::size_t skip_to(std::size_t from, const char* token) const {
    const std::size_t at = data_.find(token, from);
    return at == std::string::npos ? end_ : at + std::strlen(token);
  }
  bool read_tag(std::size_t lt, Tag& tag) {
    tag = Tag{};
    tag.begin = lt;
    std::size_t i = lt + 1;
    while (i < end_ && !is_xml_space(data_[i]) && data_[i] != '>' && data_[i] != '/')
      tag.name += data_[i++];
    while (true) {
      while (i < end_ && is_xml_space(data_[i])) ++i;
      if (i >= end_) {
        pos_ = end_;
        return false;
      }
      if (data_[i] == '>' || data_.compare(i, 2, "/>") == 0) {
        tag.self_closing = data_[i] == '/';
        tag.content = i + (tag.self_closing ? 2 : 1);
        pos_ = tag.content;
        return true;
      }
      std::string key;
      while (i < end_ && !is_xml_space(data_[i]) && data_[i] != '=' && data_[i] != '>')
        key += data_[i++];
      while (i < end_ && is_xml_space(data_[i])) ++i;
      std::string value;
      if (i < end_ && data_[i] == '=') {
        ++i;
        while (i < end_ && is_xml_space(data_[i])) ++i;
        if (i < end_ && (data_[i] == '"' || data_[i] == '\'')) {
          const char quote_char = data_[i++];
          const std::size_t close = data_.find(quote_char, i);
          const std::size_t stop = close == std::string::npos ? end_ : std::min(close, end_);
          value = data_.substr(i, stop - i);
          i = stop + 1;
        }
      } else if (key.empty()) {
        ++i;  // a stray character: step over it
      }
      if (!key.empty()) tag.attributes[key] = value;
    }
  }

  const std::string& data_;
  std::size_t end_;
  std::size_t pos_ = 0;
};

// Bytes of a binary array: decoded base64 (inline or appended) or raw bytes
// (appended). read() hands over up to n bytes (or only counts them when out
// is null) and returns how many there were; the last 8 stay in tail().
class ArrayBytes {
 public:
  static ArrayBytes raw(const char* p, const char* end) { return ArrayBytes(p, end, false); }
  static ArrayBytes base64(const char* p, const char* end) { return ArrayBytes(p, end, true); }

  std::uint64_t read(std::uint64_t n, std::string* out) {
    std::uint64_t got = 0;
    if (!base64_) {
      got = std::min<std::uint64_t>(n, static_cast<std::uint64_t>(end_ - p_));
      if (out) out->append(p_, static_cast<std::size_t>(got));
      keep_tail(p_, got);
      p_ += got;
      return got;
    }
    while (got < n) {
      // Counting only, far from the end of the read: whole groups of four
      // base64 characters are checked and skipped (the common case, fast).
      if (!out && pending_pos_ == pending_size_ && n - got > 16) {
        const char* p = p_;
        std::uint64_t skipped = 0;
        const std::uint64_t groups = (n - got - 16) / 3;
        while (skipped < groups && end_ - p >= 4 &&
               (sextet(p[0]) | sextet(p[1]) | sextet(p[2]) | sextet(p[3])) >= 0)
          p += 4, ++skipped;
        p_ = p;
        got += 3 * skipped;
        if (skipped > 0) continue;
      }
      if (pending_pos_ == pending_size_ && !decode_group()) break;
      const std::uint64_t take = std::min<std::uint64_t>(n - got, pending_size_ - pending_pos_);
      const char* b = pending_ + pending_pos_;
      if (out) out->append(b, static_cast<std::size_t>(take));
      keep_tail(b, take);
      pending_pos_ += static_cast<int>(take);
      got += take;
    }
    return got;
  }
  // The first character that is not base64, or that breaks a 4-character
  // group (null while there is none).
  const char* bad() const { return bad_; }
  const char* position() const { return p_; }
  std::uint64_t tail(int size) const {  // the last `size` bytes read, little-endian order as stored
    std::uint64_t v = 0;
    std::memcpy(&v, tail_ + 8 - size, static_cast<std::size_t>(size));
    return v;
  }

 private:
  ArrayBytes(const char* p, const char* end, bool base64) : p_(p), end_(end), base64_(base64) {}

  // The value of a base64 digit, -1 for any other byte.
  static int sextet(char c) {
    static const auto table = [] {
      std::array<signed char, 256> t{};
      t.fill(-1);
      const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      for (int i = 0; i < 64; ++i)
        t[static_cast<unsigned char>(digits[i])] = static_cast<signed char>(i);
      return t;
    }();
    return table[static_cast<unsigned char>(c)];
  }
  // Decodes the next group of 4 characters (white space between them is
  // skipped); false at the end or at a bad character (then bad_ is set).
  bool decode_group() {
    if (bad_) return false;
    char c[4];
    const char* at[4];
    int n = 0;
    for (; n < 4 && p_ < end_; ++p_) {
      if (is_xml_space(*p_)) continue;
      at[n] = p_;
      c[n++] = *p_;
    }
    if (n == 0) return false;
    if (n < 4) {
      bad_ = at[n - 1];
      return false;
    }
    int v[4], bytes = 3;
    for (int k = 0; k < 4; ++k) {
      v[k] = sextet(c[k]);
      if (v[k] >= 0) continue;
      // '=' pads the last one or two places of a group: "xx==" or "xxx=".
      if (c[k] == '=' && k >= 2 && (k == 3 || c[3] == '=')) {
        bytes = std::min(bytes, k - 1);
        v[k] = 0;
        continue;
      }
      bad_ = at[k];
      return false;
    }
    const std::uint32_t bits =
        static_cast<std::uint32_t>(v[0] << 18 | v[1] << 12 | v[2] << 6 | v[3]);
    pending_[0] = static_cast<char>(bits >> 16);
    pending_[1] = static_cast<char>(bits >> 8 & 0xff);
    pending_[2] = static_cast<char>(bits & 0xff);
    pending_pos_ = 0;
    pending_size_ = bytes;
    return true;
  }
  void keep_tail(const char* b, std::uint64_t n) {
    for (std::uint64_t i = n > 8 ? n - 8 : 0; i < n; ++i) {
      std::memmove(tail_, tail_ + 1, 7);
      tail_[7] = b[i];
    }
  }

  const char* p_;
  const char* end_;
  bool base64_;
  const char* bad_ = nullptr;
  char pending_[3] = {0, 0, 0};
  int pending_pos_ = 0, pending_size_ = 0;
  char tail_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

struct Layout {
  int header_size = 4;  // UInt32 (the default) or UInt64 words in array headers
  bool big_endian = false;
  bool compressed = false;
};

// The array in messages: "DataArray 'Normals'", or "the DataArray of <Points>".
struct ArrayLabel {
  const std::string& data;  // the file, to number lines (only for a message)
  std::size_t at;           // where its tag starts
  std::string text;
  long line() const { return line_at(data, at); }
};

[[noreturn]] void bad_base64(const ArrayBytes& bytes, const std::string& name,
                             const ArrayLabel& array) {
  fail_line(ErrorKind::ParseError, name,
            line_at(array.data, static_cast<std::size_t>(bytes.bad() - array.data.data())),
            array.text + ": invalid base64 data (" + quote(std::string_view(bytes.bad(), 1)) +
                " is not base64 or breaks a 4-character group)");
}

std::uint64_t header_word(const std::string& bytes, std::size_t i, const Layout& layout) {
  std::uint64_t v = 0;
  for (int k = 0; k < layout.header_size; ++k) {
    const int byte = layout.big_endian ? k : layout.header_size - 1 - k;
    v = v << 8 | static_cast<unsigned char>(bytes[i * layout.header_size + byte]);
  }
  return v;
}

// Checks that the array header at the start of `bytes` (uncompressed: the
// byte count; compressed: block count, block sizes, compressed sizes) is
// followed by as many bytes as it declares. Returns the data's size.
std::uint64_t check_array_data(ArrayBytes& bytes, const Layout& layout, const std::string& name,
                               const ArrayLabel& array) {
  const auto where = [&] { return array.text + ": "; };
  const auto bad_base64 = [&] { io::bad_base64(bytes, name, array); };
  std::string header;
  const std::size_t h = static_cast<std::size_t>(layout.header_size);
  if (bytes.read(layout.compressed ? 3 * h : h, &header) < (layout.compressed ? 3 * h : h)) {
    if (bytes.bad()) bad_base64();
    fail_line(ErrorKind::Truncated, name, array.line(),
              where() + "the file ends inside the array header");
  }
  std::uint64_t need = header_word(header, 0, layout);
  if (layout.compressed) {
    const std::uint64_t blocks = need;
    const std::uint64_t block_size = header_word(header, 1, layout), last_size = header_word(header, 2, layout);
    need = 0;
    std::string size;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      size.clear();
      if (bytes.read(h, &size) < h) {
        if (bytes.bad()) bad_base64();
        fail_line(ErrorKind::Truncated, name, array.line(),
                  where() + "the header declares " + std::to_string(blocks) +
                      " compressed blocks, but the file ends after " + std::to_string(b) +
                      " of their sizes");
      }
      need += std::min<std::uint64_t>(header_word(size, 0, layout), UINT64_MAX - need);
    }
    // VTK allocates the uncompressed sizes the header declares before it
    // inflates anything: a last block larger than the block size, or more
    // than zlib can make of the compressed bytes (at most about 1032:1), is
    // refused before that (found by fuzz_vtp: a last block of 2 GB).
    if (blocks > 0) {
      if (last_size > block_size)
        fail_line(ErrorKind::ParseError, name, array.line(),
                  where() + "the header's last block (" + std::to_string(last_size) +
                      " bytes) is larger than its block size (" + std::to_string(block_size) + ")");
      const uint128 inflated =
          static_cast<uint128>(blocks - 1) * block_size + (last_size > 0 ? last_size : block_size);
      if (inflated > static_cast<uint128>(need) * 1032 + static_cast<uint128>(blocks) * 1024)
        fail_line(ErrorKind::TooLarge, name, array.line(),
                  where() + "the header declares " + std::to_string(static_cast<unsigned long long>(
                                                         std::min<uint128>(inflated, UINT64_MAX))) +
                      " uncompressed bytes from " + std::to_string(need) +
                      " compressed ones, more than zlib can make of them");
    }
  }
  const std::uint64_t got = bytes.read(need, nullptr);
  if (bytes.bad()) bad_base64();
  if (got < need)
    fail_line(ErrorKind::Truncated, name, array.line(),
              where() + "the header declares " + std::to_string(need) +
                  (layout.compressed ? " compressed" : "") + " bytes, but only " +
                  std::to_string(got) + " follow");
  return need;
}

struct Counts {
  unsigned long long points = 0, polys = 0, other_cells = 0;
};

int type_size(const std::string& type) {
  if (type == "Int8" || type == "UInt8") return 1;
  if (type == "Int16" || type == "UInt16") return 2;
  if (type == "Int32" || type == "UInt32" || type == "Float32") return 4;
  if (type == "Int64" || type == "UInt64" || type == "Float64") return 8;
  return 0;
}

// Everything VTK would trust, checked on the bytes; returns the declared
// counts (summed over the pieces).
Counts check_vtp(const std::string& name, const std::string& data) {
  const std::size_t appended = data.find("<AppendedData");
  const std::size_t xml_end = appended == std::string::npos ? data.size() : appended;
  TagScanner tags(data, xml_end);
  Tag tag;
  bool found = false;
  while (!found && tags.next(tag)) found = tag.name == "VTKFile";
  if (!found)
    fail(ErrorKind::ParseError, name,
         "not a VTK XML PolyData file (no <VTKFile type=\"PolyData\">)");
  const long file_line = line_at(data, tag.begin);
  if (tag.attribute("type") != "PolyData")
    fail_line(ErrorKind::ParseError, name, file_line,
              "a VTK XML " + quote(tag.attribute("type")) + " file, not PolyData");
  Layout layout;
  const std::string header_type = tag.attribute("header_type", "UInt32");
  if (header_type != "UInt32" && header_type != "UInt64")
    fail_line(ErrorKind::ParseError, name, file_line, "unknown header_type " + quote(header_type));
  layout.header_size = header_type == "UInt64" ? 8 : 4;
  layout.big_endian = tag.attribute("byte_order") == "BigEndian";
  layout.compressed = !tag.attribute("compressor").empty();

  // Appended data: raw bytes or base64 text from the '_' on.
  std::size_t app_begin = data.size(), app_end = data.size();
  bool app_base64 = false;
  if (appended != std::string::npos) {
    TagScanner app(data, data.size());
    app.seek(appended);
    Tag a;
    if (app.next(a)) {
      app_base64 = a.attribute("encoding") == "base64";
      const std::size_t underscore = data.find('_', a.content);
      if (underscore != std::string::npos) app_begin = underscore + 1;
      const std::size_t close = data.rfind("</AppendedData>");
      if (close != std::string::npos && close >= app_begin) app_end = close;
    }
  }

  Counts counts;
  const unsigned long long size = data.size();
  // The least a point or a cell takes: three 1-byte values for a point, an
  // offset and three indices for a polygon, an offset and an index for any
  // other cell. Compressed data may hold more, but not 8 per byte of file.
  const auto check_totals = [&](long line) {
    const uint128 need = static_cast<uint128>(counts.points) * 3 +
                                   static_cast<uint128>(counts.polys) * 4 +
                                   static_cast<uint128>(counts.other_cells) * 2;
    const bool too_many = layout.compressed ? counts.points > 8 * size || counts.polys > 8 * size ||
                                                  counts.other_cells > 8 * size
                                            : need > size;
    if (too_many)
      fail_line(ErrorKind::TooLarge, name, line,
                "the pieces declare " + std::to_string(counts.points) + " points and " +
                    std::to_string(counts.polys) + " polygons, but the " + std::to_string(size) +
                    "-byte file" + (layout.compressed ? " (compressed)" : "") +
                    " cannot hold them");
  };
  // Per cell section (Polys, Lines, ...): the last offset is the length of
  // its connectivity, which VTK allocates.
  std::string section, parent = "Piece";
  // This piece's NumberOfPoints, NumberOfVerts, NumberOfLines, NumberOfStrips, NumberOfPolys.
  unsigned long long piece[5] = {0, 0, 0, 0, 0};
  // Values an array or a connectivity may hold: a byte each uncompressed;
  // compressed, at most 1024 per byte (zlib's best ratio is about 1032:1).
  const unsigned long long limit = layout.compressed ? 1024 * size : size;
  while (tags.next(tag)) {
    const auto line = [&] { return line_at(data, tag.begin); };  // for messages only
    if (tag.name == "Piece") {
      unsigned long long* into[5] = {&counts.points, &counts.other_cells, &counts.other_cells,
                                     &counts.other_cells, &counts.polys};
      const char* keys[5] = {"NumberOfPoints", "NumberOfVerts", "NumberOfLines", "NumberOfStrips",
                             "NumberOfPolys"};
      for (int k = 0; k < 5; ++k) {
        const std::string v = tag.attribute(keys[k], "0");
        unsigned long long n;
        if (!parse_int(v.data(), v.data() + v.size(), n))
          fail_line(ErrorKind::ParseError, name, line(),
                    std::string(keys[k]) + "=" + quote(v) + " is not a non-negative integer");
        *into[k] = n > ULLONG_MAX - *into[k] ? ULLONG_MAX : *into[k] + n;
        piece[k] = n;
      }
      check_totals(line());
    } else if (tag.name == "Verts" || tag.name == "Lines" || tag.name == "Strips" ||
               tag.name == "Polys") {
      section = parent = tag.name;
    } else if (tag.name == "PointData" || tag.name == "CellData" || tag.name == "Points" ||
               tag.name == "FieldData") {
      section.clear();
      parent = tag.name;
    } else if (tag.name == "DataArray") {
      const std::string format = tag.attribute("format", "ascii"), array = tag.attribute("Name");
      const ArrayLabel label{
          data, tag.begin,
          array.empty() ? "the DataArray of <" + parent + ">" : "DataArray " + quote(array)};
      const bool offsets = !section.empty() && tag.attribute("Name") == "offsets";
      // VTK allocates NumberOfComponents values per tuple (point, cell, or
      // NumberOfTuples in FieldData): each takes a byte at least.
      const std::string nc = tag.attribute("NumberOfComponents", "1"),
                        nt = tag.attribute("NumberOfTuples", "0");
      unsigned long long components, tuples = 0;
      if (!parse_int(nc.data(), nc.data() + nc.size(), components) ||
          (parent == "FieldData" && !parse_int(nt.data(), nt.data() + nt.size(), tuples)))
        fail_line(ErrorKind::ParseError, name, line(),
                  label.text + ": NumberOfComponents=" + quote(nc) +
                      " or NumberOfTuples=" + quote(nt) + " is not a non-negative integer");
      // Positions have three components. VTK's reader refuses others too, but
      // leaks the array it made on that path (found by fuzz_vtp).
      if (parent == "Points" && components != 3)
        fail_line(ErrorKind::ParseError, name, line(),
                  label.text + ": NumberOfComponents=" + quote(nc) + ", positions need 3 (x, y, z)");
      if (parent == "Points" || parent == "PointData") {
        tuples = piece[0];
      } else if (parent == "CellData") {
        tuples = piece[1] + piece[2] + piece[3] + piece[4];
      } else if (offsets) {
        tuples = piece[parent == "Verts" ? 1 : parent == "Lines" ? 2 : parent == "Strips" ? 3 : 4];
      }
      if (static_cast<uint128>(components) * tuples > limit)
        fail_line(ErrorKind::TooLarge, name, line(),
                  label.text + ": " + std::to_string(tuples) + " tuples of " +
                      std::to_string(components) + " components, but the " + std::to_string(size) +
                      "-byte file cannot hold them");
      const int value_size = type_size(tag.attribute("type"));
      std::uint64_t last = 0;  // the last offset, when it is known without decompressing
      bool have_last = false;
      if (format == "binary" && !tag.self_closing) {
        std::size_t close = data.find('<', tag.content);  // the end tag or a child (InformationKey)
        if (close == std::string::npos || close > xml_end) close = xml_end;
        ArrayBytes bytes = ArrayBytes::base64(data.data() + tag.content, data.data() + close);
        const std::uint64_t n = check_array_data(bytes, layout, name, label);
        have_last =
            !layout.compressed && value_size > 0 && n >= static_cast<std::uint64_t>(value_size);
        if (have_last) last = bytes.tail(value_size);
        bytes.read(UINT64_MAX, nullptr);  // the rest must be base64 too
        if (bytes.bad()) bad_base64(bytes, name, label);
      } else if (format == "appended") {
        const std::string o = tag.attribute("offset");
        unsigned long long offset;
        if (!parse_int(o.data(), o.data() + o.size(), offset))
          fail_line(ErrorKind::ParseError, name, line(),
                    label.text + ": offset=" + quote(o) + " is not a non-negative integer");
        if (offset > app_end - std::min(app_begin, app_end))
          fail_line(ErrorKind::Truncated, name, line(),
                    label.text + ": offset " + o + " is past the end of the appended data");
        const char* b = data.data() + app_begin + offset;
        ArrayBytes bytes = app_base64 ? ArrayBytes::base64(b, data.data() + app_end)
                                      : ArrayBytes::raw(b, data.data() + app_end);
        const std::uint64_t n = check_array_data(bytes, layout, name, label);
        have_last =
            !layout.compressed && value_size > 0 && n >= static_cast<std::uint64_t>(value_size);
        if (have_last) last = bytes.tail(value_size);
      } else if (format == "ascii" && offsets && !tag.self_closing) {
        std::size_t close = data.find('<', tag.content);  // the end tag or a child (InformationKey)
        if (close == std::string::npos || close > xml_end) close = xml_end;
        std::size_t e = close;
        while (e > tag.content && is_xml_space(data[e - 1])) --e;
        std::size_t b = e;
        while (b > tag.content && !is_xml_space(data[b - 1])) --b;
        long long v;
        if (b < e && parse_int(data.data() + b, data.data() + e, v)) {
          last = static_cast<std::uint64_t>(v);
          have_last = v >= 0;  // a negative offset is VTK's to refuse
        }
      }
      if (offsets && have_last) {
        if (layout.big_endian && format != "ascii") {  // tail() is in file order
          std::uint64_t swapped = 0;
          for (int k = 0; k < value_size; ++k) swapped = swapped << 8 | ((last >> (8 * k)) & 0xff);
          last = swapped;
        }
        if (last > limit)
          fail_line(ErrorKind::TooLarge, name, line(),
                    section + " offsets end at " + std::to_string(last) +
                        " connectivity entries, but the " + std::to_string(size) +
                        "-byte file cannot hold them");
      }
    }
  }

  return counts;
}

// ---- VTK's messages

// Collects VTK's error and warning messages instead of printing them.
class MessageCollector : public vtkCommand {
 public:
  static MessageCollector* New() { return new MessageCollector; }
  void Execute(vtkObject*, unsigned long, void* call_data) override {
    add(call_data ? static_cast<const char*>(call_data) : "unknown VTK error");
  }
  void add(std::string text) {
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

// VTK objects that the reader makes and that have no observer (data arrays,
// the decompressor) report through vtkLogger, which prints on stderr, and
// then the output window. While a file is read, this window takes over:
// messages from the reading thread go to its collector, those of other
// threads (a render thread) to the window it replaced; and vtkLogger's
// stderr output is off (for every thread: vtkLogger has no per-thread
// setting). It lives as long as the process, since another thread may still
// hold it after it is swapped out.
class CapturingOutputWindow : public vtkOutputWindow {
 public:
  static CapturingOutputWindow* New() { return new CapturingOutputWindow; }
  vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)
  CapturingOutputWindow(const CapturingOutputWindow&) = delete;
  CapturingOutputWindow& operator=(const CapturingOutputWindow&) = delete;

  // Errors and warnings of the reading thread are collected; text and debug
  // output of that thread is dropped; other threads' messages pass on.
  void DisplayText(const char* text) override { route(text, &vtkOutputWindow::DisplayText, false); }
  void DisplayErrorText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayErrorText, true);
  }
  void DisplayWarningText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayWarningText, true);
  }
  void DisplayGenericWarningText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayGenericWarningText, true);
  }
  void DisplayDebugText(const char* text) override {
    route(text, &vtkOutputWindow::DisplayDebugText, false);
  }

  // For the time of one read (serialised by the caller).
  void begin(MessageCollector* collector) {
    vtkOutputWindow* previous = vtkOutputWindow::GetInstance();
    previous->Register(this);  // SetInstance below lets go of it
    previous_ = previous;
    collector_ = collector;
    reader_ = std::this_thread::get_id();
    vtkOutputWindow::SetInstance(this);
    // vtkLogger has no getter for its stderr level; the cutoff is that level
    // unless a log file or callback asks for more (nothing here adds one).
    stderr_verbosity_ = vtkLogger::GetCurrentVerbosityCutoff();
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  void end() {
    vtkLogger::SetStderrVerbosity(stderr_verbosity_);
    reader_ = std::thread::id();
    collector_ = nullptr;
    vtkOutputWindow* previous = previous_.load();
    vtkOutputWindow::SetInstance(previous);
    previous->UnRegister(this);  // SetInstance holds its own reference now
  }

 protected:
  CapturingOutputWindow() = default;
  ~CapturingOutputWindow() override = default;

 private:
  // A message of the reading thread, during a read. previous_ stays set
  // after end(), for a thread that took this window just before.
  bool mine() const { return collector_.load() && reader_.load() == std::this_thread::get_id(); }
  void route(const char* text, void (vtkOutputWindow::*display)(const char*), bool collect) {
    if (!mine())
      (previous_.load()->*display)(text);
    else if (collect)
      collector_.load()->add(text ? text : "unknown VTK message");
  }

  std::atomic<vtkOutputWindow*> previous_{nullptr};
  std::atomic<MessageCollector*> collector_{nullptr};
  std::atomic<std::thread::id> reader_{};
  vtkLogger::Verbosity stderr_verbosity_ = vtkLogger::VERBOSITY_INFO;
};

// One VTP read at a time: the output window is process-wide.
std::mutex vtp_read_mutex;


SurfaceMesh read_vtp(const std::filesystem::path& path, const std::string& name, std::string data) {
  const Counts declared = check_vtp(name, data);
  const std::size_t checked_size = data.size();
  std::string().swap(data);  // VTK reads the file itself

  vtkNew<vtkXMLPolyDataReader> reader;
  vtkNew<MessageCollector> messages;
  reader->AddObserver(vtkCommand::ErrorEvent, messages);
  reader->AddObserver(vtkCommand::WarningEvent, messages);
  reader->SetReaderErrorObserver(messages);
  reader->SetParserErrorObserver(messages);
  // The pipeline reports a failed request on its own object: silence it too.
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, messages);
  // VTK reads the path itself: from a string (SetInputString) it copies the
  // bytes several times over, which doubles the time for a large file.
  reader->SetFileName(path.c_str());
  {
    // Never deleted: see CapturingOutputWindow.
    static CapturingOutputWindow* const window = CapturingOutputWindow::New();
    std::lock_guard<std::mutex> lock(vtp_read_mutex);
    window->begin(messages);
    try {
      reader->Update();
    } catch (const std::bad_alloc&) {
      messages->add("out of memory while reading the arrays");
    } catch (const std::exception& e) {
      messages->add(e.what());
    }
    window->end();
  }
  if (messages->count > 0) fail(ErrorKind::ParseError, name, "VTK: " + messages->first);
  // What VTK read must be what was checked: still a regular file of that size.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) ||
      std::filesystem::file_size(path, ec) != checked_size || ec)
    fail(ErrorKind::IoError, name, "the file changed while it was read");
  vtkPolyData* poly = reader->GetOutput();
  if (!poly) fail(ErrorKind::ParseError, name, "VTK read no data set");

  const vtkIdType np = poly->GetNumberOfPoints();
  if (static_cast<unsigned long long>(np) != declared.points)
    fail(ErrorKind::Truncated, name,
         "the file declares " + std::to_string(declared.points) + " points, VTK read " +
             std::to_string(np));
  if (np > 0 && poly->GetPoints()->GetData()->GetNumberOfComponents() != 3)
    fail(ErrorKind::ParseError, name,
         "the points have " +
             std::to_string(poly->GetPoints()->GetData()->GetNumberOfComponents()) +
             " components, 3 are needed");
  if (static_cast<unsigned long long>(poly->GetNumberOfPolys()) != declared.polys)
    fail(ErrorKind::Truncated, name,
         "the file declares " + std::to_string(declared.polys) + " polygons, VTK read " +
             std::to_string(poly->GetNumberOfPolys()));
  const vtkIdType others[3] = {poly->GetNumberOfVerts(), poly->GetNumberOfLines(),
                               poly->GetNumberOfStrips()};
  const char* other_names[3] = {"vertex cells", "line cells", "triangle strips"};
  for (int i = 0; i < 3; ++i)
    if (others[i] > 0)
      fail(ErrorKind::ParseError, name,
           "the file has " + std::to_string(others[i]) + " " + other_names[i] +
               "; only polygon cells are read (convert them to polygons first)");
  if (np > INT_MAX) fail(ErrorKind::TooLarge, name, "more than 2^31 points");
  vtkCellArray* polys = poly->GetPolys();
  if (!polys->IsValid())
    fail(ErrorKind::ParseError, name,
         "the polygon offsets do not rise from 0 to the connectivity length");
  SurfaceMesh mesh;
  mesh.V.resize(np, 3);
  for (vtkIdType i = 0; i < np; ++i) {
    double x[3];
    poly->GetPoint(i, x);
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(x[k]))
        fail(ErrorKind::NonFinite, name,
             "point " + std::to_string(i) + " has a non-finite coordinate");
      mesh.V(i, k) = x[k];
    }
  }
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
             "face " + std::to_string(c) + " refers to point " + std::to_string(v) +
                 ", but the file has " + std::to_string(np) + " points");
      corners.push_back(static_cast<int>(v));
    }
    mesh.add_face(corners);
  }
  return mesh;
}

}  // namespace
}  // namespace cagex::io

namespace cagex::vtk {

void register_formats() {
  static std::once_flag once;
  std::call_once(once, [] { register_mesh_reader(".vtp", &io::read_vtp); });
}

}  // namespace cagex::vtk
