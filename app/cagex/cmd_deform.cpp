// cagex deform: the plain cage deformation the transfer is built on (paper
// Eq. 1-3; what a cage modifier in a modelling tool does): a model inside a
// cage follows the cage's moved vertices.
#include <algorithm>
#include <iostream>
#include <memory>

#include "cagex/cage/cage_builder.h"
#include "cagex/coordinates/coordinates.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/fit/transfer.h"
#include "cagex/pipeline/pipeline.h"
#include "command.h"

namespace {

struct DeformArgs {
  std::string model, cage, deformed, out;
  std::string coords = cagex::to_string(cagex::PipelineParams{}.coords);  // cagex run's default
  bool allow_outside = false, quiet = false;
};

// The faces of a and b as sets of oriented loops: each face rotated to start
// at its smallest index, then the list sorted. A deformed cage written by a
// tool that lists the faces in another order is the same cage.
bool same_face_set(const cagex::SurfaceMesh& a, const cagex::SurfaceMesh& b) {
  if (a.num_faces() != b.num_faces() || a.num_corners() != b.num_corners()) return false;
  auto loops = [](const cagex::SurfaceMesh& m) {
    std::vector<std::vector<int>> out;
    out.reserve(m.num_faces());
    for (int f = 0; f < m.num_faces(); ++f) {
      const cagex::FaceRef r = m.face(f);
      std::vector<int> loop(r.begin(), r.end());
      std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
      out.push_back(std::move(loop));
    }
    std::sort(out.begin(), out.end());
    return out;
  };
  return loops(a) == loops(b);
}

void run(const DeformArgs& a) {
  using namespace cagex;
  const SurfaceMesh model = read_mesh(a.model);
  const Cage cage = read_cage_file(a.cage);
  const SurfaceMesh moved = read_mesh(a.deformed);
  if (moved.num_vertices() != cage.num_vertices())
    throw Error(ErrorKind::Mismatch, a.deformed + ": has " + std::to_string(moved.num_vertices()) +
                                         " vertices but the cage " + a.cage + " has " +
                                         std::to_string(cage.num_vertices()));
  // Both cage files must share their faces (in any order: only the vertex
  // positions of the moved cage are used); the rest cage's triangulation
  // (and orientation fix) then applies to the moved one too.
  const SurfaceMesh rest_faces = read_mesh(a.cage);
  if (!same_face_set(moved, rest_faces))
    throw Error(ErrorKind::Mismatch, a.deformed + ": its faces differ from those of the cage " + a.cage +
                                         " (the same vertices in the same order and the same faces, in any order,"
                                         " are needed)");
  const CoordinateKind kind = coordinate_kind_from_string(a.coords);
  const std::vector<int> outside = points_outside(cage.V, cage.F, model.V);
  if (!outside.empty() && !a.allow_outside)
    throw Error(ErrorKind::InvalidCage, a.cage + ": " + std::to_string(outside.size()) + " of " +
                                            std::to_string(model.num_vertices()) + " vertices of " + a.model +
                                            " are outside the cage (first: vertex " + std::to_string(outside[0]) +
                                            "); the cage must enclose the model (--allow-outside to go on)");
  const CageCoordinates coords = compute_coordinates(kind, model.V, cage);
  SurfaceMesh result = model;
  result.V = transfer(coords, cage, moved.V);
  const std::vector<int> inverted = inverted_faces(model, result.V);
  write_mesh(a.out, result);
  if (!a.quiet) {
    if (!outside.empty())
      std::cerr << "cagex: warning: " << outside.size() << " model vertices are outside the cage\n";
    if (!inverted.empty())
      std::cerr << "cagex: warning: " << inverted.size() << " faces are inverted by the deformation\n";
    std::cout << "wrote " << a.out << " (" << result.num_vertices() << " vertices, " << result.num_faces()
              << " faces)\n";
  }
}

void setup(CLI::App& app) {
  auto args = std::make_shared<DeformArgs>();
  CLI::App* sub = app.add_subcommand("deform", "Deform a model with a cage and its moved copy (cage modifier)");
  sub->add_option("--model", args->model, "Model inside the cage")->required();
  sub->add_option("--cage", args->cage, "Rest cage (polygon faces are triangulated)")->required();
  sub->add_option("--deformed-cage", args->deformed, "The same cage with moved vertices")->required();
  sub->add_option("--coords", args->coords, "mvc|gc|hc")->capture_default_str();
  sub->add_option("--out", args->out, "Output mesh (format by extension)")->required();
  sub->add_flag("--allow-outside", args->allow_outside, "Go on when model vertices are outside the cage");
  sub->add_flag("--quiet", args->quiet, "No summary");
  sub->callback([args] { run(*args); });
}

const bool registered = cagex::cli::register_command(30, &setup);

}  // namespace
