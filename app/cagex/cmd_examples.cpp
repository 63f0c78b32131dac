// cagex examples --out DIR [--seed N]: regenerates the bundled example
// creatures (resources/examples is made with seed 0, the default).
#include <iostream>
#include <string>

#include "cagex/examples.h"
#include "command.h"

namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "examples", "Regenerate the bundled example creatures (quadruped S0/S1, long-neck target T0, "
                  "its quad-dominant and open variants, and the reference poses) as OBJ files");
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<unsigned>(0);
  sub->add_option("--out", *out, "Output folder (created if needed)")->required();
  sub->add_option("--seed", *seed,
                  "0 (default) gives the bundled files; other values perturb the proportions slightly")
      ->capture_default_str();
  sub->callback([out, seed] {
    const cagex::examples::ExampleSet set = cagex::examples::generate_examples(*seed);
    cagex::examples::write_examples(*out, set);
    const auto names = cagex::examples::example_file_names();
    const auto meshes = set.all();
    for (std::size_t i = 0; i < names.size(); ++i)
      std::cout << *out << "/" << names[i] << ": " << meshes[i]->num_vertices() << " vertices, "
                << meshes[i]->num_faces() << " faces\n";
  });
}

const bool registered = cagex::cli::register_command(900, &setup);

}  // namespace
