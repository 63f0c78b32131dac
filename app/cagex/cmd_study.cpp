// cagex study: a grid of configurations (coordinates x cage x regulariser x
// weight) on one transfer, run through lib/core's run_study with the shared
// stages computed once; one `cagex run` folder per configuration, study.json
// with the ranking, and the study report (lib/report). Or the same grid as
// independent jobs: --manifest-only writes each job as a project file plus a
// manifest and a Slurm array script, --run-manifest runs one job (--job N)
// or all of them on the local cores, and --collect ranks the finished jobs.
#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/pipeline/run_info.h"
#include "cagex/pipeline/study.h"
#include "cagex/report/report.h"
#include "cagex/vtk/render.h"
#include "command.h"
#include "parameter_options.h"
#include "report_output.h"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct StudyArgs {
  std::string study_file, s0, s1, out;
  std::vector<std::string> t0, reference;
  std::vector<std::string> coords, cage, regularizer, regularize;
  int folds = 5;
  bool quiet = false, json_progress = false;
  // Manifests.
  bool manifest_only = false;
  std::string run_manifest, collect;
  int job = -1, parallel = 0;
  // The report.
  std::string pdf, paper = "a4";
  bool no_pictures = false;
  cagex::cli::ParameterOptions parameters;
};

// The keys the axes set: not offered as single-value options.
const std::set<std::string> kAxisKeys = {"coordinates.kind", "fit.regularizer", "fit.weight"};

constexpr int kManifestVersion = 1;

void write_json_atomic(const fs::path& file, const json& j) {
  const fs::path tmp = file.string() + ".tmp-" + std::to_string(::getpid());
  std::ofstream o(tmp);
  o << j.dump(2) << "\n";
  o.close();
  std::error_code ec;
  if (!o) {
    fs::remove(tmp, ec);
    throw cagex::Error(cagex::ErrorKind::IoError, file.string() + ": cannot write");
  }
  fs::rename(tmp, file, ec);
  if (ec) throw cagex::Error(cagex::ErrorKind::IoError, file.string() + ": " + ec.message());
}

json read_json(const fs::path& file, const std::string& what) {
  std::ifstream in(file);
  if (!in) throw cagex::Error(cagex::ErrorKind::FileNotFound, file.string() + ": no " + what);
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw cagex::Error(cagex::ErrorKind::ParseError, file.string() + ": " + e.what());
  }
}

json path_list(const std::vector<fs::path>& v) {
  json list = json::array();
  for (const auto& p : v) list.push_back(fs::absolute(p).lexically_normal().generic_string());
  return list;
}

json inputs_json(const cagex::PipelineParams& base) {
  return {{"s0", fs::absolute(base.s0).lexically_normal().generic_string()},
          {"s1", fs::absolute(base.s1).lexically_normal().generic_string()},
          {"t0", path_list(base.t0)},
          {"reference", path_list(base.reference)}};
}

json axes_json(const cagex::StudyAxes& axes) {
  return {{"coords", axes.coords}, {"cage", axes.cage}, {"regularizer", axes.regularizer},
          {"regularize", axes.regularize}};
}

// The study report, with pictures when an X display opens (else a note).
void write_report(const fs::path& out, const StudyArgs& a) {
  cagex::reporting::StudyReportOptions o;
  o.pdf = a.pdf;
  o.paper = cagex::reporting::paper_from_string(a.paper);
  o.pictures = !a.no_pictures;
  cagex::cli::write_study_report_and_say(out, o, a.quiet);
}

// The base, the axes and the folds from the study file and the options.
cagex::StudySpec resolve_spec(const StudyArgs& a, CLI::App* sub) {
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
  return spec;
}

// DIR must be new, empty, or an earlier study's (study.json or manifest.json);
// its runs/, projects/ and logs/ are replaced.
void prepare_folder(const fs::path& out) {
  using namespace cagex;
  std::error_code ec;
  if (fs::exists(out, ec) &&
      !(fs::is_directory(out, ec) && (fs::is_empty(out, ec) || fs::exists(out / "study.json", ec) ||
                                      fs::exists(out / "manifest.json", ec))))
    throw Error(ErrorKind::InvalidArgument,
                out.string() + ": exists and is neither empty nor an earlier study's folder (no study.json)");
  for (const char* d : {"runs", "projects", "logs"}) fs::remove_all(out / d, ec);
  for (const char* f : {"study.json", "manifest.json", "jobs.txt", "slurm.sbatch"}) fs::remove(out / f, ec);
  fs::create_directories(out / "runs", ec);
  fs::create_directories(out / "projects", ec);
  if (ec) throw Error(ErrorKind::IoError, out.string() + ": cannot create: " + ec.message());
}

// A configuration's project file: `cagex run projects/NAME.json` (or File >
// Open project) makes that run again; a manifest's job runs it.
cagex::PipelineParams config_project(const cagex::PipelineParams& base, const cagex::StudyConfig& c,
                                     const fs::path& out) {
  cagex::PipelineParams p = c.params;
  p.s0 = base.s0;
  p.s1 = base.s1;
  p.t0 = base.t0;
  p.reference = base.reference;
  p.out = out / "runs" / c.name;
  return p;
}

// What a configuration leaves in runs/NAME/: cagex run's outputs (with the
// study's measures in metrics.json under "study") and job.json (the entry: its
// measures, or its error).
void write_entry_outputs(const cagex::PipelineParams& p, const cagex::StudyEntry& e, const cagex::PipelineResult& r,
                         int folds) {
  const cagex::StudyMeasures& m = e.measures;
  json study = {{"configuration", e.config.name},
                {"cv_residual_relative", m.cv_residual_relative},
                {"folds", folds},
                {"conformal_distortion_mean", m.conformal_distortion_mean},
                {"seconds", e.seconds}};
  cagex::write_pipeline_outputs(p, r, json{{"study", study}});
  write_json_atomic(p.out / "job.json", cagex::study_entry_json(e));
}

void write_failed_entry(const fs::path& run, const cagex::StudyEntry& e) {
  std::error_code ec;
  fs::create_directories(run, ec);
  if (ec) throw cagex::Error(cagex::ErrorKind::IoError, run.string() + ": cannot create: " + ec.message());
  write_json_atomic(run / "job.json", cagex::study_entry_json(e));
}

void report_failures(const cagex::StudyResult& res) {
  if (res.failed == 0) return;
  for (const cagex::StudyEntry& e : res.ranked)
    if (e.failed()) {
      std::cerr << "cagex: error: study: " << res.failed << " of " << res.ranked.size()
                << " configurations failed (study.json lists them), the first: " << e.config.label << ": " << e.error
                << "\n";
      break;
    }
  cagex::cli::set_exit_code(3);
}

void progress_line(const StudyArgs& a, std::size_t done, std::size_t total, const cagex::StudyEntry& e) {
  if (a.json_progress) {
    std::fprintf(stderr, "{\"stage\": \"study\", \"fraction\": %.4f, \"configuration\": \"%s\"%s}\n",
                 static_cast<double>(done) / static_cast<double>(total), e.config.name.c_str(),
                 e.failed() ? ", \"failed\": true" : "");
    std::fflush(stderr);
  } else if (!a.quiet) {
    std::ostringstream os;
    os.precision(4);
    os << "[" << done << "/" << total << "] " << e.config.label << ": ";
    if (e.failed()) {
      os << "failed: " << e.error;
    } else {
      const cagex::StudyMeasures& m = e.measures;
      os << "cv residual " << m.cv_residual_relative;
      if (m.error_rms) os << ", error " << *m.error_rms_offset_removed << " (raw " << *m.error_rms << ")";
      os << ", folded " << m.inverted_faces << " (" << std::round(e.seconds * 100) / 100 << " s)";
    }
    std::cerr << os.str() << "\n";
  }
}

// A project with a cage correction (the window's cage editing): it applies to
// the configurations with the project's own cage only (study_configurations).
void say_cage_correction(const StudyArgs& a, const cagex::PipelineParams& base,
                         const std::vector<cagex::StudyConfig>& configs) {
  if (a.quiet || base.cage_correction.empty()) return;
  const auto kept = std::count_if(configs.begin(), configs.end(), [](const cagex::StudyConfig& c) { return c.cage_corrected; });
  std::cerr << "cagex: note: the project's cage correction (" << base.cage_correction.size()
            << " vertices) was made on its own cage: it applies to " << kept << " of " << configs.size()
            << " configurations (those with that cage); the others run without it\n";
}

// ---- In one process, sharing what the configurations share.

void run_in_process(const StudyArgs& a, CLI::App* sub) {
  using namespace cagex;
  const StudySpec spec = resolve_spec(a, sub);
  const PipelineParams& base = spec.base;
  // Every axis value is checked before anything is read or computed.
  const std::vector<StudyConfig> configs = study_configurations(base, spec.axes);
  say_cage_correction(a, base, configs);
  const fs::path out = base.out;
  prepare_folder(out);

  const PipelineInputs inputs = read_pipeline_inputs(base);
  StudyCache cache;
  StudyOptions options;
  options.folds = spec.folds;
  std::size_t done = 0;
  options.on_result = [&](const StudyEntry& e, const PipelineResult& r) {
    const PipelineParams p = config_project(base, e.config, out);
    write_entry_outputs(p, e, r, spec.folds);
    write_project(out / "projects" / (e.config.name + ".json"), p);
    progress_line(a, ++done, configs.size(), e);
  };
  options.on_failure = [&](const StudyEntry& e) {
    const PipelineParams p = config_project(base, e.config, out);
    std::error_code ec;
    fs::remove_all(p.out, ec);  // what a failed on_result may have begun
    write_failed_entry(p.out, e);
    write_project(out / "projects" / (e.config.name + ".json"), p);
    progress_line(a, ++done, configs.size(), e);
  };
  const StudyResult result = run_study(inputs, configs, options, cache);

  json j = study_json(result);
  j["inputs"] = inputs_json(base);
  j["axes"] = axes_json(spec.axes);
  j["machine"] = run_info_json(base.coord_options.threads)["machine"];
  j["base"] = project_to_json(base, out);
  write_json_atomic(out / "study.json", j);
  if (!a.quiet) {
    std::cout << result.recommendation << "\n";
    std::cout << "wrote " << result.ranked.size() << " run folders to " << (out / "runs").string() << " and "
              << (out / "study.json").string() << " (" << std::round(result.seconds * 100) / 100 << " s)\n";
  }
  write_report(out, a);
  report_failures(result);
}

// ---- Manifests: every configuration an independent job.

fs::path self_program() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("cagex") : p;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void write_text(const fs::path& file, const std::string& text, bool executable = false) {
  std::ofstream o(file);
  o << text;
  o.close();
  if (!o) throw cagex::Error(cagex::ErrorKind::IoError, file.string() + ": cannot write");
  if (executable) ::chmod(file.c_str(), 0755);
}

void write_manifest(const StudyArgs& a, CLI::App* sub) {
  using namespace cagex;
  const StudySpec spec = resolve_spec(a, sub);
  const PipelineParams& base = spec.base;
  const std::vector<StudyConfig> configs = study_configurations(base, spec.axes);
  say_cage_correction(a, base, configs);
  // The jobs read the inputs; they must be there (checked here, not read).
  std::vector<fs::path> files{base.s0, base.s1};
  files.insert(files.end(), base.t0.begin(), base.t0.end());
  files.insert(files.end(), base.reference.begin(), base.reference.end());
  for (const fs::path& f : files) {
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) throw Error(ErrorKind::FileNotFound, f.string() + ": no such file");
  }
  const fs::path out = fs::absolute(base.out).lexically_normal();
  prepare_folder(out);
  std::error_code ec;
  fs::create_directories(out / "logs", ec);
  json jobs = json::array();
  std::string list;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const StudyConfig& c = configs[i];
    const PipelineParams p = config_project(base, c, out);
    write_project(out / "projects" / (c.name + ".json"), p);
    json job = {{"index", i},
                {"name", c.name},
                {"label", c.label},
                {"coords", c.coords},
                {"cage", c.cage},
                {"regularizer", c.regularizer},
                {"regularize", c.params.fit.weight}};
    job["project"] = "projects/" + c.name + ".json";
    job["run"] = "runs/" + c.name;
    jobs.push_back(job);
    list += (out / "projects" / (c.name + ".json")).string() + "\n";
  }
  const fs::path manifest = out / "manifest.json";
  const fs::path program = self_program();
  json m = {{"cagex_study_manifest", kManifestVersion},
            {"program", program.string()},
            {"folds", spec.folds},
            {"inputs", inputs_json(base)},
            {"axes", axes_json(spec.axes)},
            {"base", project_to_json(base, out)},
            {"jobs", jobs}};
  write_json_atomic(manifest, m);
  write_text(out / "jobs.txt", list);
  const std::string n = std::to_string(configs.size());
  std::ostringstream sb;
  sb << "#!/bin/sh\n"
     << "# " << n << " cagex study jobs as a Slurm job array (written by cagex study --manifest-only).\n"
     << "# Submit, then rank the finished jobs when the array is done:\n"
     << "#   jid=$(sbatch --parsable " << (out / "slurm.sbatch").string() << ")\n"
     << "#   sbatch --dependency=afterany:$jid --wrap \"" << program.string() << " study --collect "
     << out.string() << "\"\n"
     << "# Paths are absolute: the nodes must see this folder, the inputs and the program at the same paths.\n"
     << "#SBATCH --job-name=cagex-study\n"
     << "#SBATCH --array=0-" << configs.size() - 1 << "\n"
     << "#SBATCH --output=" << (out / "logs").string() << "/job_%a.log\n"
     << "#SBATCH --ntasks=1\n"
     << "exec " << shell_quote(program.string()) << " study --run-manifest " << shell_quote(manifest.string())
     << " --job \"$SLURM_ARRAY_TASK_ID\" --quiet\n";
  write_text(out / "slurm.sbatch", sb.str(), true);
  if (!a.quiet)
    std::cout << "wrote " << configs.size() << " jobs: " << manifest.string() << ", " << (out / "jobs.txt").string()
              << ", " << (out / "projects").string() << "/ and " << (out / "slurm.sbatch").string()
              << " (sbatch --array=0-" << configs.size() - 1 << ")\n"
              << "run them: cagex study --run-manifest " << manifest.string()
              << " (all, on the local cores) or --job N (one); rank them: cagex study --collect " << out.string()
              << "\n";
}

struct Manifest {
  fs::path dir, file;
  json j;
};

Manifest read_manifest(const fs::path& given) {
  using namespace cagex;
  std::error_code ec;
  Manifest m;
  m.file = fs::absolute(fs::is_directory(given, ec) ? given / "manifest.json" : given).lexically_normal();
  m.dir = m.file.parent_path();
  m.j = read_json(m.file, "study manifest (cagex study --manifest-only writes manifest.json)");
  if (!m.j.is_object() || m.j.value("cagex_study_manifest", 0) != kManifestVersion || !m.j.contains("jobs") ||
      !m.j.at("jobs").is_array())
    throw Error(ErrorKind::ParseError,
                m.file.string() + ": not a cagex study manifest (version " + std::to_string(kManifestVersion) + ")");
  return m;
}

// A manifest's job as a configuration (its axis values; the parameters come
// from its project file).
cagex::StudyConfig job_config(const json& job, const fs::path& manifest) {
  cagex::StudyConfig c;
  try {
    c.name = job.at("name").get<std::string>();
    c.label = job.at("label").get<std::string>();
    c.coords = job.at("coords").get<std::string>();
    c.cage = job.at("cage").get<std::string>();
    c.regularizer = job.at("regularizer").get<std::string>();
    c.params.fit.weight = job.at("regularize").get<double>();
    std::ostringstream os;
    os.precision(6);
    os << c.params.fit.weight;
    c.regularize = os.str();
  } catch (const json::exception& e) {
    throw cagex::Error(cagex::ErrorKind::ParseError, manifest.string() + ": a job: " + e.what());
  }
  return c;
}

int run_job(const Manifest& m, int index, const StudyArgs& a) {
  using namespace cagex;
  const json& jobs = m.j.at("jobs");
  if (index < 0 || index >= static_cast<int>(jobs.size()))
    throw Error(ErrorKind::InvalidArgument, "--job " + std::to_string(index) + ": the manifest has " +
                                                std::to_string(jobs.size()) + " jobs (0 to " +
                                                std::to_string(static_cast<int>(jobs.size()) - 1) + ")");
  const json& job = jobs.at(static_cast<std::size_t>(index));
  StudyConfig c = job_config(job, m.file);
  const fs::path project = m.dir / job.at("project").get<std::string>();
  const fs::path run = m.dir / job.at("run").get<std::string>();
  PipelineParams p = read_project(project);
  p.out = run;
  c.params = p;
  c.params.out.clear();
  std::error_code ec;
  fs::remove_all(run, ec);
  StudyEntry e = guarded_study_entry(c, [&] {
    const PipelineInputs inputs = read_pipeline_inputs(p);
    PipelineResult r;
    StudyEntry done = run_study_configuration(inputs, c, m.j.value("folds", 5), nullptr, &r);
    write_entry_outputs(p, done, r, m.j.value("folds", 5));
    return done;
  });
  if (e.failed()) {
    fs::remove_all(run, ec);
    write_failed_entry(run, e);
  }
  if (!a.quiet) progress_line(a, static_cast<std::size_t>(index) + 1, jobs.size(), e);
  if (e.failed()) {
    std::cerr << "cagex: error: study job " << index << " (" << c.label << "): " << e.error << "\n";
    return 3;
  }
  return 0;
}

void collect(const fs::path& given, const StudyArgs& a) {
  using namespace cagex;
  const Manifest m = read_manifest(given);
  std::vector<StudyEntry> entries;
  int finished = 0;
  double seconds = 0.0;
  for (const json& job : m.j.at("jobs")) {
    const fs::path file = m.dir / job.at("run").get<std::string>() / "job.json";
    std::error_code ec;
    StudyEntry e;
    if (fs::is_regular_file(file, ec)) {
      e = study_entry_from_json(read_json(file, "job result"));
      if (e.config.name != job.at("name").get<std::string>())
        throw Error(ErrorKind::ParseError, file.string() + ": is the result of " + e.config.name + ", not of " +
                                               job.at("name").get<std::string>());
      ++finished;
    } else {
      e.config = job_config(job, m.file);
      e.error = "did not finish: no " + file.string() + " (see logs/job_" +
                std::to_string(job.at("index").get<int>()) + ".log)";
    }
    seconds += e.seconds;
    entries.push_back(std::move(e));
  }
  const StudyResult res = rank_study_result(std::move(entries), m.j.value("folds", 5));
  json j = study_json(res);
  j.erase("shared");
  j["seconds"] = seconds;
  j["jobs"] = {{"total", m.j.at("jobs").size()},
               {"finished", finished},
               {"failed", res.failed},
               {"manifest", m.file.generic_string()}};
  j["inputs"] = m.j.at("inputs");
  j["axes"] = m.j.at("axes");
  j["base"] = m.j.at("base");
  write_json_atomic(m.dir / "study.json", j);
  if (!a.quiet)
    std::cout << res.recommendation << "\n"
              << "collected " << finished << " of " << m.j.at("jobs").size() << " jobs into "
              << (m.dir / "study.json").string() << "\n";
  write_report(m.dir, a);
  report_failures(res);
}

// Every job of the manifest as its own `cagex study --run-manifest M --job N`
// process, `parallel` at a time, each one's output in logs/job_N.log; then
// collect.
void run_manifest_locally(const Manifest& m, int parallel, const StudyArgs& a) {
  using namespace cagex;
  const std::size_t n = m.j.at("jobs").size();
  if (parallel <= 0) parallel = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::error_code ec;
  fs::create_directories(m.dir / "logs", ec);
  const std::string program = self_program().string();
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, done = 0;
  int failed = 0;
  auto start = [&](std::size_t i) {
    const std::string log = (m.dir / "logs" / ("job_" + std::to_string(i) + ".log")).string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    const std::string index = std::to_string(i), file = m.file.string();
    std::vector<std::string> args{program, "study", "--run-manifest", file, "--job", index};
    std::vector<char*> argv;
    for (std::string& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw Error(ErrorKind::Unavailable, program + ": cannot start a job: " + std::strerror(rc));
    running[pid] = i;
  };
  while (done < n) {
    while (next < n && static_cast<int>(running.size()) < parallel) start(next++);
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw Error(ErrorKind::Unavailable, std::string("study: waiting for the jobs: ") + std::strerror(errno));
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    ++done;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) ++failed;
    if (a.json_progress) {
      std::fprintf(stderr, "{\"stage\": \"study\", \"fraction\": %.4f, \"job\": %zu}\n",
                   static_cast<double>(done) / static_cast<double>(n), i);
      std::fflush(stderr);
    } else if (!a.quiet) {
      std::cerr << "[" << done << "/" << n << "] job " << i << " (" << m.j.at("jobs").at(i).at("label").get<std::string>()
                << "): " << (ok ? "done" : "failed, see logs/job_" + std::to_string(i) + ".log") << "\n";
    }
  }
  (void)failed;
  collect(m.dir, a);
}

void run(const StudyArgs& a, CLI::App* sub) {
  using namespace cagex;
  const int modes = a.manifest_only + !a.run_manifest.empty() + !a.collect.empty();
  if (modes > 1)
    throw Error(ErrorKind::InvalidArgument, "study: give one of --manifest-only, --run-manifest and --collect");
  if (sub->count("--job") && a.run_manifest.empty())
    throw Error(ErrorKind::InvalidArgument, "study: --job N runs a job of --run-manifest M");
  if (!a.run_manifest.empty() || !a.collect.empty()) {
    // The manifest says everything; grid options would be ignored, so they are refused.
    for (const char* o : {"study", "--s0", "--s1", "--t0", "--reference", "--out", "--coords", "--cage",
                          "--regularizer", "--regularize", "--folds"})
      if (sub->count(o))
        throw Error(ErrorKind::InvalidArgument,
                    std::string("study: ") + (std::string(o) == "study" ? "a study file" : o) + " is given by the "
                    "manifest; --run-manifest and --collect take no grid options");
  }
  if (a.manifest_only) return write_manifest(a, sub);
  if (!a.collect.empty()) return collect(a.collect, a);
  if (!a.run_manifest.empty()) {
    const Manifest m = read_manifest(a.run_manifest);
    if (a.job >= 0) {
      const int code = run_job(m, a.job, a);
      if (code) cli::set_exit_code(code);
      return;
    }
    return run_manifest_locally(m, a.parallel, a);
  }
  run_in_process(a, sub);
}

void setup(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* sub = app.add_subcommand(
      "study",
      "Run a grid of configurations (coordinates x cage x regulariser x weight) on one transfer, sharing the "
      "alignment, the cages and the coordinates; rank them and recommend one (one run folder each, study.json, "
      "study.html); or write the grid as independent jobs (a manifest and a Slurm array script) and run or "
      "collect them");
  sub->add_option("study", args->study_file,
                  "Study file: a project file, optionally with a \"study\" object of axes (README); options override it")
      ->check(CLI::ExistingFile);
  sub->add_option("--s0", args->s0, "Source model, rest pose");
  sub->add_option("--s1", args->s1, "Source model, deformed pose (same vertices and faces as S0)");
  sub->add_option("--t0", args->t0, "Target model (repeat for several targets: one cage for all)");
  sub->add_option("--reference", args->reference,
                  "Known answer for each target: ranks by the error with the mean offset removed");
  sub->add_option("--out", args->out, "Study folder: runs/<configuration>/, projects/, study.json, study.html");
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
  sub->add_flag("--manifest-only", args->manifest_only,
                "Run nothing: write each configuration as a job (projects/NAME.json) into --out with manifest.json, "
                "jobs.txt and slurm.sbatch (a Slurm job array)");
  sub->add_option("--run-manifest", args->run_manifest,
                  "Run the jobs of a manifest (its file or folder): one with --job N, else all on the local cores "
                  "(--parallel), then collect them");
  sub->add_option("--job", args->job, "The job to run (0 .. jobs-1; a Slurm array task passes $SLURM_ARRAY_TASK_ID)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--parallel", args->parallel, "Jobs at a time with --run-manifest and no --job (0: one per core)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--collect", args->collect,
                  "Rank the finished jobs of a manifest's folder into its study.json and study report");
  sub->add_option("--pdf", args->pdf, "Also write the study report as PDF (Qt's PDF writer)");
  sub->add_option("--paper", args->paper, "PDF paper size: a4 or letter")->capture_default_str();
  sub->add_flag("--no-pictures", args->no_pictures,
                "No pictures in the study report (they are drawn when an X display opens)");
  sub->add_flag("--quiet", args->quiet, "No progress or summary");
  sub->add_flag("--json-progress", args->json_progress,
                "Progress as JSON lines on stderr, one per configuration done (the window's Study panel reads them)");
  sub->callback([args, sub] { run(*args, sub); });
}

const bool registered = cagex::cli::register_command(25, &setup);

}  // namespace

namespace cagex::cli {

void write_study_report_and_say(const std::filesystem::path& study_dir, reporting::StudyReportOptions options,
                                bool quiet) {
  if (options.pictures) {
    try {
      cagex::vtk::require_display();
    } catch (const Error& e) {
      options.pictures = false;
      if (!quiet) std::cerr << "cagex: note: the study report has no pictures: " << e.what() << "\n";
    }
  }
  const reporting::StudyReportFiles f = reporting::write_study_report(study_dir, options);
  if (quiet) return;
  for (const std::string& n : f.notes) std::cerr << "cagex: note: " << n << "\n";
  std::cout << "wrote " << f.html.string();
  if (f.images) std::cout << " (" << f.images << " pictures)";
  if (!f.pdf.empty()) std::cout << " and " << f.pdf.string();
  std::cout << "\n";
}

}  // namespace cagex::cli
