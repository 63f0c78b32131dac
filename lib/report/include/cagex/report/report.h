// The report of one or several `cagex run` output folders: one document (HTML,
// and PDF through Qt's own PDF writer) with what ran (program, date, machine),
// the inputs' validation reports, every parameter with its default, per-stage
// times, the cage and its checks, the warnings, a picture of every stage from
// one fixed camera, every colour map with its scalar bar and histogram (mean,
// median, 95th percentile, max), and the metrics table. With several runs the
// same rows side by side, the better value marked, the colour maps on one
// shared range. Used by `cagex report` and the window's File > Report.
//
// Numbers come from each run's metrics.json (the one place metrics are made);
// the colour maps and their statistics are computed here from the run's
// meshes (T_op, else T1, against T0 and the reference named in
// metrics.json) with lib/core's quality measures. Rendering needs an X
// display (VTK 9.1 on Debian); the PDF needs a QGuiApplication (the caller
// makes one; cagex uses the offscreen platform).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cagex/mesh/progress.h"

namespace cagex::reporting {

enum class Paper { A4, Letter };

struct ReportOptions {
  // The HTML file; its images go into "<stem>_files/" beside it unless
  // self_contained (then they are embedded as base64 data).
  std::filesystem::path html = "report.html";
  bool self_contained = false;
  std::filesystem::path pdf;  // empty: no PDF
  Paper paper = Paper::A4;
  bool edges = false;  // draw polygon edges on the stage pictures (quad meshes)
  int max_frames = 5;  // frames in the filmstrip at most
  std::string title;   // empty: "Cage Explorer report: <run folder names>"
};

struct ReportFiles {
  std::filesystem::path html;
  std::filesystem::path images_dir;  // empty when self-contained
  std::filesystem::path pdf;         // empty when no PDF was asked for
  int images = 0;                    // pictures in the document
  std::vector<std::string> notes;    // what was left out and why (e.g. T0 not found)
};

// Throws Error(InvalidArgument) for no runs or a folder without metrics.json,
// Error(ParseError) for a metrics.json that is not one, Error(Unavailable)
// without an X display, Error(IoError) when a file cannot be written,
// Error(Cancelled) when progress asks for it.
ReportFiles write_report(const std::vector<std::filesystem::path>& run_dirs,
                         const ReportOptions& options, Progress* progress = nullptr);

// The report of a `cagex study` folder (its study.json): the recommendation
// in one sentence, the ranking rule and why it uses the offset-removed error,
// a sortable ranking table of every configuration (linked to its run folder;
// failed ones listed last with their error), the failures, what was shared;
// with pictures, T1 of the recommended, the lowest-error and the last-ranked
// configuration from the report's fixed camera and the ranking as a bar chart
// (VTK's charts); as HTML (pictures in "<stem>_files/" beside it) and
// optionally PDF (the run report's Qt writer).
struct StudyReportOptions {
  std::filesystem::path html;  // empty: study_dir/study.html
  std::filesystem::path pdf;   // empty: no PDF
  Paper paper = Paper::A4;
  bool pictures = true;  // false: no pictures, no X display needed
};
struct StudyReportFiles {
  std::filesystem::path html, images_dir, pdf;
  int images = 0;
  std::vector<std::string> notes;  // what is not pictured and why
};
// Throws Error(InvalidArgument) without study.json, Error(ParseError) for one
// that is not a study's, Error(Unavailable) for pictures without an X
// display, Error(IoError) when a file cannot be written.
StudyReportFiles write_study_report(const std::filesystem::path& study_dir, const StudyReportOptions& options);

// "a4" / "letter" (case-insensitive); throws Error(InvalidArgument).
Paper paper_from_string(const std::string& name);

}  // namespace cagex::reporting
