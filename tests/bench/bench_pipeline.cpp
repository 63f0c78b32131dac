// The whole transfer (align, joint 40-vertex cage, coordinates, fit, transfer,
// checks) on the horse, file reading excluded (issue 4's speed goal: < 0.1 s
// with GC). Per-stage seconds are reported as counters.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <chrono>
#include <map>

#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/mesh/mesh_io.h"
#ifdef CAGEX_BENCH_WHOLE_RUN
#include "cagex/shape/detail_optimization.h"
#include "cagex/shape/interpolation.h"
#endif
#include "cagex/fit/transfer.h"
#include "cagex/pipeline/pipeline.h"

namespace {

std::filesystem::path data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? std::filesystem::path(env) : std::filesystem::path(CAGEX_SHARED_DATA_DEFAULT);
}

void run(benchmark::State& state, const char* target, cagex::CoordinateKind kind) {
  const auto dir = data_dir() / "sumner";
  if (!std::filesystem::exists(dir / "horse/horse-01.obj")) {
    state.SkipWithError("shared data not found");
    return;
  }
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(dir / "horse/horse-reference.obj");
  in.s1 = cagex::read_mesh(dir / "horse/horse-01.obj");
  in.t0 = {cagex::read_mesh(dir / target / (std::string(target) + "-reference.obj"))};
  cagex::PipelineParams params;
  params.coords = kind;
  params.cage.kind = cagex::CageKind::Joint;
  params.cage.vertex_budget = 40;
  params.align.mode = cagex::AlignMode::None;
  params.optimize = false;  // the transfer stages alone
  params.interpolation.frames = 0;
  std::map<std::string, double> stages;
  for (auto _ : state) {
    const cagex::PipelineResult r = cagex::run_pipeline(in, params);
    for (const auto& [name, s] : r.stage_seconds) stages[name] += s;
    benchmark::DoNotOptimize(r.targets[0].T1.V.data());
  }
  for (const auto& [name, s] : stages)
    state.counters[name] = benchmark::Counter(s / static_cast<double>(state.iterations()));
}

void BM_Pipeline_HorseSelf_GC(benchmark::State& s) { run(s, "horse", cagex::CoordinateKind::Green); }
void BM_Pipeline_HorseToCamel_GC(benchmark::State& s) { run(s, "camel", cagex::CoordinateKind::Green); }
void BM_Pipeline_HorseSelf_MVC(benchmark::State& s) { run(s, "horse", cagex::CoordinateKind::MeanValue); }
BENCHMARK(BM_Pipeline_HorseSelf_GC)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Pipeline_HorseToCamel_GC)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_Pipeline_HorseSelf_MVC)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// The stages of the horse GC run on their own, to see where the time goes.
struct HorseInputs {
  Eigen::MatrixX3d S0, S1;
  bool ok = false;
};
const HorseInputs& horse() {
  static const HorseInputs h = [] {
    HorseInputs x;
    const auto dir = data_dir() / "sumner/horse";
    if (!std::filesystem::exists(dir / "horse-01.obj")) return x;
    x.S0 = cagex::read_mesh(dir / "horse-reference.obj").V;
    x.S1 = cagex::read_mesh(dir / "horse-01.obj").V;
    x.ok = true;
    return x;
  }();
  return h;
}

void BM_Stage_JointCage40(benchmark::State& state) {
  const HorseInputs& h = horse();
  if (!h.ok) return state.SkipWithError("shared data not found");
  cagex::CageOptions o;
  o.kind = cagex::CageKind::Joint;
  o.vertex_budget = 40;
  for (auto _ : state) benchmark::DoNotOptimize(cagex::build_cage({h.S0, h.S0}, o).V.data());
}
void BM_Stage_PointsOutside(benchmark::State& state) {
  const HorseInputs& h = horse();
  if (!h.ok) return state.SkipWithError("shared data not found");
  cagex::CageOptions o;
  o.kind = cagex::CageKind::Joint;
  const cagex::Cage cage = cagex::build_cage({h.S0}, o);
  for (auto _ : state) benchmark::DoNotOptimize(cagex::points_outside(cage.V, cage.F, h.S0).size());
}
void BM_Stage_FitGCFull(benchmark::State& state) {
  const HorseInputs& h = horse();
  if (!h.ok) return state.SkipWithError("shared data not found");
  cagex::CageOptions o;
  o.kind = cagex::CageKind::Joint;
  const cagex::Cage cage = cagex::build_cage({h.S0}, o);
  const cagex::CageCoordinates c = cagex::compute_coordinates(cagex::CoordinateKind::Green, h.S0, cage);
  int iterations = 0;
  for (auto _ : state) iterations = cagex::fit_cage(c, cage, h.S0, h.S1).iterations;
  state.counters["gauss_newton_iterations"] = iterations;
}
BENCHMARK(BM_Stage_JointCage40)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage_PointsOutside)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stage_FitGCFull)->Unit(benchmark::kMillisecond)->UseRealTime();

// Issue 18's cage editing: what one drag event costs in the window, the
// corrected cage (cagex::corrected_cage) and T1 = A_t V (+ B_t S N(V) for GC,
// cagex::transfer) on the target's coordinates of the run, horse -> camel
// (21887 target points) with the run's default cage. Goal: well under 16 ms.
void cage_edit_preview(benchmark::State& state, cagex::CoordinateKind kind) {
  const auto dir = data_dir() / "sumner";
  if (!std::filesystem::exists(dir / "horse/horse-01.obj")) return state.SkipWithError("shared data not found");
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(dir / "horse/horse-reference.obj");
  in.s1 = cagex::read_mesh(dir / "horse/horse-01.obj");
  in.t0 = {cagex::read_mesh(dir / "camel/camel-reference.obj")};
  cagex::PipelineParams params;  // the window's defaults, up to the transfer
  params.coords = kind;
  params.refine = false;
  params.optimize = false;
  params.interpolation.frames = 0;
  const cagex::PipelineResult r = cagex::run_pipeline(in, params);
  const cagex::CageCoordinates ct = cagex::compute_coordinates(kind, in.t0[0].V, r.cage, params.coord_options);
  cagex::CageCorrection drag = {{0, Eigen::Vector3d(0.01, 0.02, 0)}};
  for (auto _ : state) {
    drag[0].offset.x() += 1e-6;  // a new position each event
    const Eigen::MatrixX3d V = cagex::corrected_cage(r.fit.deformed_cage_V, drag);
    benchmark::DoNotOptimize(cagex::transfer(ct, r.cage, V).data());
  }
  state.counters["cage_vertices"] = double(r.cage.num_vertices());
  state.counters["target_points"] = double(in.t0[0].num_vertices());
}
void BM_CageEditPreview_HorseToCamel_MVC(benchmark::State& s) { cage_edit_preview(s, cagex::CoordinateKind::MeanValue); }
void BM_CageEditPreview_HorseToCamel_GC(benchmark::State& s) { cage_edit_preview(s, cagex::CoordinateKind::Green); }
BENCHMARK(BM_CageEditPreview_HorseToCamel_MVC)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CageEditPreview_HorseToCamel_GC)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef CAGEX_BENCH_WHOLE_RUN
// Issue 5's goal: the horse's whole run (align, joint 40-vertex cage, GC,
// fit, transfer, detail optimisation, 3 geodesic frames), file reading
// excluded; the same for horse -> camel. Per-stage seconds as counters.
void whole_run(benchmark::State& state, const char* target) {
  const auto dir = data_dir() / "sumner";
  if (!std::filesystem::exists(dir / "horse/horse-01.obj")) return state.SkipWithError("shared data not found");
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(dir / "horse/horse-reference.obj");
  in.s1 = cagex::read_mesh(dir / "horse/horse-01.obj");
  in.t0 = {cagex::read_mesh(dir / target / (std::string(target) + "-reference.obj"))};
  cagex::PipelineParams params;
  params.coords = cagex::CoordinateKind::Green;
  params.cage.kind = cagex::CageKind::Joint;
  params.cage.vertex_budget = 40;
  params.optimize = true;  // the defaults: detail optimisation, 3 geodesic frames
  params.interpolation.method = cagex::InterpolationMethod::Geodesic;
  params.interpolation.frames = 3;
  std::map<std::string, double> stages;
  for (auto _ : state) {
    const cagex::PipelineResult r = cagex::run_pipeline(in, params);
    for (const auto& [name, s] : r.stage_seconds) stages[name] += s;
    benchmark::DoNotOptimize(r.targets[0].frames.back().data());
  }
  for (const auto& [name, s] : stages)
    state.counters[name] = benchmark::Counter(s / static_cast<double>(state.iterations()));
}
void BM_WholeRun_HorseSelf_GC(benchmark::State& s) { whole_run(s, "horse"); }
void BM_WholeRun_HorseToCamel_GC(benchmark::State& s) { whole_run(s, "camel"); }
BENCHMARK(BM_WholeRun_HorseSelf_GC)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_WholeRun_HorseToCamel_GC)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
