// The animation exports shared by `cagex run` (after the run) and
// `cagex export RUN_DIR` (of a run already made): glTF, video, mesh sequences.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

namespace cagex::cli {

struct AnimationExportArgs {
  std::string gltf;          // .glb or .gltf
  std::string video;         // .ogv (VTK's Ogg Theora writer) or .mp4 (ffmpeg)
  std::string meshes;        // a folder: one mesh per frame
  std::string mesh_format = "obj";
  double fps = 24.0;
  std::string interpolation = "linear";
  int width = 640;  // the height is 3/4 of it (even)
  int target = 0;
  bool any() const { return !gltf.empty() || !video.empty() || !meshes.empty(); }
};

// prefix "--export-" for cagex run (--export-gltf), "--" for cagex export (--gltf).
void add_animation_export_options(CLI::App* sub, AnimationExportArgs& args, const std::string& prefix);
// Checks the values before anything is computed (Error(InvalidArgument)).
void check_animation_export_args(const AnimationExportArgs& args);
// Writes what args asks for from the run folder; a line per file on stdout
// unless quiet.
void export_run_animation(const std::filesystem::path& run_dir, const AnimationExportArgs& args, bool quiet);

}  // namespace cagex::cli
