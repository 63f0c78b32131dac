// Mesh loading: cagex::read_mesh on the shared elephant (42321 vertices,
// 84638 triangles, 4.1 MB OBJ), then writing and reading it as binary PLY
// and as OBJ, and validate() on it. Skips with a message when the shared
// mesh is absent ($CAGEX_SHARED_DATA or the configured ../shared/data).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

fs::path elephant() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  const fs::path dir = env && *env ? fs::path(env) : fs::path(CAGEX_SHARED_DATA_DEFAULT);
  return dir / "elephant" / "elephant-gallop-01.obj";
}

bool available(benchmark::State& state) {
  if (fs::exists(elephant())) return true;
  state.SkipWithError(("shared test mesh not found: " + elephant().string() +
                       " (set CAGEX_SHARED_DATA or place ../shared/data beside the repo)")
                          .c_str());
  return false;
}

void BM_ReadObjElephant(benchmark::State& state) {
  if (!available(state)) return;
  for (auto _ : state) {
    cagex::SurfaceMesh m = cagex::read_mesh(elephant());
    benchmark::DoNotOptimize(m.V.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(fs::file_size(elephant())));
}

void write_read(benchmark::State& state, const char* name, bool binary) {
  if (!available(state)) return;
  const cagex::SurfaceMesh m = cagex::read_mesh(elephant());
  cagex::test::TempDir dir("cagex-bench-io");
  const fs::path file = dir / name;
  for (auto _ : state) {
    cagex::write_mesh(file, m, {binary});
    cagex::SurfaceMesh back = cagex::read_mesh(file);
    benchmark::DoNotOptimize(back.V.data());
  }
  state.counters["file_MB"] = static_cast<double>(fs::file_size(file)) / 1e6;
}

void BM_WriteReadBinaryPlyElephant(benchmark::State& state) { write_read(state, "e.ply", true); }
void BM_WriteReadObjElephant(benchmark::State& state) { write_read(state, "e.obj", false); }

void BM_ValidateElephant(benchmark::State& state) {
  if (!available(state)) return;
  const cagex::SurfaceMesh m = cagex::read_mesh(elephant());
  for (auto _ : state) {
    cagex::MeshReport r = cagex::validate(m);
    benchmark::DoNotOptimize(r.num_edges);
  }
}

}  // namespace

BENCHMARK(BM_ReadObjElephant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteReadBinaryPlyElephant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WriteReadObjElephant)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidateElephant)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
