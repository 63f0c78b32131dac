// Video of a target's animation (issue 14): Ogg Theora through VTK's
// vtkOggTheoraWriter (IOMovie), MP4 through the ffmpeg program when it is
// installed. Rendered like the screenshots (render.h), so it needs an X
// display. From a fixed camera (the command line's) or a given one (the
// window's current view).
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cagex/export/animation_export.h"
#include "cagex/mesh/progress.h"

namespace cagex::vtk {

// A camera as vtkCamera holds it (the window's view: position, focal point,
// view up, vertical view angle in degrees, or a parallel projection's scale).
struct VideoCamera {
  std::array<double, 3> position{0, 0, 1}, focal_point{0, 0, 0}, view_up{0, 1, 0};
  double view_angle = 30.0;
  bool parallel = false;
  double parallel_scale = 1.0;
};

// A colour map burnt into the video, with its scalar bar (the window's
// current colour map, its range and table).
struct VideoColouring {
  // The values of frame k (0-based, of the frames written): one per vertex,
  // or one per face when on_faces. Called once per frame, when it is rendered.
  std::function<std::vector<double>(int frame)> values;
  bool on_faces = false;
  // The colours: lib/vtk's table of that name (colormap.h: "cool_warm",
  // "viridis", "inverted") over [lo, hi], as the window's views use it.
  std::string colormap = "viridis";
  double lo = 0.0, hi = 1.0;
  std::string bar_title;  // the scalar bar's title
  bool scalar_bar = true;
};

struct VideoOptions {
  double fps = 24.0;
  int width = 640, height = 480;  // pixels, even
  bool edges = false;             // draw polygon edges
  std::array<double, 3> color{0.87, 0.84, 0.76};
  double azimuth = 30.0, elevation = 15.0;  // as RenderOptions (the fixed camera)
  // Empty: the fixed camera (the rest mesh's principal view, turned by
  // azimuth and elevation, fit to every frame's bounds); else this one.
  std::optional<VideoCamera> camera;
  // Empty: plain shading in color.
  std::optional<VideoColouring> colouring;
};

// Throws Error(InvalidArgument) unless path ends in .ogv / .ogg or .mp4, and
// Error(Unavailable) for .mp4 when no ffmpeg is on the PATH (saying so).
void check_video_path(const std::filesystem::path& path);

// The ffmpeg program on the PATH, or empty.
std::filesystem::path find_ffmpeg();

// Renders and writes one frame at a time (the window calls write_frame from
// its event loop, so that it stays responsive). The video is written under
// a temporary name beside path and renamed into place by finish(); a writer
// destroyed before finish() (cancel, error) removes it: no half-written file.
class AnimationVideoWriter {
 public:
  // Checks everything that can be checked first (path, sizes, frames, the
  // display, ffmpeg for .mp4) and sets up the render window. Throws
  // Error(InvalidArgument / Unavailable / IoError).
  AnimationVideoWriter(const std::filesystem::path& path, const Animation& animation, const VideoOptions& options);
  ~AnimationVideoWriter();
  AnimationVideoWriter(const AnimationVideoWriter&) = delete;
  AnimationVideoWriter& operator=(const AnimationVideoWriter&) = delete;

  int frame_count() const;
  int frames_written() const;
  bool all_frames_written() const { return frames_written() == frame_count(); }
  // Renders the next frame and hands it to the encoder. Error(IoError)
  // naming the file when the encoder fails; Error(InvalidArgument) when the
  // colouring gives a frame the wrong number of values.
  void write_frame();
  // After every frame: closes the encoder and moves the file into place.
  void finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every frame through AnimationVideoWriter. Throws Error(Unavailable)
// without an X display (require_display) or without ffmpeg for .mp4,
// Error(IoError) naming the file when writing fails, Error(Cancelled) when
// progress says so (polled per frame; nothing is left then).
void write_animation_video(const std::filesystem::path& path, const Animation& animation,
                           const VideoOptions& options = {}, Progress* progress = nullptr);

}  // namespace cagex::vtk
