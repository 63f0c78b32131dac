// The report as PDF through Qt's own writer (QPdfWriter + QTextDocument: Qt's
// rich text, paginated, no web engine). The same Document as the HTML, in the
// subset of HTML and CSS that QTextDocument lays out.
#include <QColor>
#include <QFont>
#include <QGuiApplication>
#include <QImage>
#include <QMarginsF>
#include <QPageLayout>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QTextDocument>
#include <QUrl>
#include <algorithm>
#include <cstdio>
#include <memory>
#include <sstream>

#include "cagex/mesh/error.h"
#include "report_model.h"

namespace fs = std::filesystem;

namespace cagex::reporting {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

bool is_number(const std::string& text) {
  if (text.empty()) return false;
  try {
    std::size_t used = 0;
    (void)std::stod(text, &used);
    return used == text.size();
  } catch (...) {
    return false;
  }
}

// Text width of the page body in QTextDocument's units (1/96 inch), for the
// margins below: A4 180 mm, Letter 185.9 mm.
constexpr double kMarginMm = 15.0;
int body_width(Paper paper) {
  const double mm = (paper == Paper::A4 ? 210.0 : 215.9) - 2 * kMarginMm;
  return static_cast<int>(mm / 25.4 * 96.0);
}

std::string qt_html(const Document& doc, int width) {
  std::ostringstream os;
  os << "<html><body>";
  os << "<h1 style=\"font-size: 17pt\">" << escape(doc.title) << "</h1>";
  for (const std::string& l : doc.lines)
    os << "<p style=\"color: #444444; margin: 0\">" << escape(l) << "</p>";
  for (const Section& s : doc.sections) {
    os << "<h2 style=\"font-size: 13pt;" << (s.new_page ? " page-break-before: always;" : "")
       << "\">" << escape(s.title) << "</h2>";
    for (const Block& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::Paragraph:
          os << "<p>" << escape(b.text) << "</p>";
          break;
        case Block::Kind::Warning:
          os << "<table width=\"100%\" cellpadding=\"5\" cellspacing=\"0\" style=\"margin-top: "
                "3px\"><tr><td "
                "style=\"background-color: #fde2e1; color: #7a1010; font-weight: bold; "
                "border-left: 5px solid "
                "#c62828\">"
             << escape(b.text) << "</td></tr></table>";
          break;
        case Block::Kind::Table: {
          if (!b.table.caption.empty())
            os << "<p style=\"color: #444444; margin-bottom: 2px\">" << escape(b.table.caption)
               << "</p>";
          os << "<table border=\"1\" cellspacing=\"0\" cellpadding=\"2\""
             << (b.table.full_width ? " width=\"100%\"" : "")
             << " style=\"border-collapse: collapse; border-color: #bbbbbb; font-size: 7.5pt\">";
          for (std::size_t r = 0; r < b.table.rows.size(); ++r) {
            const Row& row = b.table.rows[r];
            // The header row repeats on every page the table runs over.
            if (r == 0) os << "<thead>";
            os << "<tr>";
            for (const Cell& c : row) {
              std::string style;
              if (c.header) style += "background-color: #eef1f5; font-weight: bold;";
              if (c.changed) style += "background-color: #fff6d6;";
              if (c.best) style += "background-color: #dff3e4; font-weight: bold;";
              if (c.warning)
                style += "background-color: #fde2e1; color: #9b1c1c; font-weight: bold;";
              os << "<td" << (style.empty() ? "" : " style=\"" + style + "\"")
                 << (c.pdf_width > 0 ? " width=\"" + std::to_string(c.pdf_width) + "%\"" : std::string())
                 << (is_number(c.text) ? " align=\"right\"" : "") << ">" << escape(c.text)
                 << (c.best ? " &#10003;" : "") << "</td>";
            }
            os << "</tr>";
            if (r == 0) os << "</thead>";
          }
          os << "</table>";
          break;
        }
        case Block::Kind::Pictures: {
          // Side by side at half their pixel size (they are drawn at twice
          // it, as in the HTML), the row made smaller to fit the page.
          int total = 0;
          for (const Picture& p : b.pictures) total += p.width / 2;
          const double fit = std::min(1.0, 0.96 * width / total);
          os << "<p style=\"margin-top: 8px; margin-bottom: 2px\">";
          for (const Picture& p : b.pictures) {
            const int w = static_cast<int>(fit * p.width / 2);
            os << "<img src=\"" << escape(p.file) << "\" width=\"" << w << "\" height=\""
               << static_cast<int>(static_cast<double>(w) * p.height / p.width) << "\"> ";
          }
          os << "</p><p style=\"color: #333333; margin-top: 0; font-size: 8pt\">" << escape(b.text)
             << "</p>";
          break;
        }
      }
    }
  }
  os << "</body></html>";
  return os.str();
}

}  // namespace

void write_pdf(const Document& doc, const fs::path& images_dir, const fs::path& pdf, Paper paper) {
  // QTextDocument needs a QGuiApplication (fonts). The command line has
  // none: it gets one for the time of writing, on the offscreen platform (no
  // display needed for the PDF).
  std::unique_ptr<QGuiApplication> app;
  if (!QCoreApplication::instance()) {
    const QByteArray platform = qgetenv("QT_QPA_PLATFORM");
    qputenv("QT_QPA_PLATFORM", "offscreen");
    // Qt's note that XDG_RUNTIME_DIR is unset (it then uses /tmp) is no
    // news for a command-line tool; every other message passes.
    static QtMessageHandler previous = nullptr;
    previous = qInstallMessageHandler(
        [](QtMsgType type, const QMessageLogContext& context, const QString& text) {
          if (text.contains("XDG_RUNTIME_DIR")) return;
          if (previous)
            previous(type, context, text);
          else
            std::fprintf(stderr, "%s\n", qPrintable(text));
        });
    static int argc = 1;
    static char name[] = "cagex";
    static char* argv[] = {name, nullptr};
    app = std::make_unique<QGuiApplication>(argc, argv);
    if (platform.isEmpty())
      qunsetenv("QT_QPA_PLATFORM");
    else
      qputenv("QT_QPA_PLATFORM", platform);
  }
  const fs::path tmp = pdf.string() + ".tmp.pdf";
  {
    QPdfWriter writer(QString::fromStdString(tmp.string()));
    writer.setPageSize(QPageSize(paper == Paper::A4 ? QPageSize::A4 : QPageSize::Letter));
    writer.setPageMargins(QMarginsF(kMarginMm, kMarginMm, kMarginMm, kMarginMm),
                          QPageLayout::Millimeter);
    writer.setResolution(300);
    writer.setTitle(QString::fromStdString(doc.title));
    writer.setCreator("cagex report");
    QTextDocument text;
    QFont font("DejaVu Sans");
    font.setPointSizeF(8.5);
    text.setDefaultFont(font);
    for (const Section& s : doc.sections)
      for (const Block& b : s.blocks)
        for (const Picture& p : b.pictures) {
          QImage image(QString::fromStdString((images_dir / p.file).string()));
          if (image.isNull())
            throw Error(ErrorKind::IoError,
                        (images_dir / p.file).string() + ": cannot read the picture");
          text.addResource(QTextDocument::ImageResource, QUrl(QString::fromStdString(p.file)),
                           image);
        }
    text.setHtml(QString::fromStdString(qt_html(doc, body_width(paper))));
    // Paginated by hand (QTextDocument::print would add 2 cm margins of its
    // own): the body in the document's units (1/96 inch), a footer line with
    // the title and the page number below it.
    const double scale = writer.resolution() / 96.0;
    const QRectF paint = writer.pageLayout().paintRectPixels(writer.resolution());
    const double page_w = paint.width() / scale, footer = 22.0,
                 page_h = paint.height() / scale - footer;
    text.setDocumentMargin(0);
    text.setTextWidth(page_w);
    text.setPageSize(QSizeF(page_w, page_h));
    QPainter painter(&writer);
    const int pages = text.pageCount();
    QFont small = font;
    small.setPixelSize(9);  // document units: drawn through the scale below
    for (int i = 0; i < pages; ++i) {
      if (i > 0) writer.newPage();
      painter.save();
      painter.scale(scale, scale);
      painter.save();
      painter.translate(0, -i * page_h);
      text.drawContents(&painter, QRectF(0, i * page_h, page_w, page_h));
      painter.restore();
      painter.setFont(small);
      painter.setPen(QColor(90, 90, 90));
      const QRectF foot(0, page_h + 6, page_w, footer - 6);
      painter.drawText(foot, Qt::AlignLeft | Qt::AlignVCenter, QString::fromStdString(doc.title));
      painter.drawText(foot, Qt::AlignRight | Qt::AlignVCenter,
                       QString("page %1 of %2").arg(i + 1).arg(pages));
      painter.restore();
    }
    painter.end();
  }
  std::error_code ec;
  if (!fs::exists(tmp) || fs::file_size(tmp, ec) == 0)
    throw Error(ErrorKind::IoError, pdf.string() + ": the PDF could not be written");
  fs::rename(tmp, pdf, ec);
  if (ec) throw Error(ErrorKind::IoError, pdf.string() + ": " + ec.message());
}

}  // namespace cagex::reporting
