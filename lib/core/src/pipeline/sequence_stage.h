// Internal to cagex_pipeline: the frames after the first of a source
// sequence (sequence.h), run by run_pipeline with what it built once.
#pragma once

#include <memory>
#include <vector>

#include "cagex/pipeline/pipeline.h"

namespace cagex {

// Frame 0 is run_pipeline's S1 (res.fit, res.targets); frames 1.. are fitted
// with fitter (warm-started from the previous frame's cage), transferred
// with target_coords (one per target) and blended with each target's local
// cages posed on the frame (rigs: one per target, or none when they are
// off), refined with refiners (one per
// target, or none when the refinement is off), optimised with optimizers
// (one per target, or none when detail optimisation is off) from the refined
// frame. Fills res.sequence.
void transfer_sequence(const PipelineInputs& in, const PipelineParams& params, const CageFitter& fitter,
                       const std::vector<std::shared_ptr<const CageCoordinates>>& target_coords,
                       const std::vector<std::shared_ptr<const LocalCageRig>>& rigs,
                       const std::vector<std::shared_ptr<const ShapeRefiner>>& refiners,
                       const std::vector<std::shared_ptr<const DetailOptimizer>>& optimizers, PipelineResult& res,
                       Progress* progress);

}  // namespace cagex
