// The target's animation leaves the tool (issue 14): glTF 2.0 with one morph
// target per frame and an animation of the morph weights (what Blender
// imports as shape keys with a keyed action), and mesh sequences, one file
// per frame. The glTF files are made with tinygltf (Debian's
// libtinygltf-dev), not by hand.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "cagex/mesh/enum_names.h"
#include "cagex/mesh/mesh.h"
#include "cagex/mesh/progress.h"

namespace cagex {

// A target's animation: its rest mesh (faces and the base positions) and the
// positions of every frame (rest's vertex order).
struct Animation {
  SurfaceMesh rest;
  std::vector<Eigen::MatrixX3d> frames;
};

enum class KeyInterpolation { Step, Linear };
inline constexpr EnumNames<KeyInterpolation, 2> kKeyInterpolationNames{
    {{KeyInterpolation::Linear, "linear"}, {KeyInterpolation::Step, "step"}}};
const char* to_string(KeyInterpolation k);                       // "linear", "step"
KeyInterpolation key_interpolation_from_string(const std::string& s);  // throws InvalidArgument

struct GltfOptions {
  double fps = 24.0;  // frame k is shown at time k / fps seconds
  // Linear: consecutive frames blend (the weights of two morph targets move
  // between 0 and 1); Step: each frame is held until the next.
  KeyInterpolation interpolation = KeyInterpolation::Linear;
  std::string name = "target";  // the node's and the mesh's name
};

// Writes path as glTF 2.0: ".glb" one binary file; ".gltf" the JSON with its
// buffer beside it in "<stem>.bin". The rest mesh is the mesh's base
// (POSITION, NORMAL), each frame a morph target (POSITION and NORMAL
// displacements, named "frame_000"... in mesh.extras.targetNames), one
// animation sets the weights to frame k at time k / fps. Polygon faces are
// fan-triangulated for glTF only (the run's meshes keep them). Positions
// are stored as 32-bit floats (glTF's type). Throws Error(InvalidArgument)
// for no frames, a frame of the wrong size, an extension that is neither, a
// bad fps; Error(IoError) naming the file when it cannot be written;
// Error(Cancelled) when progress says so. The files are written beside path
// under temporary names and renamed into place when complete (staged_files.h):
// a failure or a cancel leaves no half-written file.
void write_gltf(const std::filesystem::path& path, const Animation& animation, const GltfOptions& options = {},
                Progress* progress = nullptr);

// Writes every frame into folder (created if needed) as <stem>_0000<ext>
// with the rest mesh's faces (quads stay quads), ext ".obj" or ".ply"
// (".off" too); the number is zero-padded to at least 4 digits, more when
// the count needs them, so that names sort in frame order. Returns the
// written paths. Every frame is written into a temporary folder beside
// folder first and moved in when all are: a failure or a cancel
// (Error(Cancelled), polled per frame) leaves none of them.
std::vector<std::filesystem::path> write_mesh_sequence(const std::filesystem::path& folder, const Animation& animation,
                                                       const std::string& extension = ".obj",
                                                       const std::string& stem = "frame",
                                                       Progress* progress = nullptr);

// The frames first..last (inclusive; last < 0: the last frame) of animation,
// on the same rest mesh. Throws Error(InvalidArgument) naming the range and
// the frame count when it is empty or outside the animation.
Animation select_frames(const Animation& animation, int first, int last);

// The animation of a run folder (cagex run's --out, read through its
// metrics.json): the sequence of a sequence run (sequence_*.* on T0),
// else the interpolated path (frame_*.*, whose first frame is T0), else
// T0 -> the result. target picks a target of a run with several. Throws
// Error(FileNotFound / ParseError / InvalidArgument) naming the folder or file.
Animation read_run_animation(const std::filesystem::path& run_dir, int target = 0);

struct PipelineResult;
// The same animation from a run's results in memory (what
// read_run_animation gives back from the folder write_pipeline_outputs
// writes of it, as the window exports it without writing the run):
// the source sequence's frames on T0, else the interpolated path on its
// first frame. Throws Error(InvalidArgument) when the result has neither.
Animation result_animation(const PipelineResult& result, int target = 0);

}  // namespace cagex
