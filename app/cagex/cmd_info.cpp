// cagex info FILE... [--json]: reads each mesh and prints its validation
// report (cagex/mesh/validate.h). Any file that cannot be read stops the command
// with one line on stderr naming the file, the element and the reason.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "command.h"

namespace {

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "info", "Read meshes (.obj .off .ply .stl .vtp) and report counts, face sizes, components, "
              "boundary loops, genus, non-manifold elements, degenerate faces, duplicate and "
              "non-finite vertices, bounding box");
  auto files = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("FILE", *files, "Mesh file(s)")->required();
  sub->add_flag("--json", *json, "Print JSON (an object for one file, an array for several)");
  sub->callback([files, json] {
    nlohmann::json all = nlohmann::json::array();
    for (std::size_t i = 0; i < files->size(); ++i) {
      const std::string& file = (*files)[i];
      const cagex::MeshReport report = cagex::validate(cagex::read_mesh(file));
      if (*json) {
        nlohmann::json j = report;
        j["file"] = file;
        all.push_back(std::move(j));
      } else {
        if (files->size() > 1) std::cout << (i ? "\n" : "") << "== " << file << "\n";
        std::cout << cagex::to_text(report);
      }
    }
    if (*json) std::cout << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  });
}

const bool registered = cagex::cli::register_command(100, &setup);

}  // namespace
