// write_report: read the runs, render the pictures, build the document, write
// the HTML (and its pictures' folder) and the PDF.
#include "cagex/report/report.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>

#include "cagex/mesh/error.h"
#include "report_model.h"

namespace fs = std::filesystem;

namespace cagex::reporting {

Paper paper_from_string(const std::string& name) {
  std::string n = name;
  std::transform(n.begin(), n.end(), n.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "a4") return Paper::A4;
  if (n == "letter") return Paper::Letter;
  throw Error(ErrorKind::InvalidArgument,
              "--paper: '" + name + "' is not a paper size (a4 or letter)");
}

namespace {

void write_text_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw Error(ErrorKind::IoError, path.string() + ": cannot write");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw Error(ErrorKind::IoError, path.string() + ": " + ec.message());
}

// A comparison's difference maps: each run's result against the first run's
// (the same target: same vertex count), distance over the first result's
// bounding-box diagonal, per vertex.
void add_difference_maps(std::vector<RunData>& runs) {
  if (runs.size() < 2 || !runs[0].result) return;
  const SurfaceMesh& base = *runs[0].result;
  const double diag = (base.V.colwise().maxCoeff() - base.V.colwise().minCoeff()).norm();
  if (!(diag > 0)) return;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    RunData& r = runs[k];
    if (!r.result || r.result->num_vertices() != base.num_vertices()) {
      r.notes.push_back(r.label + ": its result has other vertices than " + runs[0].label +
                        "'s: no difference map");
      continue;
    }
    const Eigen::VectorXd d = (r.result->V - base.V).rowwise().norm() / diag;
    QualityMap m =
        magnitude_map("branch_difference", "Distance to " + runs[0].label + " / diagonal", d);
    r.maps.push_back({m, statistics(m.values)});
  }
}

}  // namespace

ReportFiles write_report(const std::vector<fs::path>& run_dirs, const ReportOptions& options,
                         Progress* progress) {
  if (run_dirs.empty()) throw Error(ErrorKind::InvalidArgument, "report: no run folder given");
  if (options.html.empty())
    throw Error(ErrorKind::InvalidArgument, "report: no HTML file (--out) given");
  if (fs::is_directory(options.html))
    throw Error(ErrorKind::InvalidArgument,
                options.html.string() + ": is a folder; give the HTML file's name");
  if (!options.pdf.empty() && fs::is_directory(options.pdf))
    throw Error(ErrorKind::InvalidArgument,
                options.pdf.string() + ": is a folder; give the PDF file's name");
  report(progress, "report: read", 0.0);
  std::vector<RunData> runs;
  std::set<std::string> labels;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) {
    runs.push_back(load_run(run_dirs[k]));
    std::string label = runs.back().label;
    for (int i = 2; labels.count(label); ++i)
      label = runs.back().label + " (" + std::to_string(i) + ")";
    runs.back().label = label;
    labels.insert(label);
    report(progress, "report: read", double(k + 1) / run_dirs.size());
    check_cancelled(progress, "report");
  }

  add_difference_maps(runs);

  const fs::path html = fs::absolute(options.html).lexically_normal();
  std::error_code ec;
  fs::create_directories(html.parent_path(), ec);
  const std::string href = html.stem().string() + "_files";
  const fs::path images = html.parent_path() / href;
  const fs::path tmp_images =
      html.parent_path() / ("." + href + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp_images, ec);
  ReportFiles files;
  try {
    Figures fig = render_figures(runs, tmp_images, options, progress);
    report(progress, "report: write", 0.0);
    const Document doc = build_document(runs, fig, options);
    const std::string text = to_html(doc, tmp_images, options.self_contained, href);
    if (!options.pdf.empty()) {
      const fs::path pdf = fs::absolute(options.pdf).lexically_normal();
      fs::create_directories(pdf.parent_path(), ec);
      write_pdf(doc, tmp_images, pdf, options.paper);
      files.pdf = pdf;
    }
    report(progress, "report: write", 0.5);
    // The pictures' folder is replaced as a whole (no picture of an earlier
    // report stays), then the HTML that names them.
    fs::remove_all(images, ec);
    if (!options.self_contained) {
      fs::rename(tmp_images, images, ec);
      if (ec) throw Error(ErrorKind::IoError, images.string() + ": " + ec.message());
      files.images_dir = images;
    }
    write_text_atomic(html, text);
    files.html = html;
    files.images = fig.count;
  } catch (...) {
    fs::remove_all(tmp_images, ec);
    throw;
  }
  fs::remove_all(tmp_images, ec);
  for (const RunData& r : runs)
    files.notes.insert(files.notes.end(), r.notes.begin(), r.notes.end());
  report(progress, "report: write", 1.0);
  return files;
}

}  // namespace cagex::reporting
