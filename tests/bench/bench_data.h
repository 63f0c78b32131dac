// Where the benchmarks and sweep drivers find the shared meshes:
// $CAGEX_SHARED_DATA, else the build's default (../shared/data).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <filesystem>

inline std::filesystem::path shared_data_dir() {
  const char* env = std::getenv("CAGEX_SHARED_DATA");
  return std::filesystem::path(env && *env ? env : CAGEX_SHARED_DATA_DEFAULT);
}

// The Sumner folder, when it holds both pairs; else empty, after saying so
// on stderr naming `program` (the sweep drivers then exit with 2).
inline std::filesystem::path sumner_dir(const char* program) {
  const std::filesystem::path dir = shared_data_dir() / "sumner";
  if (std::filesystem::exists(dir / "horse/horse-01.obj") && std::filesystem::exists(dir / "lion/lion-04.obj"))
    return dir;
  std::fprintf(stderr, "%s: %s: Sumner meshes not found (set CAGEX_SHARED_DATA)\n", program, dir.c_str());
  return {};
}
