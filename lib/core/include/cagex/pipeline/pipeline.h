// The whole run (paper Sec. 3): align the source poses onto the target,
// build one cage around both, compute the coordinates, fit the cage to the
// source pose change (Eq. 4), transfer to every target, restore detail
// (Eq. 5), interpolate in shape space (Eq. 6), measure. One function,
// run_pipeline, does all of it for the command line, the window (whose VTK
// filters call the same stage functions below with the same option
// structs) and the tests. Every parameter is described once, in
// parameters.h; file handling (read, write atomically, metrics.json,
// project files) is in project.h.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cagex/fit/alignment.h"
#include "cagex/cage/cage_builder.h"
#include "cagex/fit/cage_fit.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/quality/distortion.h"
#include "cagex/shape/interpolation.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"
#include "cagex/pipeline/local_cages.h"
#include "cagex/pipeline/sequence.h"
#include "cagex/shape/refinement.h"
#include "cagex/fit/transfer.h"

namespace cagex {

// Everything the command line, the project file and the window set. The
// defaults are those of the stage option structs (one place each); the
// parameter table (parameters.h) names, documents and checks every field.
// Paths are absolute (or relative to the working directory) here; project
// files store them relative to the project file.
struct PipelineParams {
  std::filesystem::path s0, s1;
  // A whole source sequence, in order (sequence.h: --s1 with several files,
  // a folder or a pattern); s1 is then its first frame. Empty: the single
  // pose s1.
  std::vector<std::filesystem::path> s1_frames;
  std::vector<std::filesystem::path> t0;         // one or more targets (paper Fig. 17)
  std::vector<std::filesystem::path> reference;  // optional answers, one per target (or empty)
  // Known answers of a source sequence's frames for the (one) target, in
  // frame order (--sequence-reference): every frame's error in metrics.json.
  std::vector<std::filesystem::path> sequence_reference;
  std::filesystem::path out;                     // output folder

  AlignOptions align;
  CageOptions cage;
  // MVC by default: chosen by leave-one-pose-out with the local cages, and
  // GC's non-convex fit jitters in source sequences (README, "Which
  // coordinates are the default").
  CoordinateKind coords = CoordinateKind::MeanValue;
  CoordinateOptions coord_options;
  FitOptions fit;
  // The user's correction of the fitted cage (transfer.h; the window's cage
  // editing), applied before every target's transfer: deformed_cage_V is
  // the corrected cage, fit.deformed_cage_V the fit's own. Single poses
  // only (a source sequence refits every frame).
  CageCorrection cage_correction;
  // Per-part local cages blended with the global one at the transfer
  // (local_cages.h; fit.local_cages, fit.local_parts, fit.local_blend,
  // fit.local_margin, fit.local_anchor). The parts are ranked by the fit
  // before the cage_correction; a source sequence decides them on its frame
  // furthest from S0 and fits the same boxes to every frame (LocalCageRig).
  LocalCageOptions local_cages;
  // Shape-preserving refinement (refinement.h) of every target after the
  // transfer; the detail optimisation then starts from its result.
  bool refine = true;
  RefineOptions refinement;
  bool optimize = true;  // detail optimisation (paper Eq. 5) of every target
  DetailOptions detail;
  // interpolation.frames intermediate frames T0 -> result for every target;
  // 0: no path.
  InterpolationOptions interpolation;
  SequenceOptions sequence;  // a source sequence's per-frame work (sequence.h)
};

// One target's results, in the target's own frame and vertex order.
struct TargetResult {
  SurfaceMesh T1;  // T0's faces (quads stay quads), transferred positions
  TransferCheck check;
  std::vector<std::string> transfer_warnings;
  // Local cages (params.local_cages.enabled): their report (for a source
  // sequence, of the deciding frame, PipelineResult::local_cages_frame, with
  // this pose's deformed boxes); T1 is the blend (the per-part positions are
  // not kept).
  bool local = false;
  LocalCages local_cages;
  bool refined = false;
  SurfaceMesh T_ref;     // refined: the shape-preserving refinement of T1
  RefineResult refine;   // refined: its report (X is moved into T_ref)
  std::vector<std::string> refine_warnings;
  bool optimized = false;
  SurfaceMesh T_op;     // optimized: the detail-restored T1
  DetailResult detail;  // optimized: its report (X is moved into T_op)
  int T_op_inverted_faces = 0;
  std::vector<std::string> detail_warnings;
  // Frames T0 -> result (T_op, else T1), both ends included, when
  // interpolation.frames > 0; interpolation.frames is then empty.
  std::vector<Eigen::MatrixX3d> frames;
  InterpolationResult interpolation;
  // Against the reference, when one is given.
  std::optional<ReferenceError> error;             // T1
  std::optional<ReferenceError> error_refined;     // T_ref
  std::optional<ReferenceError> error_optimized;   // T_op
  std::optional<ReferenceError> do_nothing_error;  // T0

  const SurfaceMesh& result() const { return optimized ? T_op : refined ? T_ref : T1; }
  // What the detail optimisation starts from: T_ref when refined, else T1.
  const SurfaceMesh& transferred() const { return refined ? T_ref : T1; }
};

// T1's folds (TransferCheck::fold_warnings) are warnings where T1 is the
// result or the refinement left folds; where the refinement repaired every
// one they are in the metrics only. The rule of PipelineResult::warnings()
// and of the window's log.
inline bool t1_folds_are_warnings(bool refined, const RefineResult& refine) {
  return !(refined && refine.inverted_after == 0);
}

struct PipelineResult {
  // The source frame the local cages' parts were decided on: 0 for a single
  // pose, else the frame furthest from S0.
  int local_cages_frame = 0;
  Alignment alignment;
  SurfaceMesh S0_aligned, S1_aligned;
  Cage cage;                                     // the rest cage
  CageReport cage_report;                        // outside counts: aligned S0, then each target
  std::vector<std::string> coordinate_warnings;  // of the source's coordinates
  Eigen::MatrixX3d deformed_cage_V;              // Nc by 3: the fit plus params.cage_correction
  FitResult fit;
  std::vector<TargetResult> targets;
  SequenceResult sequence;  // the whole source sequence, when one was given
  std::vector<std::pair<std::string, double>> stage_seconds;  // wall seconds per stage, in order
  int num_source_points = 0;

  // Every warning of the run, in stage order, each prefixed by its stage
  // (and target, with several).
  std::vector<std::string> warnings() const;
};

// The meshes the pipeline works on. references: empty, or one per target
// (a default-constructed mesh where a target has none).
struct PipelineInputs {
  SurfaceMesh s0, s1;
  // A whole source sequence: every frame's positions (S0's faces), frame 0
  // equal to s1.V; empty (or one frame) for the single pose s1.
  std::vector<Eigen::MatrixX3d> s1_frames;
  std::vector<SurfaceMesh> t0;
  std::vector<SurfaceMesh> references;
  // Per source frame, the target's answer (positions, T0's vertex order);
  // empty, or one per frame of s1_frames with one target.
  std::vector<Eigen::MatrixX3d> sequence_references;
};

// Runs every stage for every target. With a sequence (s1_frames, more than
// one frame) every frame after the first is then transferred to every
// target as well (sequence.h), into PipelineResult::sequence. The cage is built once (Joint: on
// aligned S0 and the target with the most vertices) and every target is
// transferred through it, optimised and interpolated. Throws cagex::Error
// (Mismatch when S0 and S1 differ, InvalidCage, InvalidArgument for a bad
// parameter, Cancelled, ...).
PipelineResult run_pipeline(const PipelineInputs& inputs, const PipelineParams& params,
                            Progress* progress = nullptr);

// ---- Stage functions: run_pipeline and the VTK stage filters call these.

// The target the cage is built on: the one with the most vertices.
std::size_t main_target(const std::vector<SurfaceMesh>& targets);

// Warnings about points outside the cage for a coordinate kind ("source" or
// "target ..." in what); none when nothing is outside.
std::vector<std::string> outside_warnings(CoordinateKind kind, int outside, int total,
                                          const std::string& what);

// Transfer of one target (paper Eq. 4) with its checks (paper Fig. 18):
// T1 = A_t V_C1 (+ the Green face term), inverted faces, points outside,
// deformed-cage self-intersections (warned about only where they fold T1).
struct TransferStage {
  SurfaceMesh T1;
  TransferCheck check;
  std::vector<std::string> warnings;
};
// local: when given, T1 is its blend of the global transfer with the local
// cages' (fit_local_cages on this target), and the checks are made on it.
// global: the global transfer transfer(coords_t0, cage, deformed_V) when the
// caller has made it already (it is not made twice).
TransferStage transfer_target(const CageCoordinates& coords_t0, const Cage& cage,
                              const Eigen::MatrixX3d& deformed_V, const SurfaceMesh& T0,
                              const LocalCages* local = nullptr, const Eigen::MatrixX3d* global = nullptr);

// Shape-preserving refinement of one target (refinement.h) with its checks.
struct RefineStage {
  SurfaceMesh T_ref;
  RefineResult refine;  // X moved into T_ref
  std::vector<std::string> warnings;
};
// T1_inverted: T1's inverted-face count (TransferCheck) when known, else -1.
RefineStage refine_target(const SurfaceMesh& T0, const SurfaceMesh& T1, const RefineOptions& options,
                          Progress* progress = nullptr, int T1_inverted = -1);
// The same with a refiner made once for T0 (a source sequence's frames),
// from warm_start when its energy is lower (ShapeRefiner::refine).
RefineStage refine_target(const SurfaceMesh& T1, const ShapeRefiner& refiner, const Eigen::MatrixX3d& warm_start = {},
                          Progress* progress = nullptr, int T1_inverted = -1);

// Detail optimisation of one target (paper Eq. 5) with its checks.
struct DetailStage {
  SurfaceMesh T_op;
  DetailResult detail;  // X moved into T_op
  int inverted_faces = 0;
  std::vector<std::string> warnings;
};
DetailStage optimize_target(const SurfaceMesh& T0, const SurfaceMesh& T1,
                            const DetailOptions& options, Progress* progress = nullptr);
// The same with a factorisation made once (sequences), from warm_start when
// it is the better start (detail_optimization.h).
DetailStage optimize_target(const SurfaceMesh& T0, const SurfaceMesh& T1, const DetailOptimizer& optimizer,
                            const Eigen::MatrixX3d& warm_start = {}, Progress* progress = nullptr);

}  // namespace cagex
