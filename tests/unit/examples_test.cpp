// The example-creature generator: topology of every output, the pose
// relations between them, the skinning mathematics, and that the bundled
// files in resources/examples are what the generator makes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/mesh/validate.h"
#include "examples_test_support.h"
#include "test_support.h"

namespace cagex::examples::test {

const ExampleSet& bundled_set() {
  static const ExampleSet set = generate_examples(0);
  return set;
}

namespace {

struct Topology {
  int vertices = 0, edges = 0, faces = 0;
  int boundary_edges = 0, non_manifold_edges = 0, inconsistent_edges = 0;
  int non_manifold_vertices = 0, isolated_vertices = 0;
  int components = 0, boundary_loops = 0;
  int degenerate_faces = 0;
  double signed_volume = 0;
  int euler() const { return vertices - edges + faces; }
};

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Counts everything a closed, manifold, oriented surface must get right.
Topology topology(const SurfaceMesh& m) {
  Topology t;
  t.vertices = m.num_vertices();
  t.faces = m.num_faces();
  const double diag = bounding_box_diagonal(m.V);
  std::map<std::pair<int, int>, int> directed;
  std::map<std::pair<int, int>, int> undirected;
  std::vector<int> parent(m.num_vertices());
  std::iota(parent.begin(), parent.end(), 0);
  std::vector<int> used(m.num_vertices(), 0);
  for (int f = 0; f < m.num_faces(); ++f) {
    const FaceRef face = m.face(f);
    std::set<int> distinct(face.begin(), face.end());
    // Degenerate: repeated vertex or (near) zero area relative to the model size.
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (int c = 1; c + 1 < face.size; ++c)
      area += (m.V.row(face[c]) - m.V.row(face[0])).cross(m.V.row(face[c + 1]) - m.V.row(face[0])).transpose();
    if (static_cast<int>(distinct.size()) != face.size || area.norm() < 1e-12 * diag * diag) ++t.degenerate_faces;
    for (int c = 0; c < face.size; ++c) {
      const int a = face[c], b = face[(c + 1) % face.size];
      ++directed[{a, b}];
      ++undirected[{std::min(a, b), std::max(a, b)}];
      parent[find_root(parent, a)] = find_root(parent, b);
      ++used[a];
    }
    for (int c = 1; c + 1 < face.size; ++c)
      t.signed_volume += m.V.row(face[0]).dot(m.V.row(face[c]).cross(m.V.row(face[c + 1]))) / 6.0;
  }
  t.edges = static_cast<int>(undirected.size());
  for (const auto& [e, n] : undirected) {
    if (n == 1) ++t.boundary_edges;
    if (n > 2) ++t.non_manifold_edges;
  }
  for (const auto& [e, n] : directed)
    if (n > 1) ++t.inconsistent_edges;  // the same directed edge twice: flipped neighbour
  std::set<int> roots;
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (used[v] == 0) {
      ++t.isolated_vertices;
      continue;
    }
    roots.insert(find_root(parent, v));
  }
  t.components = static_cast<int>(roots.size());
  // Vertex manifoldness: the faces around each vertex form one fan. Walk the
  // "next edge around v" map from one incident edge and count how many of
  // v's corners are reached.
  std::vector<std::vector<std::pair<int, int>>> fan(m.num_vertices());  // (prev, next) per corner
  for (int f = 0; f < m.num_faces(); ++f) {
    const FaceRef face = m.face(f);
    for (int c = 0; c < face.size; ++c)
      fan[face[c]].emplace_back(face[(c + face.size - 1) % face.size], face[(c + 1) % face.size]);
  }
  for (int v = 0; v < m.num_vertices(); ++v) {
    if (fan[v].empty()) continue;
    std::map<int, int> next_of;  // corner (prev, next) keyed by next; the walk goes backwards round v
    for (const auto& [p, n] : fan[v]) next_of[n] = p;
    // Start at a boundary corner if there is one (its 'next' is not any corner's prev).
    std::set<int> prevs;
    for (const auto& [p, n] : fan[v]) prevs.insert(p);
    int start = fan[v][0].second;
    for (const auto& [p, n] : fan[v])
      if (!prevs.count(n)) start = n;  // nothing follows this corner: the walk starts here
    int reached = 0, at = start;
    std::set<int> seen;
    while (next_of.count(at) && !seen.count(at)) {
      seen.insert(at);
      at = next_of[at];
      ++reached;
    }
    if (reached != static_cast<int>(fan[v].size())) ++t.non_manifold_vertices;
  }
  // Boundary loops: chain the directed boundary edges.
  std::map<int, int> next;
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) next[e.first] = e.second;
  while (!next.empty()) {
    int v = next.begin()->first;
    while (next.count(v)) {
      const int w = next[v];
      next.erase(v);
      v = w;
    }
    ++t.boundary_loops;
  }
  return t;
}

void expect_closed_genus0(const SurfaceMesh& m, const std::string& name) {
  SCOPED_TRACE(name);
  const Topology t = topology(m);
  EXPECT_EQ(t.boundary_edges, 0);
  EXPECT_EQ(t.non_manifold_edges, 0);
  EXPECT_EQ(t.inconsistent_edges, 0);
  EXPECT_EQ(t.non_manifold_vertices, 0);
  EXPECT_EQ(t.isolated_vertices, 0);
  EXPECT_EQ(t.degenerate_faces, 0);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.euler(), 2) << "genus " << (2 - t.euler()) / 2;
  EXPECT_GT(t.signed_volume, 0.0) << "faces must be oriented outward";
}

double mean_edge_length(const SurfaceMesh& m) {
  double sum = 0;
  int n = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const FaceRef face = m.face(f);
    for (int c = 0; c < face.size; ++c, ++n) sum += (m.V.row(face[c]) - m.V.row(face[(c + 1) % face.size])).norm();
  }
  return sum / n;
}

// Minimal OBJ reading for the committed files (v and f lines only, as written
// by write_obj), so this test does not depend on the general reader.
SurfaceMesh read_bundled_obj(const std::filesystem::path& path) {
  std::ifstream in(path);
  SurfaceMesh m;
  std::vector<Eigen::Vector3d> points;
  std::string line;
  std::vector<int> face;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::Vector3d p;
      s >> p.x() >> p.y() >> p.z();
      points.push_back(p);
    } else if (tag == "f") {
      face.clear();
      int v;
      while (s >> v) face.push_back(v - 1);
      m.add_face(face);
    }
  }
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return m;
}

TEST(ExamplesTopology, ClosedMeshesAreWatertightManifoldGenusZero) {
  const ExampleSet& s = bundled_set();
  expect_closed_genus0(s.quadruped_rest, "quadruped-rest");
  expect_closed_genus0(s.quadruped_gallop, "quadruped-gallop");
  expect_closed_genus0(s.longneck_rest, "longneck-rest");
  expect_closed_genus0(s.longneck_gallop_reference, "longneck-gallop-reference");
  expect_closed_genus0(s.longneck_quad_rest, "longneck-quad-rest");
  expect_closed_genus0(s.longneck_quad_gallop_reference, "longneck-quad-gallop-reference");
}

TEST(ExamplesTopology, OpenMeshHasExactlyOneBoundaryLoop) {
  for (const SurfaceMesh* m : {&bundled_set().longneck_open_rest, &bundled_set().longneck_open_gallop_reference}) {
    const Topology t = topology(*m);
    EXPECT_EQ(t.boundary_loops, 1);
    EXPECT_GT(t.boundary_edges, 6);  // a real opening, not a slit
    EXPECT_EQ(t.non_manifold_edges, 0);
    EXPECT_EQ(t.non_manifold_vertices, 0);
    EXPECT_EQ(t.inconsistent_edges, 0);
    EXPECT_EQ(t.isolated_vertices, 0);
    EXPECT_EQ(t.degenerate_faces, 0);
    EXPECT_EQ(t.components, 1);
    EXPECT_EQ(t.euler(), 1);  // a disc: genus 0 with one hole
  }
}

TEST(ExamplesTopology, VertexBudgetsAndCounts) {
  const ExampleSet& s = bundled_set();
  for (const SurfaceMesh* m : s.all()) {
    EXPECT_GE(m->num_vertices(), 1500);
    EXPECT_LE(m->num_vertices(), 6000);
  }
  EXPECT_NE(s.longneck_rest.num_vertices(), s.quadruped_rest.num_vertices());
  EXPECT_LT(s.longneck_open_rest.num_vertices(), s.longneck_rest.num_vertices());
}

TEST(ExamplesTopology, NoSelfIntersections) {
  const ExampleSet& s = bundled_set();
  const std::vector<std::string> names = example_file_names();
  const auto meshes = s.all();
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    EXPECT_FALSE(self_intersects(*meshes[i])) << names[i];
  }
}

TEST(ExamplesPoses, SourcePairIsIsomorphicAndReallyMoves) {
  const ExampleSet& s = bundled_set();
  ASSERT_EQ(s.quadruped_gallop.num_vertices(), s.quadruped_rest.num_vertices());
  EXPECT_TRUE(s.quadruped_gallop.same_faces(s.quadruped_rest));
  const double diag = bounding_box_diagonal(s.quadruped_rest.V);
  const double moved = (s.quadruped_gallop.V - s.quadruped_rest.V).rowwise().norm().maxCoeff();
  EXPECT_GT(moved, 0.15 * diag);  // the legs swing
  // LBS near the joints may stretch a little, but the surface stays intact.
  const double ratio = mean_edge_length(s.quadruped_gallop) / mean_edge_length(s.quadruped_rest);
  EXPECT_NEAR(ratio, 1.0, 0.05);
}

TEST(ExamplesPoses, TargetReferencesFollowTheirRestMeshes) {
  const ExampleSet& s = bundled_set();
  EXPECT_TRUE(s.longneck_gallop_reference.same_faces(s.longneck_rest));
  EXPECT_TRUE(s.longneck_quad_gallop_reference.same_faces(s.longneck_quad_rest));
  EXPECT_TRUE(s.longneck_open_gallop_reference.same_faces(s.longneck_open_rest));
  // The quad mesh has T0's vertices, so its reference is T_ref's positions.
  EXPECT_EQ(s.longneck_quad_rest.V, s.longneck_rest.V);
  EXPECT_EQ(s.longneck_quad_gallop_reference.V, s.longneck_gallop_reference.V);
  // Every open-mesh vertex is a T0 vertex, with T_ref's position for it.
  const double diag = bounding_box_diagonal(s.longneck_rest.V);
  int matched = 0;
  for (int i = 0, j = 0; i < s.longneck_open_rest.num_vertices(); ++i) {
    while (j < s.longneck_rest.num_vertices() && s.longneck_rest.V.row(j) != s.longneck_open_rest.V.row(i)) ++j;
    ASSERT_LT(j, s.longneck_rest.num_vertices()) << "open vertex " << i << " is not a T0 vertex (in order)";
    EXPECT_LT((s.longneck_gallop_reference.V.row(j) - s.longneck_open_gallop_reference.V.row(i)).norm(), 1e-12 * diag);
    ++matched;
  }
  EXPECT_EQ(matched, s.longneck_open_rest.num_vertices());
}

TEST(ExamplesQuads, MostlyConvexQuadsCoveringTheSameSurface) {
  const ExampleSet& s = bundled_set();
  const SurfaceMesh& q = s.longneck_quad_rest;
  int quads = 0, triangles = 0;
  for (int f = 0; f < q.num_faces(); ++f) (q.face_size(f) == 4 ? quads : triangles)++;
  EXPECT_EQ(quads + triangles, q.num_faces());
  EXPECT_GT(quads, 2 * triangles) << quads << " quads, " << triangles << " triangles";
  // Pairing only merges triangles: 2 quads + triangles = T0's triangle count.
  EXPECT_EQ(2 * quads + triangles, s.longneck_rest.num_faces());
  // Quads are convex: the fan triangles of each quad face the same way as the
  // other diagonal's triangles.
  for (int f = 0; f < q.num_faces(); ++f) {
    if (q.face_size(f) != 4) continue;
    const FaceRef c = q.face(f);
    auto n = [&](int a, int b, int d) -> Eigen::Vector3d {
      return (q.V.row(b) - q.V.row(a)).cross(q.V.row(d) - q.V.row(a)).transpose();
    };
    const Eigen::Vector3d n0 = n(c[0], c[1], c[2]) + n(c[0], c[2], c[3]);
    ASSERT_GT(n(c[1], c[2], c[3]).dot(n0), 0.0) << "quad " << f;
    ASSERT_GT(n(c[1], c[3], c[0]).dot(n0), 0.0) << "quad " << f;
  }
}

TEST(ExamplesQuads, PairingTwoTrianglesOfASquare) {
  // A unit square as two triangles becomes one quad with the same winding.
  SurfaceMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  m.add_face({0, 1, 2});
  m.add_face({0, 2, 3});
  const SurfaceMesh q = pair_triangles_into_quads(m);
  ASSERT_EQ(q.num_faces(), 1);
  ASSERT_EQ(q.face_size(0), 4);
  const FaceRef c = q.face(0);
  const Eigen::Vector3d normal = (q.V.row(c[1]) - q.V.row(c[0])).cross(q.V.row(c[2]) - q.V.row(c[1])).transpose();
  EXPECT_GT(normal.z(), 0.0);
  std::set<int> corners(c.begin(), c.end());
  EXPECT_EQ(corners, (std::set<int>{0, 1, 2, 3}));
}

TEST(ExamplesSkinning, WeightsArePartitionOfUnity) {
  const CreatureSpec spec = longneck_spec();
  const SurfaceMesh& rest = bundled_set().longneck_rest;
  const Eigen::MatrixXd W = skinning_weights(spec, rest);
  ASSERT_EQ(W.rows(), rest.num_vertices());
  ASSERT_EQ(W.cols(), static_cast<Eigen::Index>(spec.skeleton.joints.size()));
  EXPECT_GE(W.minCoeff(), 0.0);
  EXPECT_LT((W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  // A hoof vertex belongs (almost only) to its lower leg: pastern and cannon.
  const int hoof = spec.skeleton.find("hoof_front_l"), fetlock = spec.skeleton.find("fetlock_l"),
            elbow = spec.skeleton.find("elbow_l");
  Eigen::Index nearest;
  (rest.V.rowwise() - spec.skeleton.joints[hoof].rest.transpose()).rowwise().squaredNorm().minCoeff(&nearest);
  EXPECT_GT(W(nearest, fetlock), 0.5);
  EXPECT_GT(W(nearest, fetlock) + W(nearest, elbow), 0.95);
}

TEST(ExamplesSkinning, RestPoseReproducesRestAndRootRotationIsRigid) {
  const CreatureSpec spec = quadruped_spec();
  const SurfaceMesh& rest = bundled_set().quadruped_rest;
  const Eigen::MatrixXd W = skinning_weights(spec, rest);
  const double diag = bounding_box_diagonal(rest.V);
  const Eigen::MatrixX3d same = linear_blend_skinning(rest.V, W, joint_transforms(spec.skeleton, Pose{}));
  EXPECT_LT((same - rest.V).cwiseAbs().maxCoeff(), 1e-12 * diag);
  // Rotating the root turns the whole creature rigidly about the root joint.
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, -0.2).normalized();
  const Pose turn{{"root", {axis, 0.7}}};
  const Eigen::MatrixX3d turned = linear_blend_skinning(rest.V, W, joint_transforms(spec.skeleton, turn));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, axis).toRotationMatrix();
  const Eigen::RowVector3d c = spec.skeleton.joints[0].rest.transpose();
  const Eigen::MatrixX3d expected = ((rest.V.rowwise() - c) * R.transpose()).rowwise() + c;
  EXPECT_LT((turned - expected).cwiseAbs().maxCoeff(), 1e-12 * diag);
}

TEST(ExamplesSkinning, JointTransformsComposeAlongTheChain) {
  const CreatureSpec spec = quadruped_spec();
  const Pose pose = gallop_pose();
  const auto G = joint_transforms(spec.skeleton, pose);
  // Every joint's rest position maps where its parent's transform sends it
  // (a joint rotates about itself, so it stays attached to its parent).
  for (std::size_t j = 0; j < spec.skeleton.joints.size(); ++j) {
    const Joint& joint = spec.skeleton.joints[j];
    if (joint.parent < 0) continue;
    const Eigen::Vector4d x(joint.rest.x(), joint.rest.y(), joint.rest.z(), 1.0);
    EXPECT_LT((G[j] * x - G[joint.parent] * x).norm(), 1e-12) << joint.name;
    EXPECT_LT((G[j].topLeftCorner<3, 3>().transpose() * G[j].topLeftCorner<3, 3>() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
  EXPECT_THROW(joint_transforms(spec.skeleton, Pose{{"wing", {}}}), cagex::Error);
}

TEST(ExamplesSpecs, SameJointNamesDifferentProportions) {
  const CreatureSpec a = quadruped_spec(), b = longneck_spec();
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
    EXPECT_EQ(a.skeleton.joints[j].name, b.skeleton.joints[j].name);
    EXPECT_EQ(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent);
  }
  auto length = [](const CreatureSpec& s, const std::string& from, const std::string& to) {
    return (s.skeleton.joints[s.skeleton.find(to)].rest - s.skeleton.joints[s.skeleton.find(from)].rest).norm();
  };
  // The target: relatively longer neck, shorter legs (per body length).
  const double body_a = length(a, "pelvis", "chest"), body_b = length(b, "pelvis", "chest");
  EXPECT_GT(length(b, "neck", "head") / body_b, 1.5 * length(a, "neck", "head") / body_a);
  EXPECT_LT(length(b, "shoulder_l", "hoof_front_l"), 0.85 * length(a, "shoulder_l", "hoof_front_l"));
  // The field is negative inside (at the root) and positive well outside.
  EXPECT_LT(body_field(a, a.skeleton.joints[0].rest), 0.0);
  EXPECT_GT(body_field(a, Eigen::Vector3d(0, 5, 0)), 0.0);
  // Another seed perturbs the rest positions, deterministically.
  EXPECT_NE(quadruped_spec(7).skeleton.joints[1].rest, a.skeleton.joints[1].rest);
  EXPECT_EQ(quadruped_spec(7).skeleton.joints[1].rest, quadruped_spec(7).skeleton.joints[1].rest);
}

TEST(ExamplesBundledFiles, RegenerationReproducesTheCommittedFiles) {
  const std::filesystem::path dir = cagex::test::source_dir() / "resources" / "examples";
  const ExampleSet& s = bundled_set();
  const auto names = example_file_names();
  const auto meshes = s.all();
  for (std::size_t i = 0; i < names.size(); ++i) {
    SCOPED_TRACE(names[i]);
    ASSERT_TRUE(std::filesystem::exists(dir / names[i])) << (dir / names[i]);
    const SurfaceMesh committed = read_bundled_obj(dir / names[i]);
    ASSERT_EQ(committed.num_vertices(), meshes[i]->num_vertices());
    EXPECT_TRUE(committed.same_faces(*meshes[i]));
    // %.9g in the file; allow for that and for last-bit differences in VTK.
    const double diag = bounding_box_diagonal(meshes[i]->V);
    EXPECT_LT((committed.V - meshes[i]->V).cwiseAbs().maxCoeff(), 1e-6 * diag);
  }
}

TEST(ExamplesBundledFiles, CoreReaderAndValidationAcceptThem) {
  // The project's own reader and validation report (lib/core) on the files.
  const std::filesystem::path dir = cagex::test::source_dir() / "resources" / "examples";
  const auto names = example_file_names();
  std::vector<SurfaceMesh> read;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    read.push_back(read_mesh(dir / name));
    const MeshReport r = validate(read.back());
    const bool open = name.find("open") != std::string::npos;
    EXPECT_EQ(r.closed, !open);
    EXPECT_EQ(r.num_boundary_loops, open ? 1 : 0);
    EXPECT_TRUE(r.is_clean());
    EXPECT_TRUE(r.consistently_oriented);
    EXPECT_EQ(r.num_components, 1);
    EXPECT_EQ(r.num_isolated_vertices, 0);
    EXPECT_EQ(r.num_duplicate_vertices, 0);
    EXPECT_EQ(r.euler_characteristic, open ? 1 : 2);
  }
  EXPECT_NO_THROW(check_isomorphic(read[0], names[0], read[1], names[1]));
  for (std::size_t i = 2; i < names.size(); i += 2)
    EXPECT_NO_THROW(check_isomorphic(read[i], names[i], read[i + 1], names[i + 1]));
  EXPECT_THROW(check_isomorphic(read[0], names[0], read[2], names[2]), cagex::Error);
}

}  // namespace
}  // namespace cagex::examples::test
