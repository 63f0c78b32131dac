// What an animation export asks for, shared by `cagex run --export-*`,
// `cagex export RUN_DIR` and the window's File > Export animation (issue 14):
// the option descriptions (the command line's help, the dialog's tooltips),
// the checks and the export itself (lib/core's glTF and mesh-sequence
// writers, the video writer here), so that each front end only binds its
// widgets or options to these fields.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cagex/export/animation_export.h"
#include "cagex/mesh/progress.h"
#include "cagex/vtk/animation_video.h"

namespace cagex::vtk {

struct AnimationExportRequest {
  std::string gltf;                      // .glb, or .gltf with its .bin beside it
  std::string video;                     // .ogv (VTK's Ogg Theora writer) or .mp4 (ffmpeg)
  std::string meshes;                    // a folder: one mesh per frame
  std::string mesh_format = "obj";       // obj, ply or off
  double fps = 24.0;                     // glTF and video
  std::string interpolation = "linear";  // glTF keys: linear or step
  int width = 640;                       // video width; the height is video_height(width)
  int target = 0;                        // with several targets: the one to export
  int first_frame = 0, last_frame = -1;  // the frames exported, inclusive; -1: the last
  // Video: the camera; empty: the fixed camera of the command line.
  std::optional<VideoCamera> camera;
  bool any() const { return !gltf.empty() || !video.empty() || !meshes.empty(); }
};

// The video height of a width: 3/4 of it, even.
int video_height(int width);

// One description per option, for `cagex --help` (which adds the defaults)
// and the dialog's tooltips.
namespace export_help {
inline constexpr const char* gltf =
    "Write the target's animation as glTF 2.0: FILE.glb, or FILE.gltf with FILE.bin (one morph "
    "target per frame, "
    "an animation of the weights; Blender imports it as shape keys)";
inline constexpr const char* video =
    "Render the animation to a video: FILE.ogv (Ogg Theora, VTK) or FILE.mp4 (through ffmpeg, when "
    "installed); "
    "needs an X display";
inline constexpr const char* meshes = "Write one mesh per frame into FOLDER (frame_0000.obj, ...)";
inline constexpr const char* mesh_format = "Format of the mesh sequence: obj, ply or off";
inline constexpr const char* fps = "Frame rate of the glTF animation and the video";
inline constexpr const char* interpolation =
    "glTF keys: linear (consecutive frames blend) or step (each frame held until the next)";
inline constexpr const char* width = "Video width in pixels, even; the height is 3/4 of it";
inline constexpr const char* target = "With several targets: the one to export";
inline constexpr const char* first_frame =
    "First frame exported, numbered from 0 as the run's frame files";
inline constexpr const char* last_frame = "Last frame exported, inclusive";
inline constexpr const char* camera =
    "Video camera: the fixed camera of the command line (the rest mesh's principal view, fit to "
    "every frame) or "
    "the window's current view";
}  // namespace export_help

// Checks the values before anything is computed: Error(InvalidArgument)
// naming the option (fps, extensions, width, target, frame range), and for
// a video the path (check_video_path: Unavailable for .mp4 without ffmpeg)
// and, when display is true, the X display (require_display).
void check_animation_export(const AnimationExportRequest& request, bool display = true);

// The video options of a request (fps, size, camera).
VideoOptions video_options(const AnimationExportRequest& request);

// Writes what request asks for (its frame range of animation): glTF, mesh
// sequence, video, in that order; each staged and renamed into place, so a
// failure or a cancel (progress, polled per frame) leaves no half-written
// file. Returns the files written.
std::vector<std::filesystem::path> export_animation(const Animation& animation,
                                                    const AnimationExportRequest& request,
                                                    Progress* progress = nullptr);

}  // namespace cagex::vtk
