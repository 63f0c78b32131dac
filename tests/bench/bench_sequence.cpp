// Whole-sequence transfer (issue 14): frames per second of the per-frame work
// (one warm-started cage fit and one product A_t V_C1 per frame, with the
// transfer checks) on the elephant gallop (S0 = T0 = frame 01, S1 = frames
// 01-08, 42k vertices) and on the horse gallop (24 frames) onto the camel.
// BM_Sequence_* run the whole pipeline on the sequence (cage, coordinates,
// frames) and report the sequence's own figures as counters:
// frames_per_second (the per-frame loop), temporal coherence ratio.
// BM_Frame_* time one frame alone (fit + transfer + checks), cycling
// through the frames.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>

#include "cagex/mesh/memory.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/sequence.h"

namespace {

namespace fs = std::filesystem;

fs::path data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? fs::path(env) : fs::path(CAGEX_SHARED_DATA_DEFAULT);
}

struct Case {
  cagex::PipelineInputs in;
  bool ok = false;
};

// elephant: S0 = T0 = frame 01; horse: S0 = gallop frame 1, T0 = the camel.
const Case& load(const std::string& which) {
  static std::map<std::string, std::unique_ptr<Case>> cache;
  auto& slot = cache[which];
  if (slot) return *slot;
  slot = std::make_unique<Case>();
  Case& c = *slot;
  const fs::path d = data_dir();
  std::vector<fs::path> frames;
  fs::path target;
  try {
    if (which == "elephant") {
      frames = cagex::expand_sequence({(d / "elephant/elephant-gallop-%02d.obj").string()});
      target = frames.front();
    } else {
      frames = cagex::expand_sequence({(d / "horse-gallop/horse-gallop-%04d.obj").string()});
      target = d / "sumner/camel/camel-reference.obj";
    }
  } catch (const cagex::Error&) {
    return c;
  }
  if (!fs::exists(target)) return c;
  c.in.s0 = cagex::read_mesh(frames.front());
  c.in.s1 = c.in.s0;
  for (const auto& f : frames) c.in.s1_frames.push_back(cagex::read_mesh(f).V);
  c.in.t0 = {cagex::read_mesh(target)};
  c.ok = true;
  return c;
}

cagex::PipelineParams params(bool optimize, bool check = true) {
  cagex::PipelineParams p;  // the defaults of cagex run: joint 40-vertex cage, MVC, linear regulariser
  p.optimize = optimize;
  p.sequence.check_frames = check;
  p.interpolation.frames = 0;
  return p;
}

void whole(benchmark::State& state, const char* which, bool optimize, bool check) {
  const Case& c = load(which);
  if (!c.ok) {
    state.SkipWithError("shared data not found (elephant/, horse-gallop/, sumner/camel/)");
    return;
  }
  double per_frame = 0, ratio = 0, ratio_transfer = 0, residual = 0;
  for (auto _ : state) {
    const cagex::PipelineResult r = cagex::run_pipeline(c.in, params(optimize, check));
    per_frame += r.sequence.seconds_per_frame;
    ratio = r.sequence.targets[0].coherence.ratio;
    ratio_transfer = optimize ? r.sequence.targets[0].coherence_transfer.ratio : ratio;
    residual = *std::max_element(r.sequence.fit_residual_relative.begin(), r.sequence.fit_residual_relative.end());
    benchmark::DoNotOptimize(r.sequence.targets[0].frames.back().data());
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["frames"] = static_cast<double>(c.in.s1_frames.size());
  state.counters["seconds_per_frame"] = per_frame / n;
  state.counters["frames_per_second"] = n / per_frame;
  state.counters["coherence_ratio"] = ratio;
  state.counters["coherence_ratio_T1"] = ratio_transfer;
  state.counters["fit_residual_max"] = residual;
  state.counters["vertices_source"] = c.in.s0.num_vertices();
  state.counters["vertices_target"] = c.in.t0[0].num_vertices();
}

// One frame alone, from the stage functions the sequence uses: the fit and
// the product (check false) or the fit and transfer_target with its checks.
void frame(benchmark::State& state, const char* which, bool check) {
  const Case& c = load(which);
  if (!c.ok) {
    state.SkipWithError("shared data not found (elephant/, horse-gallop/, sumner/camel/)");
    return;
  }
  // The run's cage and alignment, from a single-pose run.
  cagex::PipelineInputs one = c.in;
  one.s1_frames.clear();
  const cagex::PipelineParams p = params(false);
  const cagex::PipelineResult r = cagex::run_pipeline(one, p);
  const auto cs = cagex::compute_coordinates(p.coords, r.S0_aligned.V, r.cage, p.coord_options);
  const auto ct = cagex::compute_coordinates(p.coords, c.in.t0[0].V, r.cage, p.coord_options);
  const cagex::CageFitter fitter(cs, r.cage, r.S0_aligned.V, p.fit);
  std::vector<Eigen::MatrixX3d> aligned;
  for (const auto& X : c.in.s1_frames) aligned.push_back(cagex::apply_transform(r.alignment.transform, X));
  Eigen::MatrixX3d previous = r.deformed_cage_V;
  std::size_t k = 0;
  for (auto _ : state) {
    const cagex::FitResult fit = fitter.fit(aligned[k], previous);
    if (check) {
      const cagex::TransferStage ts = cagex::transfer_target(ct, r.cage, fit.deformed_cage_V, c.in.t0[0]);
      benchmark::DoNotOptimize(ts.T1.V.data());
    } else {
      const Eigen::MatrixX3d T1 = cagex::transfer(ct, r.cage, fit.deformed_cage_V);
      benchmark::DoNotOptimize(T1.data());
    }
    previous = fit.deformed_cage_V;
    k = (k + 1) % aligned.size();
  }
  state.counters["frames_per_second"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Sequence_ElephantSelf(benchmark::State& s) { whole(s, "elephant", false, true); }
void BM_Sequence_ElephantSelf_NoChecks(benchmark::State& s) { whole(s, "elephant", false, false); }
void BM_Sequence_ElephantSelf_Detail(benchmark::State& s) { whole(s, "elephant", true, false); }
void BM_Sequence_HorseGallopToCamel(benchmark::State& s) { whole(s, "horse", false, true); }
void BM_Sequence_HorseGallopToCamel_NoChecks(benchmark::State& s) { whole(s, "horse", false, false); }
void BM_Sequence_HorseGallopToCamel_Detail(benchmark::State& s) { whole(s, "horse", true, false); }
void BM_Frame_ElephantSelf(benchmark::State& s) { frame(s, "elephant", false); }
void BM_Frame_ElephantSelf_Checked(benchmark::State& s) { frame(s, "elephant", true); }
void BM_Frame_HorseGallopToCamel(benchmark::State& s) { frame(s, "horse", false); }
void BM_Frame_HorseGallopToCamel_Checked(benchmark::State& s) { frame(s, "horse", true); }

BENCHMARK(BM_Sequence_ElephantSelf)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Sequence_ElephantSelf_NoChecks)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Sequence_ElephantSelf_Detail)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Sequence_HorseGallopToCamel)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Sequence_HorseGallopToCamel_NoChecks)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Sequence_HorseGallopToCamel_Detail)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3)->UseRealTime();
BENCHMARK(BM_Frame_ElephantSelf)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5)->UseRealTime();
BENCHMARK(BM_Frame_ElephantSelf_Checked)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5)->UseRealTime();
BENCHMARK(BM_Frame_HorseGallopToCamel)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5)->UseRealTime();
BENCHMARK(BM_Frame_HorseGallopToCamel_Checked)->Unit(benchmark::kMillisecond)->MinTime(1.0)->Repetitions(5)->UseRealTime();

}  // namespace

// As cagex's main: the heap on huge pages (cagex/mesh/memory.h), so that the
// frames kept by a sequence cost no more first-touch page faults than in
// `cagex run`.
int main(int argc, char** argv) {
  cagex::prefer_huge_pages();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
