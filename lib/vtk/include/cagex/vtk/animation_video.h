// Video of a target's animation from a fixed camera (issue 14): Ogg Theora
// through VTK's vtkOggTheoraWriter (IOMovie), MP4 through the ffmpeg program
// when it is installed. Rendered like the screenshots (render.h), so it
// needs an X display.
#pragma once

#include <array>
#include <filesystem>

#include "cagex/export/animation_export.h"

namespace cagex::vtk {

struct VideoOptions {
  double fps = 24.0;
  int width = 640, height = 480;  // pixels, even
  bool edges = false;             // draw polygon edges
  std::array<double, 3> color{0.87, 0.84, 0.76};
  double azimuth = 30.0, elevation = 15.0;  // as RenderOptions
};

// Throws Error(InvalidArgument) unless path ends in .ogv / .ogg or .mp4, and
// Error(Unavailable) for .mp4 when no ffmpeg is on the PATH (saying so).
void check_video_path(const std::filesystem::path& path);

// The ffmpeg program on the PATH, or empty.
std::filesystem::path find_ffmpeg();

// Renders every frame with one camera that sees all of them (the principal
// view of the rest mesh, fit to the bounds of every frame) and writes the
// video. Throws Error(Unavailable) without an X display (require_display) or
// without ffmpeg for .mp4, Error(IoError) naming the file when writing fails.
void write_animation_video(const std::filesystem::path& path, const Animation& animation,
                           const VideoOptions& options = {});

}  // namespace cagex::vtk
