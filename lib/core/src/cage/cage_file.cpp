// User cage files (paper Sec. 3.2): any polygon mesh read_mesh reads, fan
// triangulated, reoriented outward when its enclosed volume is negative.
#include <string>

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"

namespace cagex {

Cage read_cage_file(const std::filesystem::path& path, bool* flipped) {
  const SurfaceMesh mesh = read_mesh(path);
  if (mesh.num_faces() == 0) throw Error(ErrorKind::NoFaces, path.string() + ": the cage has no faces");
  Cage cage;
  cage.V = mesh.V;
  cage.F = triangulate(mesh);
  const double vol = signed_volume(cage.V, cage.F);
  const bool flip = vol < 0;
  if (flip) cage.F.col(1).swap(cage.F.col(2));
  if (flipped) *flipped = flip;
  check_cage(cage, path.string());
  return cage;
}

}  // namespace cagex
