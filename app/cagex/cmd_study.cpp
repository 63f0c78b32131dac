// cagex study: a grid of configurations (coordinates x cage x regulariser x
// weight) on one transfer, run through lib/core's run_study with the shared
// stages computed once; one `cagex run` folder per configuration, study.json
// with the ranking, and the study report (lib/report).
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/pipeline/run_info.h"
#include "cagex/pipeline/study.h"
#include "cagex/report/report.h"
#include "command.h"
#include "parameter_options.h"

namespace fs = std::filesystem;

namespace {

struct StudyArgs {
  std::string study_file, s0, s1, out;
  std::vector<std::string> t0, reference;
  std::vector<std::string> coords, cage, regularizer, regularize;
  int folds = 5;
  bool quiet = false, json_progress = false;
  cagex::cli::ParameterOptions parameters;
};

// The keys the axes set: not offered as single-value options.
const std::set<std::string> kAxisKeys = {"coordinates.kind", "fit.regularizer", "fit.weight"};

void run(const StudyArgs& a, CLI::App* sub) {
  using namespace cagex;
  StudySpec spec;
  if (!a.study_file.empty()) spec = read_study_file(a.study_file);
  auto given = [&](const char* name) { return sub->count(name) > 0; };
  PipelineParams& base = spec.base;
  if (given("--s0")) base.s0 = a.s0;
  if (given("--s1")) {
    base.s1 = a.s1;
    base.s1_frames.clear();
  }
  if (given("--t0")) base.t0.assign(a.t0.begin(), a.t0.end());
  if (given("--reference")) base.reference.assign(a.reference.begin(), a.reference.end());
  if (given("--out")) base.out = a.out;
  cli::apply_parameter_options(a.parameters, base);
  if (given("--coords")) spec.axes.coords = a.coords;
  if (given("--cage")) spec.axes.cage = a.cage;
  if (given("--regularizer")) spec.axes.regularizer = a.regularizer;
  if (given("--regularize")) spec.axes.regularize = a.regularize;
  if (given("--folds")) spec.folds = a.folds;
  if (base.out.empty()) throw Error(ErrorKind::InvalidArgument, "study: --out DIR is required");
  if (!base.s1_frames.empty())
    throw Error(ErrorKind::InvalidArgument, "study: a source sequence is not studied; give one pose as s1");
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (base.coord_options.threads > cores) base.coord_options.threads = cores;

  // Every axis value is checked before anything is read or computed.
  std::vector<StudyConfig> configs = study_configurations(base, spec.axes);
  const fs::path out = base.out;
  {
    std::error_code ec;
    if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && (fs::is_empty(out, ec) || fs::exists(out / "study.json", ec))))
      throw Error(ErrorKind::InvalidArgument,
                  out.string() + ": exists and is neither empty nor an earlier study's folder (no study.json)");
    fs::remove_all(out / "runs", ec);
    fs::remove_all(out / "projects", ec);
    fs::create_directories(out / "runs", ec);
    fs::create_directories(out / "projects", ec);
    if (ec) throw Error(ErrorKind::IoError, out.string() + ": cannot create: " + ec.message());
  }

  const PipelineInputs inputs = read_pipeline_inputs(base);
  StudyCache cache;
  StudyOptions options;
  options.folds = spec.folds;
  std::size_t done = 0;
  options.on_result = [&](const StudyEntry& e, const PipelineResult& r) {
    PipelineParams p = e.config.params;
    p.s0 = base.s0;
    p.s1 = base.s1;
    p.t0 = base.t0;
    p.reference = base.reference;
    p.out = out / "runs" / e.config.name;
    const StudyMeasures& m = e.measures;
    nlohmann::json study = {{"configuration", e.config.name},
                            {"cv_residual_relative", m.cv_residual_relative},
                            {"folds", spec.folds},
                            {"conformal_distortion_mean", m.conformal_distortion_mean},
                            {"seconds", e.seconds}};
    write_pipeline_outputs(p, r, nlohmann::json{{"study", study}});
    // The configuration as a project file: `cagex run projects/NAME.json`
    // (or File > Open project) makes that run again.
    write_project(out / "projects" / (e.config.name + ".json"), p);
    ++done;
    if (a.json_progress) {
      std::fprintf(stderr, "{\"stage\": \"study\", \"fraction\": %.4f, \"configuration\": \"%s\"}\n",
                   static_cast<double>(done) / static_cast<double>(configs.size()), e.config.name.c_str());
      std::fflush(stderr);
    } else if (!a.quiet) {
      std::ostringstream os;
      os.precision(4);
      os << "[" << done << "/" << configs.size() << "] " << e.config.label << ": cv residual "
         << m.cv_residual_relative;
      if (m.error_rms) os << ", error " << *m.error_rms;
      os << ", folded " << m.inverted_faces << " (" << e.seconds << " s)";
      std::cerr << os.str() << "\n";
    }
  };
  const StudyResult result = run_study(inputs, configs, options, cache);

  nlohmann::json j = study_json(result);
  auto paths = [](const std::vector<fs::path>& v) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& p : v) list.push_back(p.generic_string());
    return list;
  };
  j["inputs"] = {{"s0", base.s0.generic_string()},
                 {"s1", base.s1.generic_string()},
                 {"t0", paths(base.t0)},
                 {"reference", paths(base.reference)}};
  j["axes"] = {{"coords", spec.axes.coords},
               {"cage", spec.axes.cage},
               {"regularizer", spec.axes.regularizer},
               {"regularize", spec.axes.regularize}};
  j["machine"] = run_info_json(base.coord_options.threads)["machine"];
  j["base"] = project_to_json(base, out);
  {
    const fs::path file = out / "study.json";
    const fs::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
    std::ofstream o(tmp);
    o << j.dump(2) << "\n";
    o.close();
    std::error_code ec;
    if (!o) throw Error(ErrorKind::IoError, file.string() + ": cannot write");
    fs::rename(tmp, file, ec);
    if (ec) throw Error(ErrorKind::IoError, file.string() + ": " + ec.message());
  }
  const fs::path html = reporting::write_study_report(out);
  if (!a.quiet) {
    std::cout << result.recommendation << "\n";
    std::cout << "wrote " << result.ranked.size() << " run folders to " << (out / "runs").string() << ", "
              << (out / "study.json").string() << " and " << html.string() << " (" << result.seconds << " s)\n";
  }
}

void setup(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* sub = app.add_subcommand(
      "study",
      "Run a grid of configurations (coordinates x cage x regulariser x weight) on one transfer, sharing the "
      "alignment, the cages and the coordinates; rank them and recommend one (one run folder each, study.json, "
      "study.html)");
  sub->add_option("study", args->study_file,
                  "Study file: a project file, optionally with a \"study\" object of axes (README); options override it")
      ->check(CLI::ExistingFile);
  sub->add_option("--s0", args->s0, "Source model, rest pose");
  sub->add_option("--s1", args->s1, "Source model, deformed pose (same vertices and faces as S0)");
  sub->add_option("--t0", args->t0, "Target model (repeat for several targets: one cage for all)");
  sub->add_option("--reference", args->reference, "Known answer for each target: ranks by the error");
  sub->add_option("--out", args->out, "Study folder: runs/<configuration>/, study.json, study.html");
  sub->add_option("--coords", args->coords, "Coordinate kinds, comma-separated: mvc, gc, hc")->delimiter(',');
  sub->add_option("--cage", args->cage,
                  "Cages, comma-separated: box, icosahedron, sphere42, sphere162, joint, custom; joint:N and "
                  "custom:N with a vertex budget N")
      ->delimiter(',');
  sub->add_option("--regularizer", args->regularizer,
                  "Regularisers, comma-separated: linear, affine, tikhonov, smoothness, none")
      ->delimiter(',');
  sub->add_option("--regularize", args->regularize,
                  "Regularisation weights mu, comma-separated (0: no regulariser, as for cagex run)")
      ->delimiter(',');
  sub->add_option("--folds", args->folds, "Cross-validation folds over the source's vertices")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  // Every other stage parameter, as for cagex run (the same table).
  cagex::cli::add_parameter_options(sub, args->parameters, kAxisKeys);
  sub->add_flag("--quiet", args->quiet, "No progress or summary");
  sub->add_flag("--json-progress", args->json_progress,
                "Progress as JSON lines on stderr, one per configuration done (the window's Study panel reads them)");
  sub->callback([args, sub] { run(*args, sub); });
}

const bool registered = cagex::cli::register_command(25, &setup);

}  // namespace
