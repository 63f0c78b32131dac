// The animation export options shared by `cagex run` (after the run) and
// `cagex export RUN_DIR` (of a run already made): glTF, video, mesh
// sequences. The request, its descriptions, checks and the export are
// lib/vtk's (animation_export_request.h), which the window's File > Export
// animation uses too; here they are only bound to options.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>

#include "cagex/vtk/animation_export_request.h"

namespace cagex::cli {

using AnimationExportArgs = cagex::vtk::AnimationExportRequest;

// prefix "--export-" for cagex run (--export-gltf), "--" for cagex export (--gltf).
void add_animation_export_options(CLI::App* sub, AnimationExportArgs& args, const std::string& prefix);
// Checks the values before anything is computed (Error(InvalidArgument)).
void check_animation_export_args(const AnimationExportArgs& args);
// Writes what args asks for from the run folder; a line per file on stdout
// unless quiet.
void export_run_animation(const std::filesystem::path& run_dir, const AnimationExportArgs& args, bool quiet);

}  // namespace cagex::cli
