// glTF 2.0 export of a target's animation through tinygltf (Debian's
// libtinygltf-dev, header-only: implemented in this translation unit, without
// its image loaders, which a mesh animation does not use).
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <system_error>

#include "cagex/export/animation_export.h"
#include "cagex/export/staged_files.h"
#include "cagex/mesh/error.h"
#include "cagex/shape/laplacian.h"

namespace cagex {

namespace fs = std::filesystem;

const char* to_string(KeyInterpolation k) { return enum_name(kKeyInterpolationNames, k); }
KeyInterpolation key_interpolation_from_string(const std::string& s) {
  return enum_from_name(kKeyInterpolationNames, s, "key interpolation");
}

namespace {

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

// Unit vertex normals of positions X on the rest mesh's faces; a vertex
// without faces (or with faces of zero area) gets +z: glTF wants unit normals.
Eigen::MatrixX3f unit_normals(const SurfaceMesh& rest, const Eigen::MatrixX3d& X) {
  Eigen::MatrixX3d N = vertex_normals(rest, X);
  for (Eigen::Index v = 0; v < N.rows(); ++v) {
    const double len = N.row(v).norm();
    if (len > 0 && std::isfinite(len)) N.row(v) /= len;
    else N.row(v) = Eigen::RowVector3d(0, 0, 1);
  }
  return N.cast<float>();
}

// Appends data to the one buffer as its own buffer view (4-byte aligned) and
// returns the view's index.
int add_view(tinygltf::Model& model, const void* data, std::size_t bytes, int target) {
  auto& buffer = model.buffers[0].data;
  while (buffer.size() % 4) buffer.push_back(0);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = buffer.size();
  view.byteLength = bytes;
  view.target = target;
  const auto* p = static_cast<const unsigned char*>(data);
  buffer.insert(buffer.end(), p, p + bytes);
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size()) - 1;
}

// A VEC3 float accessor of M (rows), with min and max (required on POSITION,
// also on its morph targets).
int add_vec3(tinygltf::Model& model, const Eigen::MatrixX3f& M) {
  // Row-major copy: glTF stores x y z of one vertex together.
  const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> R = M;
  tinygltf::Accessor a;
  a.bufferView = add_view(model, R.data(), sizeof(float) * static_cast<std::size_t>(R.size()), TINYGLTF_TARGET_ARRAY_BUFFER);
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_VEC3;
  a.count = static_cast<std::size_t>(R.rows());
  for (int c = 0; c < 3; ++c) {
    a.minValues.push_back(R.rows() ? R.col(c).minCoeff() : 0.0f);
    a.maxValues.push_back(R.rows() ? R.col(c).maxCoeff() : 0.0f);
  }
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

int add_scalars(tinygltf::Model& model, const std::vector<float>& values, bool with_range) {
  tinygltf::Accessor a;
  a.bufferView = add_view(model, values.data(), sizeof(float) * values.size(), 0);
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = values.size();
  if (with_range && !values.empty()) {  // required on animation inputs
    a.minValues = {*std::min_element(values.begin(), values.end())};
    a.maxValues = {*std::max_element(values.begin(), values.end())};
  }
  model.accessors.push_back(a);
  return static_cast<int>(model.accessors.size()) - 1;
}

}  // namespace

void write_gltf(const fs::path& path, const Animation& anim, const GltfOptions& options, Progress* progress) {
  const std::string ext = lower_extension(path);
  if (ext != ".glb" && ext != ".gltf")
    throw Error(ErrorKind::InvalidArgument, path.string() + ": a glTF file ends in .glb or .gltf");
  if (!(options.fps > 0) || !std::isfinite(options.fps))
    throw Error(ErrorKind::InvalidArgument, path.string() + ": the frame rate must be positive");
  const Eigen::Index nv = anim.rest.num_vertices();
  if (nv == 0 || anim.rest.num_faces() == 0)
    throw Error(ErrorKind::InvalidArgument, path.string() + ": the rest mesh has no vertices or no faces");
  if (anim.frames.empty()) throw Error(ErrorKind::InvalidArgument, path.string() + ": the animation has no frames");
  for (std::size_t k = 0; k < anim.frames.size(); ++k)
    if (anim.frames[k].rows() != nv)
      throw Error(ErrorKind::InvalidArgument, path.string() + ": frame " + std::to_string(k) + " has " +
                                                  std::to_string(anim.frames[k].rows()) + " vertices, the rest mesh " +
                                                  std::to_string(nv));

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "Cage Explorer (cagex)";
  model.buffers.resize(1);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  {
    const Eigen::MatrixX3i T = triangulate(anim.rest);  // glTF only; the run's meshes keep their polygons
    const Eigen::Matrix<std::uint32_t, Eigen::Dynamic, 3, Eigen::RowMajor> I = T.cast<std::uint32_t>();
    tinygltf::Accessor a;
    a.bufferView = add_view(model, I.data(), sizeof(std::uint32_t) * static_cast<std::size_t>(I.size()),
                            TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.type = TINYGLTF_TYPE_SCALAR;
    a.count = static_cast<std::size_t>(I.size());
    model.accessors.push_back(a);
    prim.indices = static_cast<int>(model.accessors.size()) - 1;
  }
  const Eigen::MatrixX3f rest_positions = anim.rest.V.cast<float>();
  const Eigen::MatrixX3f rest_normals = unit_normals(anim.rest, anim.rest.V);
  prim.attributes["POSITION"] = add_vec3(model, rest_positions);
  prim.attributes["NORMAL"] = add_vec3(model, rest_normals);

  const std::size_t n = anim.frames.size();
  std::vector<tinygltf::Value> names;
  for (std::size_t k = 0; k < n; ++k) {
    check_cancelled(progress, "glTF");
    report(progress, "glTF", 0.9 * static_cast<double>(k) / static_cast<double>(n));
    // Displacements from the base, taken in double before the cast so that
    // base + displacement is the frame within float precision.
    const Eigen::MatrixX3f dP = (anim.frames[k] - anim.rest.V).cast<float>();
    const Eigen::MatrixX3f dN = unit_normals(anim.rest, anim.frames[k]) - rest_normals;
    std::map<std::string, int> target;
    target["POSITION"] = add_vec3(model, dP);
    target["NORMAL"] = add_vec3(model, dN);
    prim.targets.push_back(target);
    std::string digits = std::to_string(k);
    const std::size_t width = std::max<std::size_t>(3, std::to_string(n - 1).size());
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    names.emplace_back("frame_" + digits);
  }

  tinygltf::Mesh mesh;
  mesh.name = options.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(n, 0.0);
  mesh.weights[0] = 1.0;
  // Blender and three.js name the morph targets (shape keys) from this.
  tinygltf::Value::Object extras;
  extras["targetNames"] = tinygltf::Value(names);
  mesh.extras = tinygltf::Value(extras);
  model.meshes.push_back(mesh);

  tinygltf::Node node;
  node.name = options.name;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.name = "Cage Explorer";
  scene.nodes.push_back(0);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  // Weights: frame k is the one-hot vector e_k at time k / fps; linear keys
  // blend two consecutive frames in between.
  std::vector<float> times(n), weights(n * n, 0.0f);
  for (std::size_t k = 0; k < n; ++k) {
    times[k] = static_cast<float>(static_cast<double>(k) / options.fps);
    weights[k * n + k] = 1.0f;
  }
  tinygltf::AnimationSampler sampler;
  sampler.input = add_scalars(model, times, true);
  sampler.output = add_scalars(model, weights, false);
  sampler.interpolation = options.interpolation == KeyInterpolation::Step ? "STEP" : "LINEAR";
  tinygltf::AnimationChannel channel;
  channel.sampler = 0;
  channel.target_node = 0;
  channel.target_path = "weights";
  tinygltf::Animation animation;
  animation.name = options.name + " animation";
  animation.samplers.push_back(sampler);
  animation.channels.push_back(channel);
  model.animations.push_back(animation);

  const bool binary = ext == ".glb";
  model.buffers[0].name = "animation";
  if (!binary) model.buffers[0].uri = path.stem().string() + ".bin";  // written beside the .gltf

  check_cancelled(progress, "glTF");
  // Written beside path under temporary names (the .bin named as the .gltf
  // refers to it), then renamed into place: never half of a file.
  StagedFiles staged(path.has_parent_path() ? path.parent_path() : fs::path("."), StagedFiles::Where::Inside,
                     path.filename().string());
  const fs::path tmp = staged.path(path.filename().string());
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&model, tmp.string(), false, binary, !binary, binary))
    throw Error(ErrorKind::IoError, path.string() + ": cannot write the glTF file");
  check_cancelled(progress, "glTF");
  if (binary) staged.commit({path.filename().string()});
  else staged.commit({path.stem().string() + ".bin", path.filename().string()});
  report(progress, "glTF", 1.0);
}

}  // namespace cagex
