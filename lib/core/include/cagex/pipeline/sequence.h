// Whole source sequences (issue 14, beyond the paper, which transfers one
// pose): S0 -> S1_0, S1_1, ... transferred frame by frame through one cage.
// The coordinates of S0 and of every target are computed once; each frame
// costs one small cage fit (CageFitter, cage_fit.h: the normal matrix is
// factorised once) and one product A_t V_C1 per target, plus, with the
// refinement, its local/global alternation and fold repair reusing one
// factorisation per target (ShapeRefiner), and with detail optimisation the
// alternation of Eq. 5 from the refined frame, reusing one factorisation per
// target (DetailOptimizer) and warm-started from the previous frame.
// run_pipeline (pipeline.h) runs it when PipelineInputs::s1_frames holds
// more than one frame.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "cagex/quality/distortion.h"

namespace cagex {

// The files of a sequence, in order. Each spec is
//   a file                          taken as it is;
//   a folder                        every mesh file in it (.obj .off .ply .stl
//                                   .vtp .om), in natural order;
//   a printf pattern (%d, %04d)     every existing file the pattern matches,
//                                   by frame number ("gallop/%02d.obj");
//   a glob (* ? [...])              every match, in natural order
//                                   ("frame-2" before "frame-10").
// Specs are concatenated in the order given. Throws Error(FileNotFound)
// naming the spec when a pattern, glob or folder matches nothing, and
// Error(InvalidArgument) for a malformed pattern.
std::vector<std::filesystem::path> expand_sequence(const std::vector<std::string>& specs);

// "frame-2" < "frame-10": digit runs compare as numbers, the rest as text.
bool natural_less(const std::string& a, const std::string& b);

// How much the output jitters compared with the source (per-vertex
// acceleration, the second difference x_{k+1} - 2 x_k + x_{k-1} over the
// inner frames). The source is taken after the alignment onto the target
// (in T0's frame, the frame the cage map works in), each measured relative
// to its own bounding-box diagonal (aligned S0, T0), so that the ratio
// compares like with like: 1 means the output accelerates as much as the
// source does, more means the transfer (or the detail optimisation) adds
// jitter. All zero with fewer than three frames.
struct TemporalCoherence {
  double source_acceleration_rms = 0;  // RMS over vertices and inner frames, / aligned S0's diagonal
  double output_acceleration_rms = 0;  // the same for the output, / T0's diagonal
  double ratio = 0;                    // output / source (0 when the source does not accelerate)
  double max_frame_ratio = 0;          // the largest ratio of one inner frame's RMS values
  int worst_frame = -1;                // that frame (index into the sequence)
};

// source  the aligned source frames (N by 3 each), output  the output frames
// (M by 3 each), the same count; the diagonals as above.
TemporalCoherence temporal_coherence(const std::vector<Eigen::MatrixX3d>& source, double source_diagonal,
                                     const std::vector<Eigen::MatrixX3d>& output, double output_diagonal);

struct SequenceOptions {
  // Check every frame as the single pose is checked (paper Fig. 18: inverted
  // faces of the output, self-intersections of the deformed cage). The
  // inverted-face test (a best rotation per face neighbourhood) costs more
  // than the frame's transfer itself (about 50 ms on 84k faces); false checks
  // the first frame only and reports -1 for the others.
  bool check_frames = true;
  // The refinement of frame k > 0 starts from the previous frame's refined
  // offset (T_ref - T1) moved with this frame's T1 when that has the lower
  // energy (ShapeRefiner::refine), as Eq. 5 starts from the previous frame's
  // detail; false: every frame from its own T1, as a single pose.
  bool refine_warm_start = false;
  // In-betweens: frames interpolated between consecutive output frames
  // (with the run's interpolation method, interpolation.h), written and
  // exported with them; 0: the source's frames only.
  int inbetweens = 0;
};

// One target's sequence.
struct SequenceTarget {
  Eigen::MatrixX3d rest;  // T0's positions: the animation's base
  // Per source frame: T_op when optimised, else T_ref when refined, else T1
  // (T0's faces, vertex order).
  std::vector<Eigen::MatrixX3d> frames;
  std::vector<int> inverted_faces;        // per frame, of the frame's output relative to T0 (-1: not checked)
  // Per frame, when refined (refinement.h, RefineResult): T1's inverted
  // faces, T_ref's (after the fold repair; counted whether or not frames
  // are checked), the ARAP iterations, whether it started warm (0 / 1).
  std::vector<int> transfer_inverted_faces;
  std::vector<int> refined_inverted_faces;
  std::vector<int> refine_iterations;
  std::vector<int> refine_warm_started;
  std::vector<double> refine_seconds;     // per frame, when refined: the alternation and the repair (wall)
  std::vector<int> detail_iterations;     // per frame, when optimised
  TemporalCoherence coherence;            // of frames
  TemporalCoherence coherence_transfer;   // of the transfers T1, when refined or optimised
  TemporalCoherence coherence_refined;    // of the refined frames T_ref, when refined and optimised
  // With in-betweens: every output frame, frames[k] at k * (inbetweens + 1)
  // and the in-betweens between; empty without.
  std::vector<Eigen::MatrixX3d> output_frames;
  // Per frame, the error of frames[f] to its answer (with
  // --sequence-reference; empty without).
  std::vector<ReferenceError> reference_error;
};

struct SequenceResult {
  int frames = 0;  // source frames (0: no sequence, the single pose S1)
  std::vector<std::string> files;              // the source frames' files, when read from files
  std::vector<double> fit_residual_relative;   // per frame
  std::vector<int> fit_iterations;             // per frame (Gauss-Newton, Green coordinates)
  std::vector<SequenceTarget> targets;         // one per target
  // Wall seconds of the per-frame work (fits, transfers, checks, detail
  // optimisation) over all frames, and per frame; the coordinates and the
  // factorisations made once are in the pipeline's stage seconds.
  double seconds = 0;
  double seconds_per_frame = 0;
  std::vector<std::string> warnings;  // per-frame warnings, "frame k: ..."
};

}  // namespace cagex
