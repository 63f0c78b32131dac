// glTF export of an animation (issue 14): read back with tinygltf's loader,
// checked structurally (buffers, views and accessors consistent, min/max on
// every POSITION accessor, the animation's keys) and against the frames
// (base + morph target = frame within float precision); mesh sequences keep
// the faces and sort past 9999 frames.
#include <gtest/gtest.h>
// The same configuration as cagex_export's implementation (no image code).
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "cagex/export/animation_export.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "test_meshes.h"
#include "test_support.h"

namespace {

using cagex::test::TempDir;
namespace fs = std::filesystem;

cagex::Animation quad_animation(int frames) {
  cagex::Animation a;
  a.rest = cagex::test::quad_torus(12, 6, 1.0, 0.3);
  for (int k = 0; k < frames; ++k) a.frames.push_back(cagex::test::bent(a.rest, 4.0 - 0.4 * k).V);
  return a;
}

std::size_t element_bytes(const tinygltf::Accessor& a) {
  return static_cast<std::size_t>(tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType)) *
                                  tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
}

// The float data of a tightly packed accessor.
std::vector<float> floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(index);
  const tinygltf::BufferView& v = m.bufferViews.at(a.bufferView);
  const auto& data = m.buffers.at(v.buffer).data;
  std::vector<float> out(a.count * static_cast<std::size_t>(tinygltf::GetNumComponentsInType(a.type)));
  std::memcpy(out.data(), data.data() + v.byteOffset + a.byteOffset, out.size() * sizeof(float));
  return out;
}

// Structure (glTF 2.0 spec, sections 3.6 and 5): every view inside its
// buffer, every accessor inside its view, POSITION accessors with min/max
// that bound (and are attained by) the data, animation inputs with min/max.
void check_structure(const tinygltf::Model& m) {
  ASSERT_EQ(m.asset.version, "2.0");
  for (const auto& v : m.bufferViews) {
    ASSERT_GE(v.buffer, 0);
    ASSERT_LT(v.buffer, static_cast<int>(m.buffers.size()));
    EXPECT_GT(v.byteLength, 0u);
    EXPECT_LE(v.byteOffset + v.byteLength, m.buffers[v.buffer].data.size());
    EXPECT_EQ(v.byteOffset % 4, 0u);
  }
  for (const auto& a : m.accessors) {
    ASSERT_GE(a.bufferView, 0);
    const auto& v = m.bufferViews.at(a.bufferView);
    EXPECT_LE(a.byteOffset + a.count * element_bytes(a), v.byteLength);
  }
  auto check_position = [&](int index) {
    const tinygltf::Accessor& a = m.accessors.at(index);
    ASSERT_EQ(a.type, TINYGLTF_TYPE_VEC3);
    ASSERT_EQ(a.minValues.size(), 3u);
    ASSERT_EQ(a.maxValues.size(), 3u);
    const std::vector<float> x = floats(m, index);
    for (int c = 0; c < 3; ++c) {
      float lo = 1e30f, hi = -1e30f;
      for (std::size_t i = c; i < x.size(); i += 3) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
      EXPECT_EQ(static_cast<float>(a.minValues[c]), lo);
      EXPECT_EQ(static_cast<float>(a.maxValues[c]), hi);
    }
  };
  for (const auto& mesh : m.meshes)
    for (const auto& p : mesh.primitives) {
      check_position(p.attributes.at("POSITION"));
      for (const auto& t : p.targets) check_position(t.at("POSITION"));
      const auto& n = m.accessors.at(p.attributes.at("NORMAL"));
      EXPECT_EQ(n.count, m.accessors.at(p.attributes.at("POSITION")).count);
    }
  for (const auto& an : m.animations)
    for (const auto& s : an.samplers) {
      EXPECT_EQ(m.accessors.at(s.input).minValues.size(), 1u);
      EXPECT_EQ(m.accessors.at(s.input).maxValues.size(), 1u);
    }
}

void load(const fs::path& path, tinygltf::Model& model) {
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = path.extension() == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                                             : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  ASSERT_TRUE(ok) << err;
  EXPECT_TRUE(err.empty()) << err;
}

TEST(GltfExport, BinaryAndTextFilesLoadAndHoldEveryFrame) {
  TempDir dir("cagex-gltf");
  const cagex::Animation anim = quad_animation(5);
  for (const char* name : {"anim.glb", "anim.gltf"}) {
    SCOPED_TRACE(name);
    cagex::GltfOptions opt;
    opt.fps = 12;
    cagex::write_gltf(dir / name, anim, opt);
    if (std::string(name) == "anim.gltf") {
      EXPECT_TRUE(fs::exists(dir / "anim.bin"));
    }
    tinygltf::Model m;
    load(dir / name, m);
    check_structure(m);
    ASSERT_EQ(m.meshes.size(), 1u);
    const tinygltf::Primitive& p = m.meshes[0].primitives.at(0);
    EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
    ASSERT_EQ(p.targets.size(), 5u);
    // Quads are split in two for glTF only.
    EXPECT_EQ(m.accessors.at(p.indices).count, 3u * 2u * static_cast<std::size_t>(anim.rest.num_faces()));
    const std::vector<float> base = floats(m, p.attributes.at("POSITION"));
    const double diag = cagex::bounding_box_diagonal(anim.rest.V);
    for (int k = 0; k < 5; ++k) {
      const std::vector<float> d = floats(m, p.targets[k].at("POSITION"));
      double worst = 0;
      for (int v = 0; v < anim.rest.num_vertices(); ++v)
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(double(base[3 * v + c]) + double(d[3 * v + c]) - anim.frames[k](v, c)));
      EXPECT_LT(worst, 1e-6 * diag) << "frame " << k;
    }
    // One-hot weights at k / fps, linear by default.
    ASSERT_EQ(m.animations.size(), 1u);
    const auto& s = m.animations[0].samplers.at(0);
    EXPECT_EQ(s.interpolation, "LINEAR");
    const std::vector<float> t = floats(m, s.input), w = floats(m, s.output);
    ASSERT_EQ(t.size(), 5u);
    EXPECT_FLOAT_EQ(t[4], 4.0f / 12.0f);
    ASSERT_EQ(w.size(), 25u);
    for (int k = 0; k < 5; ++k)
      for (int j = 0; j < 5; ++j) EXPECT_EQ(w[5 * k + j], k == j ? 1.0f : 0.0f);
    EXPECT_EQ(m.animations[0].channels.at(0).target_path, "weights");
  }
}

TEST(GltfExport, StepKeysAndBadRequestsAreSaidClearly) {
  TempDir dir("cagex-gltf");
  cagex::Animation anim = quad_animation(3);
  cagex::GltfOptions opt;
  opt.interpolation = cagex::KeyInterpolation::Step;
  cagex::write_gltf(dir / "step.glb", anim, opt);
  tinygltf::Model m;
  load(dir / "step.glb", m);
  EXPECT_EQ(m.animations.at(0).samplers.at(0).interpolation, "STEP");
  EXPECT_THROW(cagex::write_gltf(dir / "x.fbx", anim), cagex::Error);
  opt.fps = 0;
  EXPECT_THROW(cagex::write_gltf(dir / "x.glb", anim, opt), cagex::Error);
  anim.frames[1].conservativeResize(3, 3);
  try {
    cagex::write_gltf(dir / "x.glb", anim);
    FAIL();
  } catch (const cagex::Error& e) {
    EXPECT_NE(std::string(e.what()).find("frame 1 has 3 vertices"), std::string::npos) << e.what();
  }
}

TEST(MeshSequence, FilesKeepTheFacesAndSortInFrameOrder) {
  TempDir dir("cagex-meshes");
  const cagex::Animation anim = quad_animation(3);
  for (const char* ext : {".obj", ".ply"}) {
    const auto files = cagex::write_mesh_sequence(dir / ext, anim, ext);
    ASSERT_EQ(files.size(), 3u);
    EXPECT_EQ(files[2].filename().string(), std::string("frame_0002") + ext);
    const cagex::SurfaceMesh back = cagex::read_mesh(files[2]);
    EXPECT_TRUE(back.same_faces(anim.rest));
    EXPECT_TRUE(back.is_quad_mesh());
    EXPECT_LT((back.V - anim.frames[2]).cwiseAbs().maxCoeff(), 1e-6);
  }
  // Past 9999 frames the names grow a digit (all of them, so they still sort).
  cagex::Animation many;
  many.rest = cagex::test::icosphere(0, 1.0);
  many.frames.assign(10001, many.rest.V);
  const auto files = cagex::write_mesh_sequence(dir / "many", many, ".off");
  EXPECT_EQ(files.front().filename().string(), "frame_00000.off");
  EXPECT_EQ(files.back().filename().string(), "frame_10000.off");
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  EXPECT_THROW(cagex::write_mesh_sequence(dir / "x", anim, ".stl"), cagex::Error);
}

// Counts the entries of dir whose names start with '.' (staging folders).
int hidden_entries(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().rfind('.', 0) == 0;
  return n;
}

// Cancels at the n-th poll.
class CancelAt : public cagex::Progress {
 public:
  explicit CancelAt(int n) : n_(n) {}
  bool cancelled() const override { return ++polls_ >= n_; }
  int polls() const { return polls_; }

 private:
  int n_;
  mutable int polls_ = 0;
};

TEST(StagedExports, ACancelLeavesNoFileAndAnEarlierFileStays) {
  TempDir dir("cagex-staged");
  const cagex::Animation anim = quad_animation(6);
  // glTF with its .bin: cancelled between frames, nothing (and no staging folder) is left.
  for (int at : {1, 4, 8}) {  // the first frame, the fourth, after writing (before the rename)
    CancelAt cancel(at);
    EXPECT_THROW(cagex::write_gltf(dir / "a.gltf", anim, {}, &cancel), cagex::Error);
    EXPECT_FALSE(fs::exists(dir / "a.gltf"));
    EXPECT_FALSE(fs::exists(dir / "a.bin"));
  }
  // Into a folder the export makes: a cancel removes it again; the
  // temporary files are made inside the destination folder (its parent
  // need not be writable), and never stay.
  {
    CancelAt cancel(2);
    EXPECT_THROW(cagex::write_gltf(dir / "new" / "c.glb", anim, {}, &cancel), cagex::Error);
    EXPECT_FALSE(fs::exists(dir / "new"));
    cagex::write_gltf(dir / "new" / "c.glb", anim);
    EXPECT_TRUE(fs::exists(dir / "new" / "c.glb"));
    EXPECT_EQ(hidden_entries(dir / "new"), 0);
  }
  // A mesh sequence cancelled after three frames: no folder, no frame.
  CancelAt cancel(4);
  try {
    cagex::write_mesh_sequence(dir / "seq", anim, ".obj", "frame", &cancel);
    FAIL() << "not cancelled";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Cancelled);
  }
  EXPECT_EQ(cancel.polls(), 4);
  EXPECT_FALSE(fs::exists(dir / "seq"));
  EXPECT_EQ(hidden_entries(dir.path()), 0);
  // An export replaces an earlier file as a whole; a cancelled one keeps it.
  cagex::write_gltf(dir / "b.glb", anim);
  const auto before = fs::file_size(dir / "b.glb");
  CancelAt late(3);
  EXPECT_THROW(cagex::write_gltf(dir / "b.glb", quad_animation(2), {}, &late), cagex::Error);
  EXPECT_EQ(fs::file_size(dir / "b.glb"), before);
  cagex::write_gltf(dir / "b.glb", quad_animation(2));
  EXPECT_LT(fs::file_size(dir / "b.glb"), before);
  // Into an existing folder: the frames join its other files.
  fs::create_directories(dir / "existing");
  std::ofstream(dir / "existing" / "notes.txt") << "kept";
  EXPECT_EQ(cagex::write_mesh_sequence(dir / "existing", anim, ".ply").size(), 6u);
  EXPECT_TRUE(fs::exists(dir / "existing" / "notes.txt"));
  EXPECT_TRUE(fs::exists(dir / "existing" / "frame_0005.ply"));
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

TEST(SelectFrames, ARangeKeepsTheRestAndABadRangeIsNamed) {
  const cagex::Animation anim = quad_animation(6);
  const cagex::Animation part = cagex::select_frames(anim, 2, 4);
  ASSERT_EQ(part.frames.size(), 3u);
  EXPECT_EQ(part.frames[0], anim.frames[2]);
  EXPECT_EQ(part.frames[2], anim.frames[4]);
  EXPECT_EQ(part.rest.V, anim.rest.V);
  EXPECT_EQ(cagex::select_frames(anim, 3, -1).frames.size(), 3u);
  try {
    cagex::select_frames(anim, 2, 6);
    FAIL();
  } catch (const cagex::Error& e) {
    EXPECT_NE(std::string(e.what()).find("frames 2 to 6: the animation has 6 frames (0 to 5)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(cagex::select_frames(anim, 4, 3), cagex::Error);
  EXPECT_THROW(cagex::select_frames(anim, -1, 3), cagex::Error);
}

}  // namespace
