// The report of a study folder (report.h, write_study_report): the same
// document tree and HTML writer as the run report, from study.json.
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

Document study_document(const json& j, const fs::path& dir, const fs::path& html) {
  Document doc;
  doc.title = "Cage Explorer study: " + dir.filename().string();
  doc.lines.push_back("Made " + utc_now() + " by cagex study " + program_version() + ".");
  if (j.contains("inputs")) {
    const json& in = j.at("inputs");
    std::string line = "S0 " + in.value("s0", "") + ", S1 " + in.value("s1", "") + ", T0";
    for (const auto& t : in.value("t0", json::array())) line += " " + t.get<std::string>();
    if (in.contains("reference") && !in.at("reference").empty()) {
      line += ", reference";
      for (const auto& t : in.at("reference")) line += " " + t.get<std::string>();
    }
    doc.lines.push_back(line + ".");
  }
  if (j.contains("machine")) {
    const json& m = j.at("machine");
    doc.lines.push_back("Machine: " + m.value("cpu", std::string("unknown CPU")) + ", " +
                        std::to_string(m.value("cores", 0)) + " hardware threads.");
  }
  const json& configs = j.at("configurations");
  const bool with_reference = j.value("ranked_by", "") == "error_rms";

  Section rec{"recommendation", "Recommendation", {}, false};
  rec.blocks.push_back({Block::Kind::Paragraph, j.at("recommendation").get<std::string>(), {}, {}});
  rec.blocks.push_back({Block::Kind::Paragraph,
                        "Ranking rule: " + j.value("rule", std::string()) + ". The cross-validated residual fits the cage on " +
                            std::to_string(j.value("folds", 0) - 1) + " of " + std::to_string(j.value("folds", 0)) +
                            " spatial folds of the source's vertices and measures it on the held-out fold, so that a "
                            "cage with more vertices is not favoured for fitting the source more closely.",
                        {},
                        {}});
  if (j.contains("without_reference")) {
    const json& w = j.at("without_reference");
    const json& b = j.at("lowest_error");
    rec.blocks.push_back(
        {Block::Kind::Paragraph,
         "Without the reference the rule would pick " + w.at("label").get<std::string>() + " (rank " +
             std::to_string(w.at("rank").get<int>()) + " here, error " + format_number(w.at("error_rms").get<double>()) +
             "); the lowest error of the grid is " + b.at("label").get<std::string>() + "'s, " +
             format_number(b.at("error_rms").get<double>()) + ".",
         {},
         {}});
  }
  doc.sections.push_back(rec);

  Section rank{"ranking", "Ranking", {}, false};
  Table t;
  t.caption = "Every configuration, best first (click a header to sort). Each name links to its run folder "
              "(cagex report on it shows its pictures). Residuals and errors are relative to the bounding-box "
              "diagonal of S1 and of the reference.";
  t.full_width = true;
  t.sortable = true;
  Row head;
  for (const char* h : {"Rank", "Configuration", "Coordinates", "Cage", "Regulariser", "Weight", "Cage vertices",
                        "CV fit residual", "Fit residual"})
    head.push_back(header_cell(h));
  if (with_reference) head.push_back(header_cell("Error to reference"));
  for (const char* h : {"Conformal distortion", "Folded faces", "Cage self-intersections", "Points outside"})
    head.push_back(header_cell(h));
  t.rows.push_back(head);
  // The best value of each measure column.
  auto best_of = [&](const char* key) {
    double b = 0;
    bool any = false;
    for (const json& c : configs)
      if (c.contains(key) && c.at(key).is_number() && (!any || c.at(key).get<double>() < b)) {
        b = c.at(key).get<double>();
        any = true;
      }
    return b;
  };
  const double best_cv = best_of("cv_residual_relative"), best_error = best_of("error_rms"),
               best_distortion = best_of("conformal_distortion_mean");
  const fs::path base = fs::absolute(html).parent_path();
  for (const json& c : configs) {
    Row r;
    r.push_back(cell(std::to_string(c.at("rank").get<int>())));
    Cell name = cell(c.at("name").get<std::string>());
    const fs::path run = fs::absolute(dir) / "runs" / name.text;
    name.href = run.lexically_normal().lexically_relative(base.lexically_normal()).generic_string() + "/metrics.json";
    r.push_back(name);
    r.push_back(cell(c.at("coords").get<std::string>()));
    r.push_back(cell(c.at("cage").get<std::string>()));
    r.push_back(cell(c.at("regularizer").get<std::string>()));
    r.push_back(number_cell(c.at("regularize")));
    r.push_back(number_cell(c.at("cage_vertices")));
    Cell cv = number_cell(c.at("cv_residual_relative"));
    cv.best = c.at("cv_residual_relative").get<double>() == best_cv;
    r.push_back(cv);
    r.push_back(number_cell(c.at("fit_residual_relative")));
    if (with_reference) {
      Cell e = number_cell(c.at("error_rms"));
      e.best = !c.at("error_rms").is_null() && c.at("error_rms").get<double>() == best_error;
      r.push_back(e);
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

  if (j.contains("shared")) {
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

}  // namespace

fs::path write_study_report(const fs::path& study_dir, const fs::path& html_in) {
  const json j = read_study(study_dir);
  const fs::path html = fs::absolute(html_in.empty() ? study_dir / "study.html" : html_in).lexically_normal();
  if (fs::is_directory(html))
    throw Error(ErrorKind::InvalidArgument, html.string() + ": is a folder; give the HTML file's name");
  std::error_code ec;
  fs::create_directories(html.parent_path(), ec);
  const Document doc = study_document(j, study_dir, html);
  const std::string text = to_html(doc, {}, false, "");
  const fs::path tmp = html.string() + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw Error(ErrorKind::IoError, html.string() + ": cannot write");
    }
  }
  fs::rename(tmp, html, ec);
  if (ec) throw Error(ErrorKind::IoError, html.string() + ": " + ec.message());
  return html;
}

}  // namespace cagex::reporting
