// Issue 15: the defaults of the shape-preserving refinement (refinement.h)
// chosen by leave-one-pose-out on the Sumner pairs horse -> camel (poses
// 01..05, raw error) and cat -> lion (01..04, mean offset removed, as the lion
// poses pin one vertex).
//
//   refinement_sweep [--quick]
//
// 1. For MVC and GC: the default pipeline (run_pipeline, PipelineParams{}
//    with only the coordinates changed, no detail optimisation, no path)
//    gives T1 of every pose.
// 2. A grid of (weight, relative tolerance) refines every T1; per pose the
//    error, the inverted faces after refinement and repair, and the seconds.
// 3. Leave one pose out: for each pose of a pair, the grid point with the
//    lowest mean error on the pair's other poses, scored on the held-out pose;
//    the held-out mean per pair. Also over both pairs at once (select on the
//    other eight poses), which is how the library's default is chosen.
// 4. The whole table with the chosen setting: T1, T1 + Eq. 5, refined,
//    refined + Eq. 5, per pose and method, with times.
// Not a test: its figures go into BENCHMARKS.md ("Refinement").
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "bench_data.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/quality/folds.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/shape/refinement.h"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Pose {
  std::string pair;
  int index = 0;
  bool offset_removed = false;  // cat -> lion: scored with the mean offset removed
  const cagex::SurfaceMesh* T0 = nullptr;
  Eigen::MatrixX3d answer;
  Eigen::MatrixX3d T1[2];  // MVC, GC
  double T1_seconds[2] = {0, 0};
  int T1_inverted[2] = {0, 0};
};

struct Pair {
  cagex::SurfaceMesh S0, T0;
  std::vector<cagex::SurfaceMesh> S1;
  std::vector<Eigen::MatrixX3d> answers;
};

Pair load(const fs::path& dir, const std::string& src, const std::string& tgt, int poses) {
  Pair p;
  p.S0 = cagex::read_mesh(dir / src / (src + "-reference.obj"));
  p.T0 = cagex::read_mesh(dir / tgt / (tgt + "-reference.obj"));
  for (int k = 1; k <= poses; ++k) {
    char nn[8];
    std::snprintf(nn, sizeof nn, "-%02d.obj", k);
    p.S1.push_back(cagex::read_mesh(dir / src / (src + nn)));
    p.answers.push_back(cagex::read_mesh(dir / tgt / (tgt + nn)).V);
  }
  return p;
}

double score(const Pose& pose, const Eigen::MatrixX3d& X) {
  const cagex::ReferenceError e = cagex::reference_error(X, pose.answer);
  return pose.offset_removed ? e.rms_offset_removed : e.rms;
}

const cagex::CoordinateKind kKinds[2] = {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green};

struct Cell {
  double error = 0, seconds = 0;
  int inverted = 0, iterations = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const fs::path dir = sumner_dir("refinement_sweep");
  if (dir.empty()) return 2;
  const Pair hc = load(dir, "horse", "camel", 5), cl = load(dir, "cat", "lion", 4);
  std::vector<Pose> poses;
  for (const auto* pr : {&hc, &cl})
    for (std::size_t k = 0; k < pr->S1.size(); ++k) {
      Pose p;
      p.pair = pr == &hc ? "horse->camel" : "cat->lion";
      p.index = static_cast<int>(k) + 1;
      p.offset_removed = pr == &cl;
      p.T0 = &pr->T0;
      p.answer = pr->answers[k];
      for (int m = 0; m < 2; ++m) {
        cagex::PipelineInputs in;
        in.s0 = pr->S0;
        in.s1 = pr->S1[k];
        in.t0 = {pr->T0};
        cagex::PipelineParams params;
        params.coords = kKinds[m];
        params.optimize = false;
        params.refine = false;
        params.interpolation.frames = 0;
        const auto t = Clock::now();
        cagex::PipelineResult r = cagex::run_pipeline(in, params);
        p.T1_seconds[m] = since(t);
        p.T1[m] = r.targets[0].T1.V;
        p.T1_inverted[m] = r.targets[0].check.inverted_faces;
      }
      poses.push_back(std::move(p));
    }
  const int np = static_cast<int>(poses.size());

  // A stopping rule is a fixed number of steps from T1 (tolerance 0) or a
  // relative energy decrease (with at most 200 steps).
  struct Setting {
    double weight, tolerance;
    int iterations;
  };
  std::vector<Setting> grid;
  const std::vector<double> weights =
      quick ? std::vector<double>{20} : std::vector<double>{5, 10, 20, 30, 50, 100};
  const std::vector<std::pair<double, int>> rules =
      quick ? std::vector<std::pair<double, int>>{{0.0, 10}}
            : std::vector<std::pair<double, int>>{{0.0, 10}, {1e-2, 100}};
  for (double w : weights)
    for (const auto& [tol, its] : rules) grid.push_back({w, tol, its});
  // cells[m][g][p]
  std::vector<std::vector<std::vector<Cell>>> cells(2, std::vector<std::vector<Cell>>(grid.size(), std::vector<Cell>(np)));
  std::printf("## Grid (error per pose: horse->camel raw, cat->lion offset removed)\n\n");
  std::printf("| coords | weight | tolerance | max steps | mean h->c | mean c->l | inverted (all poses) | steps (mean) | seconds (mean) | of which repair |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (int m = 0; m < 2; ++m)
    for (std::size_t g = 0; g < grid.size(); ++g) {
      cagex::RefineOptions o;
      o.weight = grid[g].weight;
      o.relative_tolerance = grid[g].tolerance;
      o.max_iterations = grid[g].iterations;
      double sum[2] = {0, 0}, secs = 0, its = 0, repair = 0;
      int count[2] = {0, 0}, inverted = 0;
      for (int p = 0; p < np; ++p) {
        const auto t = Clock::now();
        const cagex::RefineResult r = cagex::refine_shape(*poses[p].T0, poses[p].T1[m], o);
        Cell& c = cells[m][g][p];
        c.seconds = since(t);
        c.error = score(poses[p], r.X);
        c.inverted = r.inverted_after;
        c.iterations = r.iterations;
        const int k = poses[p].offset_removed ? 1 : 0;
        sum[k] += c.error;
        ++count[k];
        secs += c.seconds / np;
        its += double(c.iterations) / np;
        repair += r.seconds_repair / np;
        inverted += c.inverted;
      }
      std::printf("| %s | %g | %g | %d | %.4f | %.4f | %d | %.1f | %.3f | %.3f |\n", cagex::to_string(kKinds[m]),
                  grid[g].weight, grid[g].tolerance, grid[g].iterations, sum[0] / count[0], sum[1] / count[1],
                  inverted, its, secs, repair);
      std::fflush(stdout);
    }

  // Leave one pose out.
  // energy_rule: only the settings that stop on the energy (the library's
  // rule), i.e. the weight alone is chosen.
  auto select = [&](int m, const std::vector<int>& on, bool energy_rule) {
    std::size_t best = 0;
    double best_mean = std::numeric_limits<double>::infinity();
    for (std::size_t g = 0; g < grid.size(); ++g) {
      if (energy_rule && grid[g].tolerance == 0) continue;
      double s = 0;
      for (int p : on) s += cells[m][g][p].error;
      if (s < best_mean) best_mean = s, best = g;
    }
    return best;
  };
  std::printf("\n## Leave one pose out\n\n| coords | selection | held-out mean h->c | held-out mean c->l | chosen (weight, tol, steps) per held-out pose |\n|---|---|---|---|---|\n");
  for (int m = 0; m < 2; ++m)
    for (int scope = 0; scope < 4; ++scope) {  // 0, 2: within the pair, 1, 3: over both pairs; 2, 3: energy rule
      double sum[2] = {0, 0};
      int count[2] = {0, 0};
      std::string chosen;
      for (int held = 0; held < np; ++held) {
        std::vector<int> on;
        for (int p = 0; p < np; ++p)
          if (p != held && (scope % 2 == 1 || poses[p].pair == poses[held].pair)) on.push_back(p);
        const std::size_t g = select(m, on, scope >= 2);
        const int k = poses[held].offset_removed ? 1 : 0;
        sum[k] += cells[m][g][held].error;
        ++count[k];
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s(%g, %g, %d)", held ? " " : "", grid[g].weight, grid[g].tolerance,
                      grid[g].iterations);
        chosen += buf;
      }
      std::printf("| %s | %s | %.4f | %.4f | %s |\n", cagex::to_string(kKinds[m]),
                  (std::string(scope % 2 ? "other 8 poses of both pairs" : "other poses of the pair") +
                   (scope >= 2 ? ", energy rule (weight only)" : ", any rule"))
                      .c_str(),
                  sum[0] / count[0],
                  sum[1] / count[1], chosen.c_str());
    }

  // The whole table at the selection on all nine poses (energy rule), per coordinate kind.
  std::printf("\n## Per pose at the weight selected on all poses (energy rule)\n\n");
  std::printf("| coords | pair | pose | T1 | T1 + Eq. 5 | refined | refined + Eq. 5 | inverted T1 -> refined | pipeline s | refine s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (int m = 0; m < 2; ++m) {
    std::vector<int> all(np);
    for (int p = 0; p < np; ++p) all[p] = p;
    const std::size_t g = select(m, all, true);
    cagex::RefineOptions o;
    o.weight = grid[g].weight;
    o.relative_tolerance = grid[g].tolerance;
    o.max_iterations = grid[g].iterations;
    std::printf("<!-- %s: weight %g, tolerance %g, steps %d -->\n", cagex::to_string(kKinds[m]), o.weight,
                o.relative_tolerance, o.max_iterations);
    for (int p = 0; p < np; ++p) {
      const Pose& pose = poses[p];
      const auto t = Clock::now();
      const cagex::RefineResult r = cagex::refine_shape(*pose.T0, pose.T1[m], o);
      const double refine_s = since(t);
      const cagex::DetailResult d1 = cagex::optimize_detail(*pose.T0, pose.T1[m]);
      const cagex::DetailResult d2 = cagex::optimize_detail(*pose.T0, r.X);
      std::printf("| %s | %s | %02d | %.4f | %.4f | %.4f | %.4f | %d -> %d (%d before repair) | %.2f | %.3f |\n",
                  cagex::to_string(kKinds[m]), pose.pair.c_str(), pose.index, score(pose, pose.T1[m]),
                  score(pose, d1.X), score(pose, r.X), score(pose, d2.X), pose.T1_inverted[m], r.inverted_after,
                  r.inverted_after_arap, pose.T1_seconds[m], refine_s);
      std::fflush(stdout);
    }
  }
  return 0;
}
