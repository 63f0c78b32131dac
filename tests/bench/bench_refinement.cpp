// The shape-preserving refinement (refinement.h) with its defaults on the
// horse (T0 = horse-reference, T1 = the default pipeline's transfer of
// horse-01 onto itself without refinement, detail optimisation or path), on
// horse -> camel (pose 01) and on the 42k-vertex elephant (T0 =
// elephant-gallop-01, T1 = the transfer of the horse gallop's frames 1 -> 5
// onto it). Issue 15's speed goals: horse < 50 ms, elephant < 0.5 s. The
// transfer is made once, outside the timing; counters give the iterations
// and the parts' seconds.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/shape/refinement.h"

namespace {

namespace fs = std::filesystem;

fs::path data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? fs::path(env) : fs::path(CAGEX_SHARED_DATA_DEFAULT);
}

struct Case {
  cagex::SurfaceMesh T0;
  Eigen::MatrixX3d T1;
};

// T1 of the default pipeline without refinement, detail optimisation or path.
std::unique_ptr<Case> make_case(const fs::path& s0, const fs::path& s1, const fs::path& t0) {
  if (!fs::exists(s0) || !fs::exists(s1) || !fs::exists(t0)) return nullptr;
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(s0);
  in.s1 = cagex::read_mesh(s1);
  in.t0 = {cagex::read_mesh(t0)};
  cagex::PipelineParams params;
  params.refine = false;
  params.optimize = false;
  params.interpolation.frames = 0;
  auto c = std::make_unique<Case>();
  c->T1 = cagex::run_pipeline(in, params).targets[0].T1.V;
  c->T0 = std::move(in.t0[0]);
  return c;
}

void run(benchmark::State& state, const Case* c) {
  if (!c) {
    state.SkipWithError("shared data not found");
    return;
  }
  std::map<std::string, double> parts;
  for (auto _ : state) {
    const cagex::RefineResult r = cagex::refine_shape(c->T0, c->T1);
    parts["iterations"] += r.iterations;
    parts["factorize_s"] += r.seconds_factorize;
    parts["solve_s"] += r.seconds_solve;
    parts["repair_s"] += r.seconds_repair;
    parts["inverted_before"] += r.inverted_before;
    parts["inverted_after"] += r.inverted_after;
    benchmark::DoNotOptimize(r.X.data());
  }
  for (const auto& [name, v] : parts) state.counters[name] = v / static_cast<double>(state.iterations());
  state.counters["vertices"] = c->T0.num_vertices();
}

void BM_Refine_HorseToCamel(benchmark::State& state) {
  static const auto c = make_case(data_dir() / "sumner/horse/horse-reference.obj",
                                  data_dir() / "sumner/horse/horse-01.obj", data_dir() / "sumner/camel/camel-reference.obj");
  run(state, c.get());
}
void BM_Refine_Horse(benchmark::State& state) {
  static const auto c = make_case(data_dir() / "sumner/horse/horse-reference.obj",
                                  data_dir() / "sumner/horse/horse-01.obj", data_dir() / "sumner/horse/horse-reference.obj");
  run(state, c.get());
}
void BM_Refine_Elephant(benchmark::State& state) {
  static const auto c = make_case(data_dir() / "horse-gallop/horse-gallop-0001.obj",
                                  data_dir() / "horse-gallop/horse-gallop-0005.obj",
                                  data_dir() / "elephant/elephant-gallop-01.obj");
  run(state, c.get());
}
BENCHMARK(BM_Refine_Horse)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Refine_HorseToCamel)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Refine_Elephant)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
