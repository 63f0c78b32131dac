// Inside the report: the runs as read from their folders, and the document
// as a small tree (sections of paragraphs, tables and picture rows) that the
// HTML writer and the PDF writer both print, so both show the same content.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cagex/mesh/mesh.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/quality/quality.h"
#include "cagex/report/report.h"

class vtkTextProperty;

namespace cagex::reporting {

// Now, for a document's date line (document.cpp).
std::string utc_now();

// Statistics of a measure's finite values (lib/core's value_stats).
using Stats = ValueStats;
inline Stats statistics(const Eigen::VectorXd& values) { return value_stats(values); }

// One colour map of a run's result mesh (lib/core quality maps).
struct MapData {
  QualityMap map;
  Stats stats;
};

struct RunData {
  std::filesystem::path dir;
  std::string label;  // the folder's name (made unique among the runs)
  nlohmann::json metrics;
  PipelineParams params;    // read back from metrics.json "params"
  std::string result_name;  // "T_op" or "T1": the mesh the maps are of
  std::optional<SurfaceMesh> t0, result, reference;
  std::vector<MapData> maps;  // in a fixed order; see kMapOrder
  std::vector<std::string> notes;
};

// The maps in the document's order.
extern const std::vector<std::string> kMapOrder;

// Reads metrics.json, the result mesh, T0 and the reference (found through
// metrics.json: as written, else relative to the run folder's parent, else
// to the run folder) and computes the maps.
RunData load_run(const std::filesystem::path& dir);

// ---- The document.

struct Cell {
  std::string text;
  std::string metric;  // JSON pointer into the run's metrics.json the text shows ("" = none)
  int run = -1;        // whose metrics.json (with metric)
  bool header = false;
  bool best = false;     // the better value of a row of several runs
  bool warning = false;  // a count that is a problem (non-zero)
  bool changed = false;  // a parameter not at its default
  std::string stat;  // a map statistic computed by the report ("mean", ...): not in metrics.json
  std::string
      default_of;  // the default of this parameter key (from the parameter table, not metrics.json)
  std::string href;  // a link (relative to the HTML file) the text points to
  int pdf_width = 0;  // PDF: the column's share of the table in percent (on a header cell; 0: Qt's choice)
};
using Row = std::vector<Cell>;

struct Table {
  std::vector<Row> rows;  // rows[0] is the header row
  std::string caption;
  bool full_width = false;  // as wide as the page (many columns)
  bool sortable = false;    // HTML: a click on a header sorts the rows by that column
};

struct Picture {
  std::string file;  // name in the images folder
  std::string alt;
  int width = 0, height = 0;  // pixels of the PNG
};

struct Block {
  enum class Kind { Paragraph, Warning, Table, Pictures } kind = Kind::Paragraph;
  std::string text;  // Paragraph, Warning; Pictures: the caption
  Table table;
  std::vector<Picture> pictures;  // shown side by side
};

struct Section {
  std::string id, title;
  std::vector<Block> blocks;
  bool new_page = false;  // the PDF starts it on a new page
};

struct Document {
  std::string title;
  std::vector<std::string> lines;  // under the title: date, program, machine
  std::vector<Section> sections;
};

// Pictures of the document, rendered into images_dir (names as in Picture::file).
struct Figures {
  // Per run: the stage figures present (sources, target_cage, transfer,
  // optimized, frames), file names in the images folder.
  std::vector<std::vector<std::pair<std::string, Picture>>> stages;
  // Per map name: per run its picture (absent maps: empty file).
  std::vector<std::pair<std::string, std::vector<Picture>>> maps;
  std::vector<std::pair<std::string, Picture>> histograms;  // per map name
  std::vector<std::pair<std::string, ScalarRange>> ranges;  // the shared range per map
  int count = 0;
};

// The Picture of a PNG written into images_dir (its size read from the file),
// and the report's chart text style (figures.cxx).
Picture picture_file(const std::filesystem::path& images_dir, const std::filesystem::path& file,
                     const std::string& alt);
void style_text(vtkTextProperty* text, int size);

Figures render_figures(std::vector<RunData>& runs, const std::filesystem::path& images_dir,
                       const ReportOptions& options, Progress* progress);

Document build_document(const std::vector<RunData>& runs, const Figures& figures,
                        const ReportOptions& options);

// The study report's pictures (study_figures.cxx), rendered into images_dir
// from study.json and the study folder's run folders.
struct StudyFigures {
  std::optional<Picture> models, chart;
  std::string models_caption, chart_caption;
  std::vector<std::string> notes;  // what is not pictured and why
  int count = 0;
};
StudyFigures render_study_figures(const nlohmann::json& study, const std::filesystem::path& study_dir,
                                  const std::filesystem::path& images_dir);
// The first file of study.json inputs[key] (a path or a list of them), as
// written, else relative to the study folder or its parent; none when absent.
std::optional<std::filesystem::path> study_input_path(const nlohmann::json& inputs, const char* key,
                                                      const std::filesystem::path& study_dir);

// Number formatting shared by every cell: 4 significant digits ("0.03238",
// "1.2e-05"), whole numbers as they are.
std::string format_number(double value);

// Writers. images_ref: how an <img> names a picture (a relative path, or a
// data: URI when self-contained).
std::string to_html(const Document& doc, const std::filesystem::path& images_dir,
                    bool self_contained, const std::string& images_href);
void write_pdf(const Document& doc, const std::filesystem::path& images_dir,
               const std::filesystem::path& pdf, Paper paper);

}  // namespace cagex::reporting
