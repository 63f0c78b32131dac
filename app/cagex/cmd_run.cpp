// cagex run: the whole run (paper Sec. 3: alignment, cage, fit Eq. 4,
// transfer, detail optimisation Eq. 5, interpolation Eq. 6) from files or a
// project file, through lib/core's run_pipeline. Outputs appear in --out
// only when every file is complete.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/pipeline/sequence.h"
#include "cagex/vtk/screenshots.h"
#include "animation_options.h"
#include "command.h"
#include "parameter_options.h"

namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signals{0};
extern "C" void on_sigint(int) {
  g_interrupted.store(true);
  // A second Ctrl-C ends the process at once.
  if (g_signals.fetch_add(1) >= 1) ::_exit(130);
}

// The library polls the cancel flag; a stage that does not poll for a while
// must not keep an interrupted process alive: one second after the signal
// the process ends (exit 130). The output folder is only ever replaced as a
// whole, so nothing half-written is left (the temporary folder is removed by
// the next run).
class InterruptWatchdog {
 public:
  InterruptWatchdog() : thread_([this] { watch(); }) {}
  ~InterruptWatchdog() {
    done_.store(true);
    thread_.join();
  }

 private:
  void watch() {
    int ticks_interrupted = 0;
    while (!done_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      ticks_interrupted = g_interrupted.load() ? ticks_interrupted + 1 : 0;
      if (ticks_interrupted >= 15) {
        static const char msg[] = "cagex: error: interrupted\n";
        (void)!::write(2, msg, sizeof msg - 1);
        ::_exit(130);
      }
    }
  }
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// Stage progress on stderr: a line per stage on a terminal, JSON lines for
// machines, nothing with --quiet. Ctrl-C sets the cancel flag the library polls.
class CliProgress : public cagex::Progress {
 public:
  CliProgress(bool quiet, bool json) : quiet_(quiet), json_(json), tty_(::isatty(2) != 0) {}
  ~CliProgress() override { finish(); }
  void report(const std::string& stage, double fraction) override {
    if (quiet_) return;
    if (json_) {
      const auto now = std::chrono::steady_clock::now();
      if (stage == last_ && fraction < 1.0 && now - last_json_ < std::chrono::milliseconds(100)) return;
      last_json_ = now;
      last_ = stage;
      std::fprintf(stderr, "{\"stage\": \"%s\", \"fraction\": %.3f}\n", stage.c_str(), fraction);
      return;
    }
    if (!tty_) return;
    if (stage != last_) {
      finish();
      last_ = stage;
    }
    std::fprintf(stderr, "\r%-24s %3d%%", stage.c_str(), static_cast<int>(100 * fraction + 0.5));
    open_ = true;
  }
  bool cancelled() const override { return g_interrupted.load(); }
  void finish() {
    if (open_) std::fprintf(stderr, "\n");
    open_ = false;
  }

 private:
  bool quiet_, json_, tty_;
  bool open_ = false;
  std::string last_;
  std::chrono::steady_clock::time_point last_json_{};
};

// The hand-made options; every stage parameter's option is made from the
// parameter table (parameters.h).
struct RunArgs {
  std::string project, save_project;
  std::string s0, out, cage;
  std::vector<std::string> s1;  // one pose, or a sequence (files, folders, patterns)
  std::vector<std::string> t0, reference, sequence_reference;
  std::vector<int> flips;
  std::vector<double> matrix;
  bool quiet = false, json_progress = false, screenshots = false, edges = false;
  cagex::cli::ParameterOptions parameters;  // every stage parameter's option
  cagex::cli::AnimationExportArgs animation;
};

cagex::PipelineParams make_params(const RunArgs& a, CLI::App* sub) {
  using namespace cagex;
  PipelineParams p;
  if (!a.project.empty()) p = read_project(a.project);
  auto given = [&](const char* name) { return sub->count(name) > 0; };
  if (given("--s0")) p.s0 = a.s0;
  if (given("--s1")) {
    const std::vector<std::filesystem::path> frames = expand_sequence(a.s1);
    p.s1 = frames.front();
    p.s1_frames = frames.size() > 1 ? frames : std::vector<std::filesystem::path>{};
  }
  if (given("--t0")) p.t0.assign(a.t0.begin(), a.t0.end());
  if (given("--reference")) p.reference.assign(a.reference.begin(), a.reference.end());
  if (given("--sequence-reference")) p.sequence_reference = expand_sequence(a.sequence_reference);
  if (given("--out")) p.out = a.out;
  if (given("--cage")) {
    const auto& kinds = parameter_info("cage.kind").choices;
    if (std::find(kinds.begin(), kinds.end(), a.cage) != kinds.end() && a.cage != "file") {
      set_parameter(p, "cage.kind", a.cage, "--cage");
    } else {  // anything that is not a kind is a cage file
      p.cage.kind = CageKind::File;
      p.cage.file = a.cage;
    }
  }
  cli::apply_parameter_options(a.parameters, p);
  // --regularize 0 means no regulariser.
  if (given("--regularize") && p.fit.weight == 0.0) p.fit.regularizer = Regularizer::None;
  if (given("--flip")) {
    p.align.flips = {false, false, false};
    for (int k : a.flips) p.align.flips[k] = true;
    if (!given("--align")) p.align.mode = AlignMode::PcaFlips;
  }
  if (given("--align-matrix")) {
    set_parameter(p, "align.matrix", nlohmann::json(a.matrix), "--align-matrix");
    if (!given("--align")) p.align.mode = AlignMode::Matrix;
  }
  if (p.out.empty()) throw Error(ErrorKind::InvalidArgument, "run: --out DIR is required");
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (p.coord_options.threads > cores) {
    if (!a.quiet)
      std::cerr << "cagex: note: --threads " << p.coord_options.threads << " is more than the " << cores
                << " cores; using " << cores << "\n";
    p.coord_options.threads = cores;
  }
  return p;
}

void run(const RunArgs& a, CLI::App* sub) {
  using namespace cagex;
  PipelineParams params = make_params(a, sub);
  // Everything that can be checked before computing is checked now (the
  // parameters were, as they were set: make_params).
  check_output_folder(params.out);
  cli::check_animation_export_args(a.animation);
  if (!a.save_project.empty() && std::filesystem::is_directory(a.save_project))
    throw Error(ErrorKind::InvalidArgument, "--save-project " + a.save_project + ": is a folder, not a file");
  CliProgress progress(a.quiet, a.json_progress);
  g_interrupted.store(false);
  g_signals.store(0);
  InterruptWatchdog watchdog;
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  struct Restore {
    struct sigaction i, t;
    ~Restore() {
      sigaction(SIGINT, &i, nullptr);
      sigaction(SIGTERM, &t, nullptr);
    }
  } restore{old_int, old_term};

  const auto t_read = std::chrono::steady_clock::now();
  progress.report("read", 0.0);
  const PipelineInputs inputs = read_pipeline_inputs(params);
  progress.report("read", 1.0);
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();
  check_cancelled(&progress, "read");

  const PipelineResult result = run_pipeline(inputs, params, &progress);
  check_cancelled(&progress, "write");
  progress.report("write", 0.0);
  const std::vector<std::string> names =
      write_pipeline_outputs(params, result, nlohmann::json{{"read_seconds", read_seconds}});
  progress.report("write", 1.0);
  progress.finish();
  if (!a.save_project.empty()) write_project(a.save_project, params);
  // The run's result first (its warnings and one summary line), then what is
  // made from the written outputs (screenshots, animation files).
  if (!a.quiet) {
    for (const auto& w : result.warnings()) std::cerr << "cagex: warning: " << w << "\n";
    std::ostringstream os;
    os.precision(4);
    os << "wrote " << names.size() << " files to " << params.out.string() << "; cage " << result.cage.num_vertices()
       << " vertices, fit residual " << result.fit.residual_relative << " of S1's diagonal";
    for (std::size_t k = 0; k < result.targets.size(); ++k) {
      const TargetResult& t = result.targets[k];
      if (!t.error) continue;
      os << "; target " << k << " error T1 " << t.error->rms;
      if (t.error_refined) os << ", T_ref " << t.error_refined->rms;
      if (t.error_optimized) os << ", T_op " << t.error_optimized->rms;
      os << " (T0: " << t.do_nothing_error->rms << ")";
    }
    if (result.sequence.frames > 0)
      os << "; sequence of " << result.sequence.frames << " frames, " << 1.0 / result.sequence.seconds_per_frame
         << " frames/s, temporal coherence (output / source acceleration) "
         << result.sequence.targets[0].coherence.ratio
         << (params.local_cages.enabled && !result.targets.empty() && result.targets[0].local
                 ? " (local cages: the parts of frame " + std::to_string(result.local_cages_frame) + ")"
                 : std::string());
    if (result.sequence.frames > 0 && !result.sequence.targets[0].reference_error.empty()) {
      double sum = 0.0;
      for (const auto& e : result.sequence.targets[0].reference_error) sum += e.rms;
      os << ", mean error to the frames' answers " << sum / double(result.sequence.targets[0].reference_error.size());
    }
    std::cout << os.str() << "\n";
  }
  if (a.screenshots) {
    // Rendered from the finished outputs (the same code as `cagex render DIR`),
    // so the pictures show exactly what was written. Needs an X display.
    vtk::ScreenshotOptions shots;
    shots.edges = a.edges;
    std::vector<std::filesystem::path> pngs;
    try {
      pngs = vtk::write_run_screenshots(params.out, shots);
    } catch (const Error& e) {
      throw Error(e.kind(), std::string(e.what()) + " (the run's outputs in " + params.out.string() +
                                " are complete)");
    }
    if (!a.quiet)
      std::cout << "wrote " << pngs.size() << " screenshots to " << (params.out / "screenshots").string()
                << "\n";
  }

  try {
    cli::export_run_animation(params.out, a.animation, a.quiet);
  } catch (const Error& e) {
    throw Error(e.kind(), std::string(e.what()) + " (the run's outputs in " + params.out.string() + " are complete)");
  }

}

void setup(CLI::App& app) {
  using namespace cagex;
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "Transfer the pose change S0 -> S1 onto T0 through a shared cage (align, cage, fit, transfer, detail "
             "optimisation, interpolation)");
  sub->add_option("project", args->project, "Project file (JSON); command-line options override it")
      ->check(CLI::ExistingFile);
  sub->add_option("--s0", args->s0, "Source model, rest pose");
  sub->add_option("--s1", args->s1,
                  "Source model, deformed pose (same vertices and faces as S0); several files, a folder, a printf "
                  "pattern (gallop/%02d.obj) or a glob: a whole sequence, transferred frame by frame");
  sub->add_option("--t0", args->t0, "Target model (repeat for several targets: one cage for all)");
  sub->add_option("--reference", args->reference,
                  "Known answer for each target (same vertex order): RMS/max error in metrics.json");
  sub->add_option("--sequence-reference", args->sequence_reference,
                  "Known answers of a source sequence's frames for the one target, as --s1 takes them (files, a "
                  "folder, a pattern): every frame's error in metrics.json (sequence.targets[0].reference)");
  sub->add_option("--out", args->out, "Output folder");
  {
    const ParameterInfo& kind = parameter_info("cage.kind");
    sub->add_option("--cage", args->cage, parameter_help(kind) + ", or a cage FILE");
  }
  cagex::cli::add_parameter_options(sub, args->parameters);
  sub->add_option("--flip", args->flips, "Flip 180 degrees about principal axis 0, 1 or 2 (repeatable)")
      ->check(CLI::Range(0, 2));
  sub->add_option("--align-matrix", args->matrix, "Explicit 4x4 (or 3x4) row-major matrix applied to S0 and S1")
      ->expected(12, 16);
  sub->add_option("--save-project", args->save_project, "Also write the parameters used as a project file");
  sub->add_flag("--screenshots", args->screenshots,
                "Render one PNG per stage output and colour map into DIR/screenshots (needs an X display)");
  sub->add_flag("--edges", args->edges, "With --screenshots: draw polygon edges (e.g. of quad meshes)");
  cagex::cli::add_animation_export_options(sub, args->animation, "--export-");
  sub->add_flag("--quiet", args->quiet, "No progress or summary");
  sub->add_flag("--json-progress", args->json_progress, "Progress as JSON lines on stderr");
  sub->callback([args, sub] { run(*args, sub); });
}

const bool registered = cagex::cli::register_command(20, &setup);

}  // namespace
