// The report of a study folder (report.h, write_study_report): the same
// document tree, HTML writer and PDF writer as the run report, from
// study.json, with the pictures of study_figures.cxx.
#include <unistd.h>

#include <ctime>
#include <fstream>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/run_info.h"
#include "cagex/report/report.h"
#include "report_model.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace cagex::reporting {

namespace {

Cell header_cell(const std::string& text) {
  Cell c;
  c.text = text;
  c.header = true;
  return c;
}

Cell cell(const std::string& text) {
  Cell c;
  c.text = text;
  return c;
}

Cell number_cell(const json& v) {
  if (v.is_null()) return cell("—");
  return cell(format_number(v.get<double>()));
}

json read_study(const fs::path& dir) {
  const fs::path file = dir / "study.json";
  std::ifstream in(file);
  if (!in) throw Error(ErrorKind::InvalidArgument, dir.string() + ": no study.json (not a cagex study folder)");
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::ParseError, file.string() + ": " + e.what());
  }
  if (!j.is_object() || !j.contains("configurations") || !j.at("configurations").is_array() ||
      !j.contains("recommendation"))
    throw Error(ErrorKind::ParseError, file.string() + ": not a study (no configurations or recommendation)");
  return j;
}

bool failed(const json& c) { return c.value("status", std::string("ok")) == "failed"; }

Document study_document(const json& j, const fs::path& dir, const fs::path& html, const StudyFigures* fig,
                        bool pdf) {
  Document doc;
  doc.title = "Cage Explorer study: " + dir.filename().string();
  doc.lines.push_back("Made " + utc_now() + " by cagex study " + program_version() + ".");
  if (j.contains("inputs")) {
    const json& in = j.at("inputs");
    auto name = [](const json& v) { return fs::path(v.get<std::string>()).filename().string(); };
    std::string line = "S0 " + name(in.at("s0")) + ", S1 " + name(in.at("s1")) + ", T0";
    for (const auto& t : in.value("t0", json::array())) line += " " + name(t);
    if (in.contains("reference") && !in.at("reference").empty()) {
      line += ", reference";
      for (const auto& t : in.at("reference")) line += " " + name(t);
    }
    doc.lines.push_back(line + ".");
  }
  if (j.contains("machine")) {
    const json& m = j.at("machine");
    doc.lines.push_back("Machine: " + m.value("cpu", std::string("unknown CPU")) + ", " +
                        std::to_string(m.value("cores", 0)) + " hardware threads.");
  }
  if (j.contains("jobs")) {
    const json& jb = j.at("jobs");
    doc.lines.push_back("Run as " + std::to_string(jb.value("total", 0)) + " independent jobs of a manifest (" +
                        jb.value("manifest", std::string()) + "), collected " + utc_now() + ".");
  }
  const json& configs = j.at("configurations");
  const bool with_reference = j.value("ranked_by", "") == "error_rms_offset_removed";
  const int n_failed = j.value("failed", 0);

  Section rec{"recommendation", "Recommendation", {}, false};
  rec.blocks.push_back({Block::Kind::Paragraph, j.at("recommendation").get<std::string>(), {}, {}});
  if (n_failed > 0)
    rec.blocks.push_back({Block::Kind::Warning,
                          std::to_string(n_failed) + " of " + std::to_string(configs.size()) +
                              " configurations failed; they are ranked last and listed under Failed configurations.",
                          {},
                          {}});
  rec.blocks.push_back({Block::Kind::Paragraph,
                        "Ranking rule: " + j.value("rule", std::string()) + ". The cross-validated residual fits the cage on " +
                            std::to_string(j.value("folds", 0) - 1) + " of " + std::to_string(j.value("folds", 0)) +
                            " spatial folds of the source's vertices and measures it on the held-out fold, so that a "
                            "cage with more vertices is not favoured for fitting the source more closely.",
                        {},
                        {}});
  if (with_reference)
    rec.blocks.push_back(
        {Block::Kind::Paragraph,
         "Why the error with the mean offset removed: a translation of the whole answer against the reference "
         "(a reference posed with one vertex pinned, or placed elsewhere) is not something a configuration controls, "
         "and where it is large it dominates the raw RMS error, which then orders the configurations by how they "
         "happen to shift the centre rather than by the shape they make (Sumner's cat -> lion: 0.185-0.216 raw over "
         "108 configurations, 0.047-0.080 with the offset removed; BENCHMARKS.md). The raw RMS error is in the "
         "table and breaks ties.",
         {},
         {}});
  if (j.contains("without_reference")) {
    const json& w = j.at("without_reference");
    const json& b = j.at("lowest_error");
    std::string text = "Without the reference the rule would pick " + w.at("label").get<std::string>() + " (rank " +
                       std::to_string(w.at("rank").get<int>()) + " here, error " +
                       format_number(w.at("error_rms_offset_removed").get<double>()) +
                       " offset removed); the lowest offset-removed error of the grid is " +
                       b.at("label").get<std::string>() + "'s, " +
                       format_number(b.at("error_rms_offset_removed").get<double>()) + " (rank " +
                       std::to_string(b.at("rank").get<int>()) + ").";
    if (j.contains("by_raw_error")) {
      const json& r = j.at("by_raw_error");
      text += " Ranked by the raw RMS error instead, the first would be " + r.at("label").get<std::string>() +
              " (raw " + format_number(r.at("error_rms").get<double>()) + ", offset removed " +
              format_number(r.at("error_rms_offset_removed").get<double>()) + ", rank " +
              std::to_string(r.at("rank").get<int>()) + " here).";
    }
    rec.blocks.push_back({Block::Kind::Paragraph, text, {}, {}});
  }
  doc.sections.push_back(rec);

  if (fig && (fig->models || fig->chart || !fig->notes.empty())) {
    Section pics{"pictures", "Pictures", {}, false};
    if (fig->models) pics.blocks.push_back({Block::Kind::Pictures, fig->models_caption, {}, {*fig->models}});
    if (fig->chart) pics.blocks.push_back({Block::Kind::Pictures, fig->chart_caption, {}, {*fig->chart}});
    for (const std::string& n : fig->notes)
      pics.blocks.push_back({Block::Kind::Paragraph, "Not pictured: " + n + ".", {}, {}});
    doc.sections.push_back(pics);
  }

  Section rank{"ranking", "Ranking", {}, false};
  Table t;
  t.caption = "Every configuration, best first (click a header to sort). Each name links to its run folder "
              "(cagex report on it shows its pictures). Residuals and errors are relative to the bounding-box "
              "diagonal of S1 and of the reference.";
  t.full_width = true;
  t.sortable = true;
  Row head;
  // The PDF shows the configuration by its label ("mvc, joint:20, smoothness
  // 0.1": it wraps at its spaces) instead of its name and four axis columns,
  // and shortens the headers, so that the numbers fit their cells.
  head.push_back(header_cell("Rank"));
  head.push_back(header_cell("Configuration"));
  if (pdf) head.back().pdf_width = 19;  // "mvc, joint:20," over "smoothness 0.1"
  if (!pdf)
    for (const char* h : {"Coordinates", "Cage", "Regulariser", "Weight"}) head.push_back(header_cell(h));
  head.push_back(header_cell(pdf ? "Cage verts" : "Cage vertices"));
  head.push_back(header_cell(pdf ? "CV residual" : "CV fit residual"));
  head.push_back(header_cell("Fit residual"));
  if (with_reference) {
    head.push_back(header_cell("Error, offset removed"));
    head.push_back(header_cell(pdf ? "Error (raw)" : "Error (raw RMS)"));
  }
  head.push_back(header_cell(pdf ? "Conformal dist." : "Conformal distortion"));
  head.push_back(header_cell("Folded faces"));
  head.push_back(header_cell(pdf ? "Cage self-int." : "Cage self-intersections"));
  head.push_back(header_cell("Points outside"));
  t.rows.push_back(head);
  // The best value of each measure column (of the configurations that ran).
  auto best_of = [&](const char* key) {
    double b = 0;
    bool any = false;
    for (const json& c : configs)
      if (!failed(c) && c.contains(key) && c.at(key).is_number() && (!any || c.at(key).get<double>() < b)) {
        b = c.at(key).get<double>();
        any = true;
      }
    return b;
  };
  const double best_cv = best_of("cv_residual_relative"), best_error = best_of("error_rms_offset_removed"),
               best_raw = best_of("error_rms"), best_distortion = best_of("conformal_distortion_mean");
  const fs::path base = fs::absolute(html).parent_path();
  for (const json& c : configs) {
    Row r;
    r.push_back(cell(std::to_string(c.at("rank").get<int>())));
    Cell name = cell(c.at("name").get<std::string>());
    const fs::path run = fs::absolute(dir) / "runs" / name.text;
    name.href = run.lexically_normal().lexically_relative(base.lexically_normal()).generic_string() +
                (failed(c) ? "/job.json" : "/metrics.json");
    if (pdf) {
      // "mvc, joint:20," over "smoothness 0.1": no-break spaces elsewhere,
      // so the narrow cell wraps in two lines, not four.
      const std::string nbsp = "\u00a0";
      r.push_back(cell(c.at("coords").get<std::string>() + "," + nbsp + c.at("cage").get<std::string>() + ", " +
                       c.at("regularizer").get<std::string>() + nbsp + format_number(c.at("regularize").get<double>())));
    } else {
      r.push_back(name);
      r.push_back(cell(c.at("coords").get<std::string>()));
      r.push_back(cell(c.at("cage").get<std::string>()));
      r.push_back(cell(c.at("regularizer").get<std::string>()));
      r.push_back(number_cell(c.at("regularize")));
    }
    if (failed(c)) {
      // The PDF's narrow cell says where the error is; the HTML shows it.
      Cell e = cell(pdf ? std::string("failed") : "failed: " + c.value("error", std::string()));
      e.warning = true;
      r.push_back(e);
      const std::size_t rest = head.size() - r.size();
      for (std::size_t i = 0; i < rest; ++i) r.push_back(cell("—"));
      t.rows.push_back(r);
      continue;
    }
    r.push_back(number_cell(c.at("cage_vertices")));
    Cell cv = number_cell(c.at("cv_residual_relative"));
    cv.best = c.at("cv_residual_relative").get<double>() == best_cv;
    r.push_back(cv);
    r.push_back(number_cell(c.at("fit_residual_relative")));
    if (with_reference) {
      Cell e = number_cell(c.at("error_rms_offset_removed"));
      e.best = !c.at("error_rms_offset_removed").is_null() && c.at("error_rms_offset_removed").get<double>() == best_error;
      r.push_back(e);
      Cell w = number_cell(c.at("error_rms"));
      w.best = !c.at("error_rms").is_null() && c.at("error_rms").get<double>() == best_raw;
      r.push_back(w);
    }
    Cell d = number_cell(c.at("conformal_distortion_mean"));
    d.best = c.at("conformal_distortion_mean").get<double>() == best_distortion;
    r.push_back(d);
    for (const char* key : {"inverted_faces", "deformed_cage_self_intersections", "outside_points"}) {
      Cell p = number_cell(c.at(key));
      p.warning = c.at(key).get<int>() != 0;
      r.push_back(p);
    }
    t.rows.push_back(r);
  }
  rank.blocks.push_back({Block::Kind::Table, "", t, {}});
  doc.sections.push_back(rank);

  if (n_failed > 0) {
    Section f{"failed", "Failed configurations", {}, false};
    for (const json& c : configs)
      if (failed(c))
        f.blocks.push_back({Block::Kind::Warning, c.at("label").get<std::string>() + ": " + c.value("error", std::string()),
                            {}, {}});
    doc.sections.push_back(f);
  }

  if (j.contains("jobs")) {
    Section shared{"shared", "Jobs", {}, false};
    const json& jb = j.at("jobs");
    shared.blocks.push_back(
        {Block::Kind::Paragraph,
         "The configurations ran as " + std::to_string(jb.value("total", 0)) +
             " independent jobs (cagex study --run-manifest, locally or as a Slurm array), which share nothing: "
             "each computed its own alignment, cage and coordinates. " +
             std::to_string(jb.value("finished", 0)) + " finished, " + std::to_string(jb.value("failed", 0)) +
             " failed or did not finish.",
         {},
         {}});
    doc.sections.push_back(shared);
  } else if (j.contains("shared")) {
    Section shared{"shared", "Shared work", {}, false};
    Table s;
    s.caption = "Stages computed once and reused by the configurations that share them (the study's cache); " +
                std::to_string(configs.size()) + " separate runs would compute each of them " +
                std::to_string(configs.size()) + " times (the coordinates twice as often: S0 and T0).";
    s.rows.push_back({header_cell("Stage"), header_cell("Computed"), header_cell("Reused")});
    for (const json& c : j.at("shared"))
      s.rows.push_back({cell(c.at("stage").get<std::string>()), number_cell(c.at("computed")),
                        number_cell(c.at("reused"))});
    shared.blocks.push_back({Block::Kind::Table, "", s, {}});
    shared.blocks.push_back({Block::Kind::Paragraph,
                             "The whole study took " + format_number(j.value("seconds", 0.0)) +
                                 " s (reading the inputs excluded).",
                             {},
                             {}});
    doc.sections.push_back(shared);
  }
  return doc;
}

void write_text_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp-" + std::to_string(::getpid());
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw Error(ErrorKind::IoError, path.string() + ": cannot write");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) throw Error(ErrorKind::IoError, path.string() + ": " + ec.message());
}

}  // namespace

StudyReportFiles write_study_report(const fs::path& study_dir, const StudyReportOptions& options) {
  const json j = read_study(study_dir);
  const fs::path html =
      fs::absolute(options.html.empty() ? study_dir / "study.html" : options.html).lexically_normal();
  if (fs::is_directory(html))
    throw Error(ErrorKind::InvalidArgument, html.string() + ": is a folder; give the HTML file's name");
  if (!options.pdf.empty() && fs::is_directory(options.pdf))
    throw Error(ErrorKind::InvalidArgument, options.pdf.string() + ": is a folder; give the PDF file's name");
  std::error_code ec;
  fs::create_directories(html.parent_path(), ec);
  const std::string href = html.stem().string() + "_files";
  const fs::path images = html.parent_path() / href;
  const fs::path tmp_images = html.parent_path() / ("." + href + ".tmp-" + std::to_string(::getpid()));
  fs::remove_all(tmp_images, ec);
  StudyReportFiles files;
  try {
    std::optional<StudyFigures> fig;
    if (options.pictures) fig = render_study_figures(j, study_dir, tmp_images);
    const Document doc = study_document(j, study_dir, html, fig ? &*fig : nullptr, false);
    const std::string text = to_html(doc, tmp_images, false, href);
    if (!options.pdf.empty()) {
      const fs::path pdf = fs::absolute(options.pdf).lexically_normal();
      fs::create_directories(pdf.parent_path(), ec);
      write_pdf(study_document(j, study_dir, html, fig ? &*fig : nullptr, true), tmp_images, pdf, options.paper);
      files.pdf = pdf;
    }
    // The pictures' folder is replaced as a whole, then the HTML that names them.
    fs::remove_all(images, ec);
    if (fig && fig->count > 0) {
      fs::rename(tmp_images, images, ec);
      if (ec) throw Error(ErrorKind::IoError, images.string() + ": " + ec.message());
      files.images_dir = images;
      files.images = fig->count;
    }
    if (fig) files.notes = fig->notes;
    write_text_atomic(html, text);
    files.html = html;
  } catch (...) {
    fs::remove_all(tmp_images, ec);
    throw;
  }
  fs::remove_all(tmp_images, ec);
  return files;
}

}  // namespace cagex::reporting
