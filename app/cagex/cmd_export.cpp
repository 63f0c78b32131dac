// cagex export RUN_DIR: the animation of a run already made (a source
// sequence or the interpolated path) as glTF, video or a mesh sequence.
#include <memory>

#include "animation_options.h"
#include "command.h"

namespace {

struct ExportArgs {
  std::string run_dir;
  cagex::cli::AnimationExportArgs animation;
  bool quiet = false;
};

void setup(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand(
      "export", "Export the animation of a cagex run folder (its source sequence, else its interpolated frames) as "
                "glTF 2.0, a video or one mesh per frame");
  sub->add_option("run_dir", args->run_dir, "Output folder of cagex run (with metrics.json)")->required();
  cagex::cli::add_animation_export_options(sub, args->animation, "--");
  sub->add_flag("--quiet", args->quiet, "No summary");
  sub->callback([args] {
    if (!args->animation.any())
      throw cagex::Error(cagex::ErrorKind::InvalidArgument, "export: give --gltf FILE, --video FILE or --meshes DIR");
    cagex::cli::check_animation_export_args(args->animation);
    cagex::cli::export_run_animation(args->run_dir, args->animation, args->quiet);
  });
}

const bool registered = cagex::cli::register_command(25, &setup);

}  // namespace
