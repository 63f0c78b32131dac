// The report as HTML (one file; pictures beside it or embedded as base64).
#include <algorithm>
#include <fstream>
#include <sstream>

#include "cagex/mesh/error.h"
#include "report_model.h"

namespace fs = std::filesystem;

namespace cagex::reporting {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error(ErrorKind::IoError, p.string() + ": cannot read the picture back");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

const char* kStyle = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #1a1a1a; margin: 2em auto; max-width: 1000px;
       padding: 0 1em; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #bbb; margin-top: 1.6em; }
p.meta { color: #444; margin: 0.1em 0; font-size: 0.95em; }
nav a { margin-right: 1em; }
table { border-collapse: collapse; margin: 0.2em 0 1em; font-size: 0.92em; }
table.wide { width: 100%; }
p.caption { color: #444; margin: 0.8em 0 0.2em; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #eef1f5; }
body:has(table.sortable) { max-width: 1200px; }
table.sortable { font-size: 0.78em; }
table.sortable th, table.sortable td { padding: 0.2em 0.35em; }
table.sortable th[data-order="up"]::after { content: " \25B2"; }
table.sortable th[data-order="down"]::after { content: " \25BC"; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.best { background: #dff3e4; font-weight: bold; }
td.best::after { content: " \2713"; color: #1b7a36; }
td.problem { background: #fde2e1; color: #9b1c1c; font-weight: bold; }
td.changed { background: #fff6d6; }
div.warning { background: #fde2e1; border-left: 5px solid #c62828; padding: 0.5em 0.8em; margin: 0.4em 0;
              color: #7a1010; font-weight: bold; }
figure { margin: 0.8em 0 1.4em; }
figure div.row { display: flex; flex-wrap: wrap; gap: 8px; align-items: flex-start; }
figure img { border: 1px solid #ddd; height: auto; }
figcaption { color: #333; font-size: 0.92em; margin-top: 0.3em; }
)";

// Sortable tables: a click on a header cell sorts the body rows by that
// column (numbers as numbers, "—" last), a second click reverses.
const char* kSortScript = R"(
document.querySelectorAll("table.sortable").forEach(function (table) {
  var heads = table.querySelectorAll("thead th");
  heads.forEach(function (th, col) {
    th.style.cursor = "pointer";
    th.title = "Sort by this column";
    th.addEventListener("click", function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var up = th.getAttribute("data-order") !== "up";
      heads.forEach(function (h) { h.removeAttribute("data-order"); });
      th.setAttribute("data-order", up ? "up" : "down");
      function key(row) {
        var t = row.cells[col].textContent.trim();
        var n = parseFloat(t);
        return isNaN(n) ? { s: t } : { n: n };
      }
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x.n !== undefined && y.n !== undefined) return up ? x.n - y.n : y.n - x.n;
        if (x.n !== undefined) return -1;
        if (y.n !== undefined) return 1;
        return up ? x.s.localeCompare(y.s) : y.s.localeCompare(x.s);
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
)";

void write_cell(std::ostringstream& os, const Cell& c) {
  const char* tag = c.header ? "th" : "td";
  std::string cls;
  bool numeric = false;
  if (!c.header) {
    try {
      std::size_t used = 0;
      (void)std::stod(c.text, &used);
      numeric = used == c.text.size();
    } catch (...) {
    }
  }
  if (numeric) cls += " num";
  if (c.best) cls += " best";
  if (c.warning) cls += " problem";
  if (c.changed) cls += " changed";
  os << "<" << tag;
  if (!cls.empty()) os << " class=\"" << cls.substr(1) << "\"";
  if (!c.metric.empty())
    os << " data-run=\"" << c.run << "\" data-metric=\"" << escape(c.metric) << "\"";
  if (!c.stat.empty()) os << " data-run=\"" << c.run << "\" data-stat=\"" << escape(c.stat) << "\"";
  if (!c.default_of.empty()) os << " data-default=\"" << escape(c.default_of) << "\"";
  os << ">";
  if (!c.href.empty()) os << "<a href=\"" << escape(c.href) << "\">" << escape(c.text) << "</a>";
  else os << escape(c.text);
  os << "</" << tag << ">";
}

}  // namespace

std::string to_html(const Document& doc, const fs::path& images_dir, bool self_contained,
                    const std::string& images_href) {
  std::ostringstream os;
  os << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
     << escape(doc.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n";
  os << "<h1>" << escape(doc.title) << "</h1>\n";
  for (const std::string& l : doc.lines) os << "<p class=\"meta\">" << escape(l) << "</p>\n";
  os << "<nav>";
  for (const Section& s : doc.sections)
    os << "<a href=\"#" << s.id << "\">" << escape(s.title) << "</a>";
  os << "</nav>\n";
  for (const Section& s : doc.sections) {
    os << "<section id=\"" << s.id << "\">\n<h2>" << escape(s.title) << "</h2>\n";
    for (const Block& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::Paragraph:
          os << "<p>" << escape(b.text) << "</p>\n";
          break;
        case Block::Kind::Warning:
          os << "<div class=\"warning\">" << escape(b.text) << "</div>\n";
          break;
        case Block::Kind::Table: {
          // The caption as a paragraph: as wide as the text, not the table.
          if (!b.table.caption.empty())
            os << "<p class=\"caption\">" << escape(b.table.caption) << "</p>\n";
          {
            std::string cls = b.table.full_width ? "wide" : "";
            if (b.table.sortable) cls += cls.empty() ? "sortable" : " sortable";
            os << (cls.empty() ? "<table>\n" : "<table class=\"" + cls + "\">\n");
          }
          for (std::size_t r = 0; r < b.table.rows.size(); ++r) {
            if (r == 0) os << "<thead>\n";
            if (r == 1) os << "<tbody>\n";
            os << "<tr>";
            for (const Cell& c : b.table.rows[r]) write_cell(os, c);
            os << "</tr>\n";
            if (r == 0) os << "</thead>\n";
          }
          if (b.table.rows.size() > 1) os << "</tbody>\n";
          os << "</table>\n";
          break;
        }
        case Block::Kind::Pictures: {
          os << "<figure>\n<div class=\"row\">";
          // Shown at half their pixel size (they are drawn at twice it),
          // never wider than the page.
          for (const Picture& p : b.pictures) {
            const std::string src =
                self_contained ? "data:image/png;base64," + base64(read_bytes(images_dir / p.file))
                               : images_href + "/" + p.file;
            int total = 0;
            for (const Picture& q : b.pictures) total += q.width / 2;
            const int w = static_cast<int>(p.width / 2 * std::min(1.0, 960.0 / total));
            os << "<img src=\"" << escape(src) << "\" alt=\"" << escape(p.alt) << "\" width=\"" << w
               << "\" style=\"max-width: 100%\">";
          }
          os << "</div>\n<figcaption>" << escape(b.text) << "</figcaption>\n</figure>\n";
          break;
        }
      }
    }
    os << "</section>\n";
  }
  bool sortable = false;
  for (const Section& s : doc.sections)
    for (const Block& b : s.blocks) sortable = sortable || (b.kind == Block::Kind::Table && b.table.sortable);
  if (sortable) os << "<script>" << kSortScript << "</script>\n";
  os << "</body>\n</html>\n";
  return os.str();
}

}  // namespace cagex::reporting
