// Equality of the stage option structs, field by field: the VTK stage
// filters take a whole option struct and mark themselves modified (so that
// the pipeline re-executes them and what is downstream) only when it
// changed. A field added to an option struct must be added here.
#pragma once

#include "cagex/fit/alignment.h"
#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/pipeline/local_cages.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/shape/interpolation.h"
#include "cagex/shape/refinement.h"

namespace cagex {

inline bool operator==(const AlignOptions& a, const AlignOptions& b) {
  return a.mode == b.mode && a.flips == b.flips && a.matrix == b.matrix &&
         a.scale_to_target == b.scale_to_target;
}
inline bool operator==(const CageOptions& a, const CageOptions& b) {
  return a.kind == b.kind && a.vertex_budget == b.vertex_budget && a.margin == b.margin &&
         a.file == b.file;
}
inline bool operator==(const CoordinateOptions& a, const CoordinateOptions& b) {
  return a.threads == b.threads && a.harmonic_resolution == b.harmonic_resolution;
}
inline bool operator==(const FitOptions& a, const FitOptions& b) {
  return a.mode == b.mode && a.regularizer == b.regularizer && a.weight == b.weight &&
         a.max_iterations == b.max_iterations && a.tolerance == b.tolerance;
}
inline bool operator==(const LocalCageOptions& a, const LocalCageOptions& b) {
  return a.enabled == b.enabled && a.parts == b.parts && a.blend == b.blend && a.margin == b.margin &&
         a.anchor == b.anchor;
}
inline bool operator==(const DetailOptions& a, const DetailOptions& b) {
  return a.omega == b.omega && a.max_iterations == b.max_iterations &&
         a.relative_tolerance == b.relative_tolerance && a.tiny_fraction == b.tiny_fraction &&
         a.flip_fallback == b.flip_fallback && a.extrapolation == b.extrapolation &&
         a.area_guard == b.area_guard && a.laplacian.clamp_fraction == b.laplacian.clamp_fraction;
}
inline bool operator==(const RefineOptions& a, const RefineOptions& b) {
  return a.weight == b.weight && a.max_iterations == b.max_iterations &&
         a.relative_tolerance == b.relative_tolerance && a.repair_folds == b.repair_folds &&
         a.repair_max_rings == b.repair_max_rings && a.repair_iterations == b.repair_iterations &&
         a.area_band == b.area_band && a.area_max_rings == b.area_max_rings &&
         a.laplacian.clamp_fraction == b.laplacian.clamp_fraction;
}
inline bool operator==(const InterpolationOptions& a, const InterpolationOptions& b) {
  return a.method == b.method && a.frames == b.frames && a.blend_rigid == b.blend_rigid &&
         a.l2_weight == b.l2_weight && a.metric_at == b.metric_at &&
         a.max_iterations == b.max_iterations && a.relative_tolerance == b.relative_tolerance &&
         a.cg_tolerance == b.cg_tolerance && a.cg_max_iterations == b.cg_max_iterations &&
         a.preconditioner_damping == b.preconditioner_damping &&
         a.isotropic_preconditioner == b.isotropic_preconditioner && a.memory_limit == b.memory_limit;
}
template <class T>
bool operator!=(const T& a, const T& b) {
  return !(a == b);
}

}  // namespace cagex
