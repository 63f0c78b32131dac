// The animation export options of cagex run and cagex export.
#include "animation_options.h"

#include <iostream>

#include "cagex/export/animation_export.h"

namespace cagex::cli {

namespace fs = std::filesystem;
namespace help = cagex::vtk::export_help;

namespace {
std::string with_default(const char* help, const std::string& value) {
  return std::string(help) + " (default: " + value + ")";
}
}  // namespace

void add_animation_export_options(CLI::App* sub, AnimationExportArgs& a, const std::string& prefix) {
  sub->add_option(prefix + "gltf", a.gltf, help::gltf);
  sub->add_option(prefix + "video", a.video,
                  std::string(help::video) + "; from the fixed camera (the rest mesh's principal view)");
  sub->add_option(prefix + "meshes", a.meshes, help::meshes);
  sub->add_option("--mesh-format", a.mesh_format, with_default(help::mesh_format, "obj"))
      ->check(CLI::IsMember({"obj", "ply", "off"}));
  sub->add_option("--fps", a.fps, with_default(help::fps, "24"));
  sub->add_option("--key-interpolation", a.interpolation, with_default(help::interpolation, "linear"))
      ->check(CLI::IsMember({"linear", "step"}));
  sub->add_option("--video-size", a.width, with_default(help::width, "640"));
  sub->add_option("--animation-target", a.target, with_default(help::target, "0"));
  sub->add_option("--first-frame", a.first_frame, with_default(help::first_frame, "0"));
  sub->add_option("--last-frame", a.last_frame, with_default(help::last_frame, "the last"));
}

void check_animation_export_args(const AnimationExportArgs& a) { cagex::vtk::check_animation_export(a); }

void export_run_animation(const fs::path& run_dir, const AnimationExportArgs& a, bool quiet) {
  if (!a.any()) return;
  const Animation all = read_run_animation(run_dir, a.target);
  cagex::vtk::export_animation(all, a);
  if (quiet) return;
  const Animation anim = select_frames(all, a.first_frame, a.last_frame);
  if (!a.gltf.empty())
    std::cout << "wrote " << a.gltf << " (" << anim.frames.size() << " frames at " << a.fps << " frames/s, "
              << anim.rest.num_vertices() << " vertices)\n";
  if (!a.meshes.empty()) std::cout << "wrote " << anim.frames.size() << " meshes to " << a.meshes << "\n";
  if (!a.video.empty())
    std::cout << "wrote " << a.video << " (" << anim.frames.size() << " frames, " << a.width << "x"
              << cagex::vtk::video_height(a.width) << ")\n";
}

}  // namespace cagex::cli
