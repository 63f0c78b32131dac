// cagex render INPUT [-o DIR] [--width W --height H] [--edges] [--rest T0]
// [--reference FILE]: renders a mesh file, or a `cagex run` output folder, to
// PNGs off-screen (needs an X display; scripts/with-display.sh gives one):
// one per stage output and one per colour map (cagex/vtk/screenshots.h).
// Prints the written files, one per line.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cagex/mesh/error.h"
#include "cagex/vtk/screenshots.h"
#include "command.h"

namespace {

struct RenderArgs {
  std::string input;
  std::string out;
  std::string rest;
  std::string reference;
  cagex::vtk::ScreenshotOptions options;
};

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "render", "Render a mesh file or a run output folder to PNGs: stage outputs with their cages, "
                "interpolation frames, and one image per colour map (curvature, distortion, detail "
                "loss, error to a reference) with a scalar bar and a title");
  auto a = std::make_shared<RenderArgs>();
  sub->add_option("INPUT", a->input, "Mesh file, or the output folder of `cagex run`")->required();
  sub->add_option("-o,--out", a->out,
                  "Output folder (default: INPUT/screenshots for a run folder, beside a mesh file)");
  sub->add_option("--width", a->options.width, "Width of one panel in pixels")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  sub->add_option("--height", a->options.height, "Height in pixels")
      ->check(CLI::Range(64, 8192))
      ->capture_default_str();
  sub->add_flag("--edges", a->options.edges, "Draw the polygon edges (e.g. of a quad mesh)");
  sub->add_option("--frames", a->options.max_frames, "Frames in the interpolation strip")
      ->check(CLI::Range(2, 20))
      ->capture_default_str();
  sub->add_option("--rest", a->rest,
                  "Rest mesh (same faces) for the distortion maps; for a run folder: T0 "
                  "(default: from metrics.json)");
  sub->add_option("--reference", a->reference, "Reference answer (same vertex order) for the error map");
  sub->callback([a] {
    namespace fs = std::filesystem;
    if (!fs::exists(a->input))
      throw cagex::Error(cagex::ErrorKind::FileNotFound, a->input + ": no such file or folder");
    a->options.output_dir = a->out;
    a->options.rest = a->rest;
    a->options.reference = a->reference;
    const auto written = fs::is_directory(a->input)
                             ? cagex::vtk::write_run_screenshots(a->input, a->options)
                             : cagex::vtk::write_mesh_screenshots(a->input, a->options);
    for (const auto& p : written) std::cout << p.string() << "\n";
  });
}

const bool registered = cagex::cli::register_command(400, &setup);

}  // namespace
