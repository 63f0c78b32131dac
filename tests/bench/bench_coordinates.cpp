// Throughput of the cage coordinates (issue 3) in point-face evaluations per
// second, for mean value and Green coordinates with 8-, 12-, 42- and 162-vertex
// cages around the horse (8431 points) and the elephant (42321 points), on 1 and
// 2 threads, and VTK's vtkMeanValueCoordinatesInterpolator (static
// ComputeInterpolationWeights, one thread) on the same input in the same run;
// harmonic coordinates (BM_Harmonic) with and without the per-cage cache.
//
//   bench_coordinates                      all benchmarks
//   bench_coordinates --peak-rss           peak resident memory of the elephant
//                                          with the 162-vertex Green cage
//   CAGEX_BATCH_ISA=generic|avx2|avx512 bench_coordinates
//                                          forces one SIMD variant of the kernels
// Shared meshes from $CAGEX_SHARED_DATA (default: the configured ../shared/data).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <vtkIdList.h>
#include <vtkMeanValueCoordinatesInterpolator.h>
#include <vtkNew.h>
#include <vtkPoints.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/mesh_io.h"
#include "coordinates_cages.h"

namespace {

std::filesystem::path shared_data() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return env ? std::filesystem::path(env) : std::filesystem::path(CAGEX_SHARED_DATA_DEFAULT);
}

const Eigen::MatrixX3d& model_points(const std::string& model) {
  static std::map<std::string, Eigen::MatrixX3d> cache;
  auto it = cache.find(model);
  if (it != cache.end()) return it->second;
  const std::string rel = model == "horse" ? "sumner/horse/horse-reference.obj"
                                           : "elephant/elephant-gallop-01.obj";
  Eigen::MatrixX3d V;
  const auto path = shared_data() / rel;
  if (std::filesystem::exists(path)) V = cagex::read_mesh(path).V;
  return cache.emplace(model, V).first->second;
}

// Cage with nv vertices (8: box, 12: icosahedron, 42/162: icospheres) that
// encloses the points with a 5% margin.
cagex::Cage enclosing_cage(const Eigen::MatrixX3d& P, int nv) {
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi);
  if (nv == 8) {
    const Eigen::RowVector3d margin = 0.05 * (hi - lo);
    return cagex::test::box_cage(lo - margin, hi + margin);
  }
  const int subdivisions = nv == 12 ? 0 : nv == 42 ? 1 : 2;
  cagex::Cage unit = cagex::test::icosphere_cage(subdivisions);
  // Smallest scale at which every face plane lies beyond every point.
  double scale = 0;
  for (int f = 0; f < unit.F.rows(); ++f) {
    const Eigen::RowVector3d a = unit.V.row(unit.F(f, 0)), b = unit.V.row(unit.F(f, 1)),
                             c = unit.V.row(unit.F(f, 2));
    const Eigen::RowVector3d n = (b - a).cross(c - a).normalized();
    const double offset = n.dot(a);
    scale = std::max(scale, ((P.rowwise() - centre) * n.transpose()).maxCoeff() / offset);
  }
  unit.V = (unit.V * (1.05 * scale)).rowwise() + centre;
  return unit;
}

void set_counters(benchmark::State& state, const Eigen::MatrixX3d& P, const cagex::Cage& cage) {
  const double evaluations = static_cast<double>(P.rows()) * cage.F.rows();
  // Point-face evaluations per CPU second (see ours_args).
  state.counters["point_faces/s"] =
      benchmark::Counter(evaluations, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["points"] = static_cast<double>(P.rows());
  state.counters["faces"] = cage.F.rows();
}

// Skips the benchmark when the shared mesh P (range 0) was not found.
bool skip_without(benchmark::State& state, const Eigen::MatrixX3d& P) {
  if (P.rows() > 0) return false;
  state.SkipWithError("shared mesh not found (set CAGEX_SHARED_DATA)");
  return true;
}

// args: model (0 horse, 1 elephant), cage vertices, threads
void run_ours(benchmark::State& state, cagex::CoordinateKind kind) {
  const Eigen::MatrixX3d& P = model_points(state.range(0) == 0 ? "horse" : "elephant");
  if (skip_without(state, P)) return;
  const cagex::Cage cage = enclosing_cage(P, static_cast<int>(state.range(1)));
  cagex::CoordinateOptions options;
  options.threads = static_cast<int>(state.range(2));
  for (auto _ : state) {
    cagex::CageCoordinates cc = cagex::compute_coordinates(kind, P, cage, options);
    benchmark::DoNotOptimize(cc.phi.data());
    if (!cc.outside.empty()) state.SkipWithError("points outside the cage");
  }
  set_counters(state, P, cage);
}

// Harmonic coordinates (issue 12), default resolution 0.03. args: model,
// cage vertices, cached (0: the cache is cleared before every call, so each
// call meshes, factorises and solves; 1: the mesh of the cage is reused, as
// for T0 after S0). Wall-clock: the meshing is single-threaded.
void BM_Harmonic(benchmark::State& state) {
  const Eigen::MatrixX3d& P = model_points(state.range(0) == 0 ? "horse" : "elephant");
  if (skip_without(state, P)) return;
  const cagex::Cage cage = enclosing_cage(P, static_cast<int>(state.range(1)));
  const bool cached = state.range(2) != 0;
  cagex::clear_harmonic_cache();
  if (cached) cagex::compute_coordinates(cagex::CoordinateKind::Harmonic, P, cage);
  cagex::CageCoordinates cc;
  for (auto _ : state) {
    if (!cached) cagex::clear_harmonic_cache();
    cc = cagex::compute_coordinates(cagex::CoordinateKind::Harmonic, P, cage);
    benchmark::DoNotOptimize(cc.phi.data());
  }
  state.counters["points"] = static_cast<double>(P.rows());
  state.counters["tets"] = cc.harmonic_tetrahedra;
  state.counters["mesh_s"] = cc.harmonic_mesh_seconds;
  state.counters["solve_s"] = cc.harmonic_solve_seconds;
}

void BM_MeanValue(benchmark::State& state) { run_ours(state, cagex::CoordinateKind::MeanValue); }
void BM_Green(benchmark::State& state) { run_ours(state, cagex::CoordinateKind::Green); }

void BM_VtkMeanValue(benchmark::State& state) {
  const Eigen::MatrixX3d& P = model_points(state.range(0) == 0 ? "horse" : "elephant");
  if (skip_without(state, P)) return;
  const cagex::Cage cage = enclosing_cage(P, static_cast<int>(state.range(1)));
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  for (int i = 0; i < cage.V.rows(); ++i) pts->InsertNextPoint(cage.V(i, 0), cage.V(i, 1), cage.V(i, 2));
  vtkNew<vtkIdList> tris;
  for (int f = 0; f < cage.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) tris->InsertNextId(cage.F(f, k));
  }
  Eigen::MatrixXd W(cage.V.rows(), P.rows());  // one column per point, like our rows
  for (auto _ : state) {
    for (int p = 0; p < P.rows(); ++p) {
      const double x[3] = {P(p, 0), P(p, 1), P(p, 2)};
      vtkMeanValueCoordinatesInterpolator::ComputeInterpolationWeights(x, pts, tris, W.col(p).data());
    }
    benchmark::DoNotOptimize(W.data());
  }
  set_counters(state, P, cage);
}

void ours_args(benchmark::internal::Benchmark* b) {
  for (int model : {0, 1}) {
    for (int nv : {8, 12, 42, 162}) {
      for (int threads : {1, 2}) b->Args({model, nv, threads});
    }
  }
  // Rates are per CPU second of the whole process (all threads): on a shared,
  // overloaded machine wall time says more about the other jobs than about us.
  b->ArgNames({"model", "cage", "threads"})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
}

void vtk_args(benchmark::internal::Benchmark* b) {
  for (int model : {0, 1}) {
    for (int nv : {8, 12, 42, 162}) b->Args({model, nv});
  }
  b->ArgNames({"model", "cage"})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
}

BENCHMARK(BM_MeanValue)->Apply(ours_args);
BENCHMARK(BM_Green)->Apply(ours_args);
BENCHMARK(BM_VtkMeanValue)->Apply(vtk_args);
BENCHMARK(BM_Harmonic)
    ->Args({0, 8, 0})->Args({0, 42, 0})->Args({0, 42, 1})->Args({1, 42, 0})->Args({1, 42, 1})
    ->ArgNames({"model", "cage", "cached"})->Unit(benchmark::kMillisecond)->UseRealTime();

long peak_rss_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

int peak_rss_report() {
  const Eigen::MatrixX3d& P = model_points("elephant");
  if (P.rows() == 0) {
    std::fprintf(stderr, "elephant not found below %s\n", shared_data().string().c_str());
    return 1;
  }
  const cagex::Cage cage = enclosing_cage(P, 162);
  const long before = peak_rss_kib();
  const cagex::CageCoordinates cc = cagex::compute_coordinates(cagex::CoordinateKind::Green, P, cage);
  const long after = peak_rss_kib();
  const double matrices_mib = (cc.phi.size() + cc.psi.size()) * sizeof(double) / 1048576.0;
  std::printf("elephant %ld points, GC cage %d vertices / %d faces, %zu outside\n",
              static_cast<long>(P.rows()), cage.num_vertices(), cage.num_faces(), cc.outside.size());
  std::printf("coordinate matrices (phi + psi): %.1f MiB\n", matrices_mib);
  std::printf("peak RSS before: %.1f MiB, after: %.1f MiB, ratio peak / matrices: %.2f\n",
              before / 1024.0, after / 1024.0, after / 1024.0 / matrices_mib);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--peak-rss") == 0) return peak_rss_report();
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
