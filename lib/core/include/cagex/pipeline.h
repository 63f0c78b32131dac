// The transfer pipeline end to end (paper Sec. 3.1-3.2, Eq. 4): align the
// source poses onto the target, build one cage around both, compute the
// coordinates, fit the cage to the source pose change, transfer to every
// target, check the result. Each stage is also a free function of its own
// (alignment.h, cage_builder.h, coordinates.h, cage_fit.h, transfer.h);
// run_transfer chains them on meshes in memory. File handling (read, write
// atomically, metrics.json, project files) is in project.h.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cagex/alignment.h"
#include "cagex/cage_builder.h"
#include "cagex/cage_fit.h"
#include "cagex/coordinates.h"
#include "cagex/mesh.h"
#include "cagex/progress.h"
#include "cagex/transfer.h"

namespace cagex {

// Everything the command line and the project file set. Paths are absolute
// (or relative to the working directory) here; project files store them
// relative to the project file.
struct PipelineParams {
  std::filesystem::path s0, s1;
  std::vector<std::filesystem::path> t0;         // one or more targets (paper Fig. 17)
  std::vector<std::filesystem::path> reference;  // optional answers, one per target (or empty)
  std::filesystem::path out;                     // output folder

  AlignOptions align;
  CageOptions cage;
  CoordinateKind coords = CoordinateKind::MeanValue;
  CoordinateOptions coord_options;
  FitOptions fit;

  // Issue 5 stages (used by cagex run when lib/core provides them).
  bool optimize = false;
  double omega = -1.0;  // < 0: the optimiser's default
  int frames = 0;
  std::string interp = "geodesic";  // geodesic (paper Eq. 6) | arap | linear
};

// Error of a result against a known answer (same vertex order), relative to
// the answer's bounding-box diagonal.
struct ReferenceError {
  double rms = 0.0;                 // sqrt(mean |x_i - r_i|^2) / diag(R)
  double max = 0.0;                 // max |x_i - r_i| / diag(R)
  double rms_offset_removed = 0.0;  // the same after removing the mean offset
};
// X, R  N by 3. Throws Error(Mismatch) when the sizes differ.
ReferenceError reference_error(const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& R);

struct TargetResult {
  SurfaceMesh T1;           // T0's faces (quads stay quads), transferred positions
  TransferCheck check;
  std::optional<ReferenceError> error;            // T1 against the reference
  std::optional<ReferenceError> do_nothing_error; // T0 against the reference
};

struct PipelineResult {
  Alignment alignment;
  SurfaceMesh S0_aligned, S1_aligned;
  Cage cage;                         // the rest cage
  CageReport cage_report;            // outside counts: aligned S0, then each target
  Eigen::MatrixX3d deformed_cage_V;  // Nc by 3
  FitResult fit;
  std::vector<TargetResult> targets;
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, double>> stage_seconds;  // wall seconds per stage, in order
  int num_source_points = 0;
};

// The meshes the pipeline works on. references: empty, or one per target
// (a default-constructed mesh where a target has none).
struct PipelineInputs {
  SurfaceMesh s0, s1;
  std::vector<SurfaceMesh> t0;
  std::vector<SurfaceMesh> references;
};

// Runs align -> cage -> coordinates -> fit -> transfer -> checks.
// The cage is built once (Joint: on aligned S0 and the target with the most
// vertices) and every target is transferred through it. Throws cagex::Error
// (Mismatch when S0 and S1 differ, InvalidCage, Cancelled, ...).
PipelineResult run_transfer(const PipelineInputs& inputs, const PipelineParams& params,
                            Progress* progress = nullptr);

}  // namespace cagex
