// The animation exports of the command line and the window.
#include "cagex/vtk/animation_export_request.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "cagex/mesh/error.h"
#include "cagex/vtk/render.h"

namespace cagex::vtk {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// Progress of one part of several: fraction of the part -> of the whole.
class PartProgress : public Progress {
 public:
  PartProgress(Progress* whole, int part, int parts) : whole_(whole), part_(part), parts_(parts) {}
  void report(const std::string& stage, double fraction) override {
    if (whole_) whole_->report(stage, (part_ + fraction) / parts_);
  }
  bool cancelled() const override { return whole_ && whole_->cancelled(); }

 private:
  Progress* whole_;
  int part_, parts_;
};

}  // namespace

int video_height(int width) { return (width * 3 / 4) / 2 * 2; }

void check_animation_export(const AnimationExportRequest& a, bool display) {
  if (!(a.fps > 0) || !std::isfinite(a.fps) || a.fps > 1000)
    throw Error(ErrorKind::InvalidArgument,
                "--fps " + std::to_string(a.fps) + ": must be in (0, 1000]");
  if (!a.gltf.empty() && lower_extension(a.gltf) != ".glb" && lower_extension(a.gltf) != ".gltf")
    throw Error(ErrorKind::InvalidArgument, a.gltf + ": a glTF file ends in .glb or .gltf");
  if (a.mesh_format != "obj" && a.mesh_format != "ply" && a.mesh_format != "off")
    throw Error(ErrorKind::InvalidArgument, "--mesh-format " + a.mesh_format + ": obj, ply or off");
  key_interpolation_from_string(a.interpolation);  // throws naming the value
  if (a.width < 16 || a.width > 7680 || a.width % 2)
    throw Error(ErrorKind::InvalidArgument,
                "--video-size " + std::to_string(a.width) + ": an even width from 16 to 7680");
  if (a.target < 0) throw Error(ErrorKind::InvalidArgument, "--animation-target: must be >= 0");
  if (a.first_frame < 0) throw Error(ErrorKind::InvalidArgument, "--first-frame: must be >= 0");
  if (a.last_frame >= 0 && a.last_frame < a.first_frame)
    throw Error(ErrorKind::InvalidArgument, "--last-frame " + std::to_string(a.last_frame) +
                                                ": before --first-frame " +
                                                std::to_string(a.first_frame));
  if (!a.video.empty()) {
    check_video_path(a.video);
    if (display) require_display();  // before a run computes anything, not after
  }
}

VideoOptions video_options(const AnimationExportRequest& a) {
  VideoOptions v;
  v.fps = a.fps;
  v.width = a.width;
  v.height = video_height(a.width);
  v.camera = a.camera;
  return v;
}

std::vector<fs::path> export_animation(const Animation& animation, const AnimationExportRequest& a,
                                       Progress* progress) {
  check_animation_export(a, !a.video.empty());
  const Animation anim = select_frames(animation, a.first_frame, a.last_frame);
  const int parts = int(!a.gltf.empty()) + int(!a.meshes.empty()) + int(!a.video.empty());
  int part = 0;
  std::vector<fs::path> out;
  if (!a.gltf.empty()) {
    GltfOptions g;
    g.fps = a.fps;
    g.interpolation = key_interpolation_from_string(a.interpolation);
    PartProgress p(progress, part++, parts);
    write_gltf(a.gltf, anim, g, &p);
    out.push_back(a.gltf);
    if (lower_extension(a.gltf) == ".gltf")
      out.push_back(fs::path(a.gltf).replace_extension(".bin"));
  }
  if (!a.meshes.empty()) {
    PartProgress p(progress, part++, parts);
    const auto files = write_mesh_sequence(a.meshes, anim, "." + a.mesh_format, "frame", &p);
    out.insert(out.end(), files.begin(), files.end());
  }
  if (!a.video.empty()) {
    PartProgress p(progress, part++, parts);
    write_animation_video(a.video, anim, video_options(a), &p);
    out.push_back(a.video);
  }
  return out;
}

}  // namespace cagex::vtk
