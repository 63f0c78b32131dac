// Screenshots of a mesh file or of a `cagex run` output folder: one PNG per
// stage output and one per colour map, each with a title and (for maps) a
// scalar bar, from one principal-axes camera per figure. Used by
// `cagex render` and `cagex run --screenshots`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cagex/vtk/view_frame.h"

namespace cagex::vtk {

struct ScreenshotOptions {
  int width = 800;  // per panel
  int height = 600;
  bool edges = false;  // draw polygon edges on the meshes (useful for quad meshes)
  int max_frames = 5;  // interpolation strip: at most this many frames, evenly picked
  // Output folder; empty: <run_dir>/screenshots (or beside the mesh file).
  std::filesystem::path output_dir;
  // Optional: rest target T0 (for a run folder: otherwise found through
  // metrics.json "params" / "t0"), and a reference answer for T1 / T_op
  // (otherwise metrics.json "params" / "reference").
  std::filesystem::path rest;
  std::filesystem::path reference;
  // One camera frame for every figure (else each figure's own principal view).
  std::optional<ViewFrame> view;
  double font_scale = 1.0;  // see RenderOptions
  double zoom = 0.9;        // see RenderOptions
  double shift_up = 0.0;    // see RenderOptions
  // write_run_screenshots: also the colour maps (false: the stage figures only).
  bool colour_maps = true;
};

// Reads a run output folder (S0_aligned.*, S1_aligned.*, cage.obj,
// cage_deformed.obj, T1.*, T_op.*, frame_*.*, metrics.json: whatever is
// there) and writes into the output folder, for the stages present:
//   sources.png      aligned S0 with the rest cage | aligned S1 with the deformed cage
//   target_cage.png  T0 with the rest cage
//   transfer.png     T0 | T1 with the deformed cage
//   optimized.png    T1 | T_op
//   frames.png       a strip of interpolation frames
// and the colour maps of the final target (T_op, else T1):
//   mean_curvature.png, gaussian_curvature.png, and against T0:
//   area_log2_ratio.png, conformal_distortion.png, edge_length_change.png,
//   inverted.png, detail_loss.png; reference_error.png with a reference.
// Returns the written paths. Throws Error(FileNotFound) when run_dir has no
// mesh the function knows, and whatever reading a mesh throws.
std::vector<std::filesystem::path> write_run_screenshots(const std::filesystem::path& run_dir,
                                                         const ScreenshotOptions& options = {});

// One mesh file: <stem>.png (shaded), <stem>_mean_curvature.png,
// <stem>_gaussian_curvature.png; with options.rest the distortion maps and
// detail loss against it; with options.reference <stem>_reference_error.png.
std::vector<std::filesystem::path> write_mesh_screenshots(const std::filesystem::path& mesh_file,
                                                          const ScreenshotOptions& options = {});

}  // namespace cagex::vtk
