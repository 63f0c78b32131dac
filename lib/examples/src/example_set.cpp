// The bundled example set: the two creatures, their poses, the quad-dominant
// and the open variants of the target, and writing them as OBJ files.
#include <cstdio>
#include <map>
#include <memory>
#include <system_error>

#include "cagex/mesh/error.h"
#include "cagex/examples.h"
#include "internal.h"

namespace cagex::examples {

namespace {

SurfaceMesh with_positions(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
  SurfaceMesh out = mesh;
  out.V = V;
  return out;
}

// Number of boundary loops (directed edges without a twin, chained), or -1
// when a boundary vertex has more than one outgoing boundary edge.
int boundary_loops(const SurfaceMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (int f = 0; f < mesh.num_faces(); ++f) {
    const FaceRef face = mesh.face(f);
    for (int c = 0; c < face.size; ++c) ++directed[{face[c], face[(c + 1) % face.size]}];
  }
  std::map<int, int> next;
  for (const auto& [e, count] : directed)
    if (!directed.count({e.second, e.first})) {
      if (next.count(e.first)) return -1;
      next[e.first] = e.second;
    }
  int loops = 0;
  while (!next.empty()) {
    int v = next.begin()->first;
    while (next.count(v)) {
      const int w = next[v];
      next.erase(v);
      v = w;
    }
    ++loops;
  }
  return loops;
}

}  // namespace

std::vector<const SurfaceMesh*> ExampleSet::all() const {
  return {&quadruped_rest,     &quadruped_gallop,
          &longneck_rest,      &longneck_gallop_reference,
          &longneck_quad_rest, &longneck_quad_gallop_reference,
          &longneck_open_rest, &longneck_open_gallop_reference};
}

std::vector<std::string> example_file_names() {
  return {"quadruped-rest.obj",      "quadruped-gallop.obj",
          "longneck-rest.obj",       "longneck-gallop-reference.obj",
          "longneck-quad-rest.obj",  "longneck-quad-gallop-reference.obj",
          "longneck-open-rest.obj",  "longneck-open-gallop-reference.obj"};
}

ExampleSet generate_examples(unsigned seed) {
  ExampleSet set;
  const Pose pose = gallop_pose();

  const CreatureSpec source = quadruped_spec(seed);
  set.quadruped_rest = generate_surface(source);
  const Eigen::MatrixXd Ws = skinning_weights(source, set.quadruped_rest);
  set.quadruped_gallop = with_positions(
      set.quadruped_rest,
      linear_blend_skinning(set.quadruped_rest.V, Ws, joint_transforms(source.skeleton, pose)));

  const CreatureSpec target = longneck_spec(seed);
  set.longneck_rest = generate_surface(target);
  const Eigen::MatrixXd Wt = skinning_weights(target, set.longneck_rest);
  const Eigen::MatrixX3d T_ref =
      linear_blend_skinning(set.longneck_rest.V, Wt, joint_transforms(target.skeleton, pose));
  set.longneck_gallop_reference = with_positions(set.longneck_rest, T_ref);

  // Same vertices (so the same skinning weights per vertex), quad faces.
  set.longneck_quad_rest = pair_triangles_into_quads(set.longneck_rest);
  set.longneck_quad_gallop_reference = with_positions(set.longneck_quad_rest, T_ref);

  // An open mouth: the faces around the front of the muzzle are removed.
  const Joint& head = target.skeleton.joints[target.skeleton.find("head")];
  const Joint& muzzle = target.skeleton.joints[target.skeleton.find("muzzle")];
  const Eigen::Vector3d forward = (muzzle.rest - head.rest).normalized();
  double muzzle_radius = 0.0;
  for (const Part& p : target.parts)
    if (p.b == target.skeleton.find("muzzle")) muzzle_radius = p.rb;
  std::vector<int> kept;
  set.longneck_open_rest =
      cut_opening(set.longneck_rest, muzzle.rest + forward * muzzle_radius, 1.0 * muzzle_radius, &kept);
  Eigen::MatrixX3d T_ref_open(static_cast<Eigen::Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) T_ref_open.row(static_cast<Eigen::Index>(i)) = T_ref.row(kept[i]);
  set.longneck_open_gallop_reference = with_positions(set.longneck_open_rest, T_ref_open);
  const int loops = boundary_loops(set.longneck_open_rest);
  if (loops != 1)
    throw Error(ErrorKind::NumericalFailure,
                "longneck-open: cutting the mouth gave " + std::to_string(loops) +
                    " boundary loops (-1: a pinched boundary vertex), expected 1");
  return set;
}

void write_obj(const std::filesystem::path& path, const SurfaceMesh& mesh, const std::string& comment) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(tmp.string().c_str(), "wb"), &std::fclose);
  if (!file) throw Error(ErrorKind::IoError, path.string() + ": cannot open for writing");
  std::FILE* out = file.get();
  std::fprintf(out, "# %s\n# %d vertices, %d faces\n", comment.c_str(), mesh.num_vertices(), mesh.num_faces());
  for (int i = 0; i < mesh.num_vertices(); ++i)
    std::fprintf(out, "v %.9g %.9g %.9g\n", mesh.V(i, 0), mesh.V(i, 1), mesh.V(i, 2));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    std::fputc('f', out);
    for (int v : mesh.face(f)) std::fprintf(out, " %d", v + 1);
    std::fputc('\n', out);
  }
  if (std::ferror(out)) throw Error(ErrorKind::IoError, path.string() + ": write failed");
  file.reset();
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(ErrorKind::IoError, path.string() + ": cannot rename temporary file: " + ec.message());
}

void write_examples(const std::filesystem::path& dir, const ExampleSet& set) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error(ErrorKind::IoError, dir.string() + ": cannot create folder: " + ec.message());
  const auto names = example_file_names();
  const auto meshes = set.all();
  for (std::size_t i = 0; i < names.size(); ++i)
    write_obj(dir / names[i], *meshes[i],
              "Cage Explorer example " + names[i] + " (made by `cagex examples`, lib/examples)");
}

}  // namespace cagex::examples
