// Files around the pipeline: project files (JSON, paths relative to the file),
// metrics.json, and the atomic output folder of `cagex run`.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cagex/pipeline/pipeline.h"

namespace cagex {

// Project file <-> parameters. Paths are written relative to base_dir (the
// project file's folder) and read back relative to it. The parameter keys
// are those of the parameter table (parameters.h), nested by their dots
// ({"fit": {"weight": 0.1}}); every value is checked there, and an error
// names the file and the key. Unknown keys are rejected; missing keys keep
// defaults; "view" (the window's settings) is ignored here. Version 1 keys
// (coords, omega, frames, interp, optimize, align.flips, ...) are read too.
nlohmann::json project_to_json(const PipelineParams& params, const std::filesystem::path& base_dir);
PipelineParams project_from_json(const nlohmann::json& j, const std::filesystem::path& base_dir,
                                 const std::string& file_name = "project");
// Refuses anything but a regular file (a FIFO would block).
PipelineParams read_project(const std::filesystem::path& path);
void write_project(const std::filesystem::path& path, const PipelineParams& params);  // atomic

// metrics.json: every parameter, per-stage seconds, sizes (N, Nc, Fc), fit
// residual, rank, points outside, self-intersections, inverted faces,
// reference errors of T1 and T_op, per target its detail optimisation and
// path, warnings. The one place metrics are made (cagex run and the
// window's export both call it).
nlohmann::json metrics_json(const PipelineParams& params, const PipelineResult& result);

// Reads the files named in params (S0, S1, every T0 and reference), checks
// S0/S1 are isomorphic. Errors name the file.
PipelineInputs read_pipeline_inputs(const PipelineParams& params);

// "frame_007" (tag "": one target) or "frame_1_007": at least three digits,
// more when count needs them, so that names sort in frame order.
std::string frame_file_name(std::size_t index, std::size_t count, const std::string& tag = "");
// The same for the frames of a source sequence: "sequence_007", "sequence_1_007".
std::string sequence_file_name(std::size_t index, std::size_t count, const std::string& tag = "");
// The mesh files a run writes, in order: per target T1, T_op, frames (with
// "_k" after the stem when there are several targets; in the target's format
// when it can be written, else OBJ), with a sequence then T0 and the
// sequence's frames (sequence_file_name), then cage, cage_deformed,
// S0_aligned, S1_aligned.
std::vector<std::string> output_file_names(const PipelineParams& params, const PipelineResult& result);

// Throws Error(InvalidArgument) unless out can take a run's outputs: it does
// not exist, or is an empty folder or an earlier run's (has metrics.json).
// cagex run calls it before computing anything.
void check_output_folder(const std::filesystem::path& out);

// Writes output_file_names and metrics.json into a new folder beside
// params.out, then replaces params.out with it as a whole (an earlier run's
// files are all gone, none is mixed with the new ones), so a failure or a
// kill leaves either the old folder or the new one, never half of each;
// temporaries of killed runs are removed by the next. extra_metrics is merged
// into metrics.json. Returns the written names.
std::vector<std::string> write_pipeline_outputs(const PipelineParams& params, const PipelineResult& result,
                                                const nlohmann::json& extra_metrics = {});

}  // namespace cagex
