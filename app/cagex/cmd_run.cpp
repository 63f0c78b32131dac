// cagex run: the whole transfer (paper Sec. 3.1-3.2, Eq. 4) from files or a
// project file, with optional detail optimisation and interpolation (Sec.
// 3.3-3.4). Outputs appear in --out only when every file is complete.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cagex/error.h"
#include "cagex/project.h"
#include "cagex/vtk/screenshots.h"
#include "command.h"
#ifdef CAGEX_HAVE_DETAIL
#include "cagex/detail_optimization.h"
#include "cagex/interpolation.h"
#endif

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_sigint(int) { g_interrupted.store(true); }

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

struct RunArgs {
  std::string project, save_project;
  std::string s0, s1, out;
  std::vector<std::string> t0, reference;
  std::string cage = "joint", coords = "mvc", fit = "full", regularizer = "linear", align = "auto";
  int cage_vertices = 40, threads = 0;
  double cage_margin = 0.1, regularize = 0.1;
  std::vector<int> flips;
  std::vector<double> matrix;
  bool scale = false, quiet = false, json_progress = false;
  bool optimize = false, screenshots = false, edges = false;
  double omega = -1.0;
  int frames = 0;
  std::string interp = "geodesic";
};

cagex::PipelineParams make_params(const RunArgs& a, CLI::App* sub) {
  using namespace cagex;
  PipelineParams p;
  if (!a.project.empty()) p = read_project(a.project);
  auto given = [&](const char* name) { return sub->count(name) > 0; };
  if (given("--s0")) p.s0 = a.s0;
  if (given("--s1")) p.s1 = a.s1;
  if (given("--t0")) p.t0.assign(a.t0.begin(), a.t0.end());
  if (given("--reference")) p.reference.assign(a.reference.begin(), a.reference.end());
  if (given("--out")) p.out = a.out;
  if (given("--cage")) {
    try {
      p.cage.kind = cage_kind_from_string(a.cage);
    } catch (const Error&) {
      p.cage.kind = CageKind::File;  // anything that is not a kind is a cage file
      p.cage.file = a.cage;
    }
  }
  if (given("--cage-vertices")) p.cage.vertex_budget = a.cage_vertices;
  if (given("--cage-margin")) p.cage.margin = a.cage_margin;
  if (given("--coords")) p.coords = coordinate_kind_from_string(a.coords);
  if (given("--fit")) p.fit.mode = fit_mode_from_string(a.fit);
  if (given("--regularizer")) p.fit.regularizer = regularizer_from_string(a.regularizer);
  if (given("--regularize")) {
    p.fit.weight = a.regularize;
    if (a.regularize == 0.0) p.fit.regularizer = Regularizer::None;
  }
  if (given("--align")) p.align.mode = align_mode_from_string(a.align);
  if (given("--flip")) {
    p.align.flips = {false, false, false};
    for (int k : a.flips) p.align.flips[k] = true;
    if (!given("--align")) p.align.mode = AlignMode::PcaFlips;
  }
  if (given("--align-matrix")) {
    if (a.matrix.size() != 16 && a.matrix.size() != 12)
      throw Error(ErrorKind::InvalidArgument, "--align-matrix: 12 or 16 numbers (row-major) expected, got " +
                                                  std::to_string(a.matrix.size()));
    p.align.matrix.setIdentity();
    for (std::size_t i = 0; i < a.matrix.size(); ++i)
      p.align.matrix(static_cast<int>(i / 4), static_cast<int>(i % 4)) = a.matrix[i];
    if (!given("--align")) p.align.mode = AlignMode::Matrix;
  }
  if (given("--scale")) p.align.scale_to_target = a.scale;
  if (given("--threads")) p.coord_options.threads = a.threads;
  if (given("--optimize")) p.optimize = a.optimize;
  if (given("--omega")) p.omega = a.omega;
  if (given("--frames")) p.frames = a.frames;
  if (given("--interp")) p.interp = a.interp;
  if (p.out.empty()) throw Error(ErrorKind::InvalidArgument, "run: --out DIR is required");
  return p;
}

void run(const RunArgs& a, CLI::App* sub) {
  using namespace cagex;
  PipelineParams params = make_params(a, sub);
  CliProgress progress(a.quiet, a.json_progress);
  g_interrupted.store(false);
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

  PipelineResult result = run_transfer(inputs, params, &progress);
  std::vector<std::pair<std::string, SurfaceMesh>> extra_meshes;
  nlohmann::json extra = {{"read_seconds", read_seconds}};
  if (params.optimize || params.frames > 0) {
#ifdef CAGEX_HAVE_DETAIL
    // Paper Sec. 3.3-3.4 on the first target.
    const SurfaceMesh& T0 = inputs.t0.front();
    SurfaceMesh end = result.targets.front().T1;
    const std::string ext = ".obj";
    if (params.optimize) {
      const auto t = std::chrono::steady_clock::now();
      DetailOptions d;
      if (params.omega > 0) d.omega = params.omega;
      const DetailResult dr = optimize_detail(T0, end.V, d, &progress);
      end.V = dr.X;
      extra_meshes.emplace_back("T_op" + ext, end);
      extra["optimize"] = {{"omega", d.omega},
                           {"iterations", dr.iterations},
                           {"converged", dr.converged},
                           {"energy", dr.energy},
                           {"detail_loss_mean_before", dr.detail_loss_mean_before},
                           {"detail_loss_max_before", dr.detail_loss_max_before},
                           {"detail_loss_mean_after", dr.detail_loss_mean_after},
                           {"detail_loss_max_after", dr.detail_loss_max_after},
                           {"seconds_factorize", dr.seconds_factorize},
                           {"seconds_solve", dr.seconds_solve},
                           {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count()}};
      const std::vector<int> inv = inverted_faces(T0, end.V);
      if (!inv.empty())
        result.warnings.push_back("optimize: " + std::to_string(inv.size()) + " faces of T_op are inverted relative to T0");
    }
    if (params.frames > 0) {
      const auto t = std::chrono::steady_clock::now();
      InterpolationOptions io;
      io.method = interpolation_method_from_string(params.interp);
      io.frames = params.frames;
      const InterpolationResult ir = interpolate(T0, end.V, io, &progress);
      for (std::size_t f = 0; f < ir.frames.size(); ++f) {
        SurfaceMesh m = T0;
        m.V = ir.frames[f];
        char name[32];
        std::snprintf(name, sizeof name, "frame_%02zu", f);
        extra_meshes.emplace_back(name + ext, m);
      }
      extra["interpolation"] = {{"method", params.interp},
                                {"frames", params.frames},
                                {"iterations", ir.iterations},
                                {"energy", ir.energy},
                                {"edge_length_deviation_max", ir.edge_length_deviation_max},
                                {"edge_length_deviation_mean", ir.edge_length_deviation_mean},
                                {"cg_iterations", ir.cg_iterations},
                                {"seconds_start", ir.seconds_start},
                                {"seconds_preconditioner", ir.seconds_preconditioner},
                                {"seconds_refine", ir.seconds_refine},
                                {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count()}};
    }
#else
    throw Error(ErrorKind::InvalidArgument, "run: --optimize and --frames need the detail library, not built");
#endif
  }
  check_cancelled(&progress, "write");
  progress.report("write", 0.0);
  const std::vector<std::string> names = write_pipeline_outputs(params, result, extra_meshes, extra);
  progress.report("write", 1.0);
  progress.finish();
  if (!a.save_project.empty()) write_project(a.save_project, params);
  if (a.screenshots) {
    // Rendered from the finished outputs (the same code as `cagex render DIR`),
    // so the pictures show exactly what was written. Needs an X display.
    vtk::ScreenshotOptions shots;
    shots.edges = a.edges;
    const auto pngs = vtk::write_run_screenshots(params.out, shots);
    if (!a.quiet)
      std::cout << "wrote " << pngs.size() << " screenshots to " << (params.out / "screenshots").string()
                << "\n";
  }

  if (!a.quiet) {
    for (const auto& w : result.warnings) std::cerr << "cagex: warning: " << w << "\n";
    std::ostringstream os;
    os.precision(4);
    os << "wrote " << names.size() << " files to " << params.out.string() << "; cage " << result.cage.num_vertices()
       << " vertices, fit residual " << result.fit.residual_relative << " of S1's diagonal";
    for (std::size_t k = 0; k < result.targets.size(); ++k)
      if (result.targets[k].error)
        os << "; target " << k << " error " << result.targets[k].error->rms << " (T0: "
           << result.targets[k].do_nothing_error->rms << ")";
    std::cout << os.str() << "\n";
  }
}

void setup(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand(
      "run", "Transfer the pose change S0 -> S1 onto T0 through a shared cage (align, cage, fit, transfer)");
  sub->add_option("project", args->project, "Project file (JSON); command-line options override it")
      ->check(CLI::ExistingFile);
  sub->add_option("--s0", args->s0, "Source model, rest pose");
  sub->add_option("--s1", args->s1, "Source model, deformed pose (same vertices and faces as S0)");
  sub->add_option("--t0", args->t0, "Target model (repeat for several targets: one cage for all)");
  sub->add_option("--reference", args->reference,
                  "Known answer for each target (same vertex order): RMS/max error in metrics.json");
  sub->add_option("--out", args->out, "Output folder");
  sub->add_option("--cage", args->cage, "box|icosahedron|sphere42|sphere162|custom|joint or a cage FILE")
      ->capture_default_str();
  sub->add_option("--cage-vertices", args->cage_vertices, "Vertex budget of custom and joint cages")
      ->capture_default_str()->check(CLI::Range(4, 100000));
  sub->add_option("--cage-margin", args->cage_margin, "Relative enlargement of the cage")
      ->capture_default_str()->check(CLI::Range(0.0, 10.0));
  sub->add_option("--coords", args->coords, "mvc|gc|hc")->capture_default_str();
  sub->add_option("--fit", args->fit,
                  "paper (Eq. 4, phi only) | displacement (fit the pose change) | full (Gauss-Newton on the full map)")
      ->capture_default_str();
  sub->add_option("--regularizer", args->regularizer, "linear (towards the rest cage under the source's best-fit linear map) | affine (the same, translation left to the data) | tikhonov (towards the rest cage) | smoothness (cage-edge cotangent energy) | none")
      ->capture_default_str();
  sub->add_option("--regularize", args->regularize, "Scale-free regularisation weight mu; 0 turns it off")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  sub->add_option("--align", args->align, "auto|pca|pca-flips|matrix|none")->capture_default_str();
  sub->add_option("--flip", args->flips, "Flip 180 degrees about principal axis 0, 1 or 2 (repeatable)")
      ->check(CLI::Range(0, 2));
  sub->add_option("--align-matrix", args->matrix, "Explicit 4x4 (or 3x4) row-major matrix applied to S0 and S1")
      ->expected(12, 16);
  sub->add_flag("--scale", args->scale, "Scale the sources uniformly to the target's size");
  sub->add_option("--threads", args->threads, "Threads for the coordinates (0: all)");
  sub->add_flag("--optimize", args->optimize, "Detail-preserving optimisation (paper Eq. 5): writes T_op");
  sub->add_option("--omega", args->omega, "Weight of the optimisation's data term");
  sub->add_option("--frames", args->frames, "Intermediate frames between T0 and the result")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--interp", args->interp, "geodesic (paper Eq. 6) | arap | linear")->capture_default_str();
  sub->add_option("--save-project", args->save_project, "Also write the parameters used as a project file");
  sub->add_flag("--screenshots", args->screenshots,
                "Render one PNG per stage output and colour map into DIR/screenshots (needs an X display)");
  sub->add_flag("--edges", args->edges, "With --screenshots: draw polygon edges (e.g. of quad meshes)");
  sub->add_flag("--quiet", args->quiet, "No progress or summary");
  sub->add_flag("--json-progress", args->json_progress, "Progress as JSON lines on stderr");
  sub->callback([args, sub] { run(*args, sub); });
}

const bool registered = cagex::cli::register_command(20, &setup);

}  // namespace
