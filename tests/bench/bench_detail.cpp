// Benchmarks of cagex_detail: detail optimisation (paper Eq. 5) and
// shape-space interpolation on the elephant (42321 vertices) and the horse
// (8431). T1 stand-ins: the next pose, smoothed (a cage transfer smears detail).
//   build-*/tests/bench/bench_detail --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Counters: per-stage seconds of the last run, iterations, peak RSS (MiB).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "cagex/shape/detail_optimization.h"
#include "cagex/shape/interpolation.h"
#include "cagex/mesh/mesh_io.h"

namespace {

std::filesystem::path data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? std::filesystem::path(env) : std::filesystem::path(CAGEX_SHARED_DATA_DEFAULT);
}

double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;
}

struct Pair {
  cagex::SurfaceMesh T0;
  Eigen::MatrixX3d T1;       // next pose, unsmoothed (interpolation target)
  Eigen::MatrixX3d T1_soft;  // next pose, smoothed (detail-optimisation input)
};

// Loaded once per name; null when the files are absent.
const Pair* load(const std::string& name) {
  static std::map<std::string, Pair> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return &it->second;
  std::filesystem::path a, b;
  if (name == "elephant") {
    a = data_dir() / "elephant/elephant-gallop-01.obj";
    b = data_dir() / "elephant/elephant-gallop-02.obj";
  } else {
    a = data_dir() / "sumner/horse/horse-reference.obj";
    b = data_dir() / "sumner/horse/horse-01.obj";
  }
  if (!std::filesystem::exists(a) || !std::filesystem::exists(b)) return nullptr;
  Pair p;
  p.T0 = cagex::read_mesh(a);
  cagex::SurfaceMesh posed = cagex::read_mesh(b);
  p.T1 = posed.V;
  const Eigen::SparseMatrix<double> L = cagex::row_normalized_laplacian(posed);
  p.T1_soft = posed.V;
  for (int i = 0; i < 5; ++i) p.T1_soft = p.T1_soft + 0.5 * (L * p.T1_soft);
  return &cache.emplace(name, std::move(p)).first->second;
}

void BM_DetailOptimization(benchmark::State& state, const std::string& name) {
  const Pair* p = load(name);
  if (!p) {
    state.SkipWithError(("shared data missing for " + name).c_str());
    return;
  }
  cagex::DetailResult r;
  for (auto _ : state) {
    r = cagex::optimize_detail(p->T0, p->T1_soft);
    benchmark::DoNotOptimize(r.X.data());
  }
  state.counters["vertices"] = p->T0.num_vertices();
  state.counters["iterations"] = r.iterations;
  state.counters["s_factorize"] = r.seconds_factorize;
  state.counters["s_solve"] = r.seconds_solve;
  state.counters["loss_mean_before"] = r.detail_loss_mean_before;
  state.counters["loss_mean_after"] = r.detail_loss_mean_after;
  state.counters["energy_first"] = r.energy.front();
  state.counters["energy_last"] = r.energy.back();
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// The window's omega slider: the same T0, another omega. A new optimiser per
// change (before) against DetailOptimizer::set_options (the numeric
// factorisation only), then the optimisation itself.
void BM_DetailOmegaChange(benchmark::State& state, const std::string& name, bool reuse) {
  const Pair* p = load(name);
  if (!p) {
    state.SkipWithError(("shared data missing for " + name).c_str());
    return;
  }
  cagex::DetailOptions o;
  cagex::DetailOptimizer kept(p->T0, o);
  cagex::DetailResult r;
  int k = 0;
  for (auto _ : state) {
    o.omega = (k++ % 2) ? 0.1 : 0.2;
    if (reuse) {
      kept.set_options(o);
      r = kept.optimize(p->T1_soft);
    } else {
      r = cagex::DetailOptimizer(p->T0, o).optimize(p->T1_soft);
    }
    benchmark::DoNotOptimize(r.X.data());
  }
  state.counters["vertices"] = p->T0.num_vertices();
  state.counters["iterations"] = r.iterations;
  state.counters["s_factorize"] = r.seconds_factorize;
  state.counters["s_solve"] = r.seconds_solve;
}

void BM_Interpolation(benchmark::State& state, const std::string& name, cagex::InterpolationMethod method) {
  const Pair* p = load(name);
  if (!p) {
    state.SkipWithError(("shared data missing for " + name).c_str());
    return;
  }
  cagex::InterpolationOptions o;
  o.method = method;
  o.frames = static_cast<int>(state.range(0));
  cagex::InterpolationResult r;
  for (auto _ : state) {
    r = cagex::interpolate(p->T0, p->T1, o);
    benchmark::DoNotOptimize(r.frames.back().data());
  }
  state.counters["vertices"] = p->T0.num_vertices();
  state.counters["iterations"] = r.iterations;
  state.counters["factorizations"] = r.factorizations;
  state.counters["cg_iterations"] = r.cg_iterations;
  state.counters["s_total"] = r.seconds;
  state.counters["s_start"] = r.seconds_start;
  state.counters["s_precond"] = r.seconds_preconditioner;
  state.counters["s_refine"] = r.seconds_refine;
  state.counters["energy_first"] = r.energy.front();
  state.counters["energy_last"] = r.energy.back();
  state.counters["dev_mean"] = r.edge_length_deviation_mean;
  state.counters["dev_max"] = r.edge_length_deviation_max;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

using M = cagex::InterpolationMethod;
BENCHMARK_CAPTURE(BM_DetailOptimization, horse, std::string("horse"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetailOptimization, elephant, std::string("elephant"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetailOmegaChange, horse_new, std::string("horse"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetailOmegaChange, horse_reuse, std::string("horse"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetailOmegaChange, elephant_new, std::string("elephant"), false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetailOmegaChange, elephant_reuse, std::string("elephant"), true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Interpolation, horse_arap, std::string("horse"), M::Arap)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Interpolation, horse_geodesic, std::string("horse"), M::Geodesic)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Interpolation, elephant_arap, std::string("elephant"), M::Arap)->Arg(8)->Unit(benchmark::kMillisecond);
// The 8-frame elephant geodesic: 1 M unknowns (3 x 42321 x 8), solved by the
// inexact Gauss-Newton with one factorised 127k preconditioner.
BENCHMARK_CAPTURE(BM_Interpolation, elephant_geodesic, std::string("elephant"), M::Geodesic)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
