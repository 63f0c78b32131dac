// The animation export options of cagex run and cagex export.
#include "animation_options.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cagex/export/animation_export.h"
#include "cagex/mesh/error.h"
#include "cagex/vtk/animation_video.h"
#include "cagex/vtk/render.h"

namespace cagex::cli {

namespace fs = std::filesystem;

namespace {
std::string lower_extension(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}
}  // namespace

void add_animation_export_options(CLI::App* sub, AnimationExportArgs& a, const std::string& prefix) {
  sub->add_option(prefix + "gltf", a.gltf,
                  "Write the target's animation as glTF 2.0: FILE.glb, or FILE.gltf with FILE.bin (one morph target "
                  "per frame, an animation of the weights; Blender imports it as shape keys)");
  sub->add_option(prefix + "video", a.video,
                  "Render the animation to a video from a fixed camera: FILE.ogv (Ogg Theora, VTK) or FILE.mp4 "
                  "(through ffmpeg, when installed); needs an X display");
  sub->add_option(prefix + "meshes", a.meshes, "Write one mesh per frame into FOLDER (frame_0000.obj, ...)");
  sub->add_option("--mesh-format", a.mesh_format, "Format of the mesh sequence: obj, ply or off (default: obj)")
      ->check(CLI::IsMember({"obj", "ply", "off"}));
  sub->add_option("--fps", a.fps, "Frame rate of the glTF animation and the video (default: 24)");
  sub->add_option("--key-interpolation", a.interpolation,
                  "glTF keys: linear (consecutive frames blend) or step (default: linear)")
      ->check(CLI::IsMember({"linear", "step"}));
  sub->add_option("--video-size", a.width, "Video width in pixels, even (default: 640); the height is 3/4 of it");
  sub->add_option("--animation-target", a.target, "With several targets: the one to export (default: 0)");
}

void check_animation_export_args(const AnimationExportArgs& a) {
  if (!(a.fps > 0) || !std::isfinite(a.fps) || a.fps > 1000)
    throw Error(ErrorKind::InvalidArgument, "--fps " + std::to_string(a.fps) + ": must be in (0, 1000]");
  if (!a.gltf.empty() && lower_extension(a.gltf) != ".glb" && lower_extension(a.gltf) != ".gltf")
    throw Error(ErrorKind::InvalidArgument, a.gltf + ": a glTF file ends in .glb or .gltf");
  if (!a.video.empty()) {
    vtk::check_video_path(a.video);
    vtk::require_display();  // before a run computes anything, not after
  }
  if (a.width < 16 || a.width > 7680 || a.width % 2)
    throw Error(ErrorKind::InvalidArgument, "--video-size " + std::to_string(a.width) + ": an even width from 16 to 7680");
  if (a.target < 0) throw Error(ErrorKind::InvalidArgument, "--animation-target: must be >= 0");
}

void export_run_animation(const fs::path& run_dir, const AnimationExportArgs& a, bool quiet) {
  if (!a.any()) return;
  const Animation anim = read_run_animation(run_dir, a.target);
  if (!a.gltf.empty()) {
    GltfOptions g;
    g.fps = a.fps;
    g.interpolation = key_interpolation_from_string(a.interpolation);
    write_gltf(a.gltf, anim, g);
    if (!quiet)
      std::cout << "wrote " << a.gltf << " (" << anim.frames.size() << " frames at " << a.fps << " frames/s, "
                << anim.rest.num_vertices() << " vertices)\n";
  }
  if (!a.meshes.empty()) {
    const auto files = write_mesh_sequence(a.meshes, anim, "." + a.mesh_format);
    if (!quiet) std::cout << "wrote " << files.size() << " meshes to " << a.meshes << "\n";
  }
  if (!a.video.empty()) {
    vtk::VideoOptions v;
    v.fps = a.fps;
    v.width = a.width;
    v.height = (a.width * 3 / 4) / 2 * 2;
    vtk::write_animation_video(a.video, anim, v);
    if (!quiet)
      std::cout << "wrote " << a.video << " (" << anim.frames.size() << " frames, " << v.width << "x" << v.height
                << ")\n";
  }
}

}  // namespace cagex::cli
