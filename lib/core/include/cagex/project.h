// Files around the pipeline: project files (JSON, paths relative to the file),
// metrics.json, and the atomic output folder of `cagex run`.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cagex/pipeline.h"

namespace cagex {

// Project file <-> parameters. Paths are written relative to base_dir (the
// project file's folder) and read back relative to it. Unknown keys are
// rejected with Error(ParseError) naming the key; missing keys keep defaults.
nlohmann::json project_to_json(const PipelineParams& params, const std::filesystem::path& base_dir);
PipelineParams project_from_json(const nlohmann::json& j, const std::filesystem::path& base_dir,
                                 const std::string& file_name = "project");
PipelineParams read_project(const std::filesystem::path& path);
void write_project(const std::filesystem::path& path, const PipelineParams& params);  // atomic

// metrics.json: every parameter, per-stage seconds, sizes (N, Nc, Fc), fit
// residual, rank, points outside, self-intersections, inverted faces,
// reference errors, warnings.
nlohmann::json metrics_json(const PipelineParams& params, const PipelineResult& result);

// Reads the files named in params (S0, S1, every T0 and reference), checks
// S0/S1 are isomorphic. Errors name the file.
PipelineInputs read_pipeline_inputs(const PipelineParams& params);

// Writes T1 (one per target, in the target's format when it can be written,
// else OBJ), cage, cage_deformed, S0_aligned, S1_aligned and metrics.json into
// params.out. Everything is first written into a temporary folder beside
// params.out and moved in only when all files exist, so a failure leaves
// nothing half-written. extra_meshes (name with extension, mesh: e.g. T_op,
// frames) are written alongside; extra_metrics is merged into metrics.json.
// Returns the list of written file names.
std::vector<std::string> write_pipeline_outputs(
    const PipelineParams& params, const PipelineResult& result,
    const std::vector<std::pair<std::string, SurfaceMesh>>& extra_meshes = {},
    const nlohmann::json& extra_metrics = {});

}  // namespace cagex
