// cagex report: the document of one or several `cagex run` folders (HTML with
// its pictures beside it or embedded, and PDF), made by lib/report.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "cagex/mesh/error.h"
#include "cagex/report/report.h"
#include "cagex/vtk/render.h"
#include "command.h"

namespace {

struct ReportArgs {
  std::vector<std::string> runs;
  std::string out, pdf, paper = "a4", title;
  bool self_contained = false, edges = false, quiet = false, json_progress = false;
  int frames = 5;
};

// One line per stage on a terminal; JSON lines for machines (the window's
// File > Report reads them).
class LineProgress : public cagex::Progress {
 public:
  LineProgress(bool quiet, bool json) : show_(!quiet && ::isatty(2) != 0), json_(json) {}
  ~LineProgress() override {
    if (open_) std::fprintf(stderr, "\n");
  }
  void report(const std::string& stage, double fraction) override {
    if (json_) {
      std::fprintf(stderr, "{\"stage\": \"%s\", \"fraction\": %.3f}\n", stage.c_str(), fraction);
      std::fflush(stderr);
      return;
    }
    if (!show_) return;
    std::fprintf(stderr, "\r%-24s %3d%%", stage.c_str(), static_cast<int>(100 * fraction + 0.5));
    open_ = true;
  }

 private:
  bool show_, json_, open_ = false;
};

void run(const ReportArgs& a) {
  using namespace cagex;
  // A cagex study folder: its ranking report (study.html by default), with
  // pictures when an X display opens.
  if (a.runs.size() == 1 && std::filesystem::exists(std::filesystem::path(a.runs[0]) / "study.json") &&
      !std::filesystem::exists(std::filesystem::path(a.runs[0]) / "metrics.json")) {
    reporting::StudyReportOptions o;
    o.html = a.out;
    o.pdf = a.pdf;
    o.paper = reporting::paper_from_string(a.paper);
    try {
      cagex::vtk::require_display();
    } catch (const Error& e) {
      o.pictures = false;
      if (!a.quiet) std::cerr << "cagex: note: the study report has no pictures: " << e.what() << "\n";
    }
    const reporting::StudyReportFiles f = reporting::write_study_report(a.runs[0], o);
    if (a.quiet) return;
    for (const std::string& n : f.notes) std::cerr << "cagex: note: " << n << "\n";
    std::cout << "wrote " << f.html.string();
    if (f.images) std::cout << " (" << f.images << " pictures)";
    if (!f.pdf.empty()) std::cout << " and " << f.pdf.string();
    std::cout << "\n";
    return;
  }
  reporting::ReportOptions o;
  if (!a.out.empty())
    o.html = a.out;
  else if (a.runs.size() == 1)
    o.html = std::filesystem::path(a.runs.front()) / "report.html";
  else
    throw Error(ErrorKind::InvalidArgument,
                "report: --out FILE.html is required with several run folders");
  o.pdf = a.pdf;
  o.self_contained = a.self_contained;
  o.paper = reporting::paper_from_string(a.paper);
  o.edges = a.edges;
  o.max_frames = a.frames;
  o.title = a.title;
  std::vector<std::filesystem::path> dirs(a.runs.begin(), a.runs.end());
  LineProgress progress(a.quiet, a.json_progress);
  const reporting::ReportFiles f = reporting::write_report(dirs, o, &progress);
  if (a.quiet) return;
  for (const std::string& n : f.notes) std::cerr << "cagex: note: " << n << "\n";
  std::cout << "wrote " << f.html.string();
  if (!f.images_dir.empty())
    std::cout << " (" << f.images << " pictures in " << f.images_dir.string() << ")";
  else
    std::cout << " (" << f.images << " pictures embedded)";
  if (!f.pdf.empty()) std::cout << " and " << f.pdf.string();
  std::cout << "\n";
}

void setup(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand("report",
                                     "Write the report of cagex run folders (HTML, optionally "
                                     "PDF): inputs, parameters, times, checks, "
                                     "pictures of every stage, colour maps with histograms, "
                                     "metrics; several folders side by side (needs an X "
                                     "display)");
  sub->add_option("RUN_DIR", args->runs,
                  "cagex run --out folders (several: compared side by side), or one cagex study folder (its "
                  "ranking report, study.html)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out,
                  "HTML file (default: RUN_DIR/report.html with one run); pictures go to "
                  "<stem>_files/ beside it");
  sub->add_option("--pdf", args->pdf, "Also write the report as PDF (Qt's PDF writer)");
  sub->add_option("--paper", args->paper, "PDF paper size: a4 or letter")->capture_default_str();
  sub->add_flag("--self-contained", args->self_contained,
                "Embed the pictures in the HTML (base64), no folder");
  sub->add_flag("--edges", args->edges, "Draw polygon edges on the pictures (quad meshes)");
  sub->add_option("--frames", args->frames, "Frames in the filmstrip at most")
      ->check(CLI::Range(2, 50))
      ->capture_default_str();
  sub->add_option("--title", args->title, "Title (default: 'Cage Explorer report: <run folders>')");
  sub->add_flag("--quiet", args->quiet, "No progress or summary");
  sub->add_flag("--json-progress", args->json_progress, "Progress as JSON lines on stderr");
  sub->callback([args] { run(*args); });
}

const bool registered = cagex::cli::register_command(35, &setup);

}  // namespace
