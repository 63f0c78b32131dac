// The 30-configuration study of issue 13 on horse -> camel (Sumner, shared
// data): run_study (alignment, cages, coordinates and the detail
// factorisation shared through StudyCache, plus 5-fold cross-validation of
// every fit) against 30 separate run_pipeline calls of the same
// configurations, as 30 `cagex run`s would do them (the harmonic
// coordinates' own cache cleared before each, as a new process has none;
// file reading excluded from both). Transfer stages only (no refinement,
// detail optimisation or path: what the ranking measures), and, as
// BM_*_RunDefaults, with cagex run's refinement and detail optimisation on.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/study.h"

namespace {

namespace fs = std::filesystem;

fs::path data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? fs::path(env) : fs::path(CAGEX_SHARED_DATA_DEFAULT);
}

struct Setup {
  cagex::PipelineInputs inputs;
  std::vector<cagex::StudyConfig> configs;
  bool ok = false;
};

// --coords mvc,gc,hc --cage box,sphere42,joint:20,joint:40,joint:80
// --regularizer linear,smoothness --regularize 0.1 --align none: 30 configurations.
Setup make_setup(bool run_defaults) {
  Setup s;
  const fs::path dir = data_dir() / "sumner";
  if (!fs::exists(dir / "horse/horse-01.obj") || !fs::exists(dir / "camel/camel-01.obj")) return s;
  s.inputs.s0 = cagex::read_mesh(dir / "horse/horse-reference.obj");
  s.inputs.s1 = cagex::read_mesh(dir / "horse/horse-01.obj");
  s.inputs.t0 = {cagex::read_mesh(dir / "camel/camel-reference.obj")};
  s.inputs.references = {cagex::read_mesh(dir / "camel/camel-01.obj")};
  cagex::PipelineParams base;
  base.align.mode = cagex::AlignMode::None;
  base.interpolation.frames = 0;
  if (!run_defaults) {
    base.refine = false;
    base.optimize = false;
  }
  cagex::StudyAxes axes;
  axes.coords = {"mvc", "gc", "hc"};
  axes.cage = {"box", "sphere42", "joint:20", "joint:40", "joint:80"};
  axes.regularizer = {"linear", "smoothness"};
  axes.regularize = {"0.1"};
  s.configs = cagex::study_configurations(base, axes);
  s.ok = true;
  return s;
}

const Setup& setup(bool run_defaults) {
  static const Setup transfer_only = make_setup(false);
  static const Setup defaults = make_setup(true);
  return run_defaults ? defaults : transfer_only;
}

void study(benchmark::State& state, bool run_defaults) {
  const Setup& s = setup(run_defaults);
  if (!s.ok) {
    state.SkipWithError("shared data (sumner/horse, sumner/camel) not found: set CAGEX_SHARED_DATA");
    return;
  }
  for (auto _ : state) {
    cagex::clear_harmonic_cache();
    cagex::StudyCache cache;
    const cagex::StudyResult r = cagex::run_study(s.inputs, s.configs, {}, cache);
    benchmark::DoNotOptimize(r.ranked.data());
  }
  state.counters["configurations"] = static_cast<double>(s.configs.size());
}

void separate(benchmark::State& state, bool run_defaults) {
  const Setup& s = setup(run_defaults);
  if (!s.ok) {
    state.SkipWithError("shared data (sumner/horse, sumner/camel) not found: set CAGEX_SHARED_DATA");
    return;
  }
  for (auto _ : state) {
    for (const cagex::StudyConfig& c : s.configs) {
      cagex::clear_harmonic_cache();  // a new cagex run process has no harmonic mesh yet
      const cagex::PipelineResult r = cagex::run_pipeline(s.inputs, c.params);
      benchmark::DoNotOptimize(r.targets[0].T1.V.data());
    }
  }
  state.counters["configurations"] = static_cast<double>(s.configs.size());
}

void BM_Study30_HorseToCamel(benchmark::State& s) { study(s, false); }
void BM_Separate30_HorseToCamel(benchmark::State& s) { separate(s, false); }
void BM_Study30_HorseToCamel_RunDefaults(benchmark::State& s) { study(s, true); }
void BM_Separate30_HorseToCamel_RunDefaults(benchmark::State& s) { separate(s, true); }
BENCHMARK(BM_Study30_HorseToCamel)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Separate30_HorseToCamel)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Study30_HorseToCamel_RunDefaults)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Separate30_HorseToCamel_RunDefaults)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
