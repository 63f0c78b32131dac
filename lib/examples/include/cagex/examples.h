// The project's own example models: a procedural creature generator.
//
// A creature is a small skeleton (joints with a parent and a rest position)
// plus shaped parts (tapered capsules and ellipsoids), each bound to one joint.
// The surface is the zero level set of a smooth union of the parts' distance
// fields, sampled on a grid, meshed by flying edges, smoothed (windowed sinc),
// decimated to a vertex budget (quadric decimation) and cleaned into one
// closed, outward-oriented, manifold triangle component. Poses come from
// linear-blend skinning of the rest surface on the skeleton's joint angles.
//
// Everything here is deterministic: the same spec (and seed) gives the same
// mesh, bit for bit, on the same machine.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cagex/mesh/mesh.h"

namespace cagex::examples {

struct Joint {
  std::string name;
  int parent = -1;         // index into Skeleton::joints, -1 for the root
  Eigen::Vector3d rest;    // rest position, world frame (x forward, y up, z left)
};

struct Skeleton {
  std::vector<Joint> joints;  // parents come before their children
  int find(const std::string& name) const;  // -1 when absent
};

// One shaped part of the body. A RoundCone is the convex hull of two spheres
// (centres at joints a and b, radii ra and rb); an Ellipsoid is centred at
// the midpoint of a and b, its first axis along b - a with semi-axis
// |b - a| / 2 + ra, the other two semi-axes rb (up) and rc (sideways).
// offset_a / offset_b shift the end points off the joints (world frame).
// The part moves with joint `bound` (its global transform) when skinned.
struct Part {
  enum Kind { RoundCone, Ellipsoid };
  Kind kind = RoundCone;
  int a = 0, b = 0;
  Eigen::Vector3d offset_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_b = Eigen::Vector3d::Zero();
  double ra = 0.1, rb = 0.1, rc = 0.1;
  double blend = 0.08;  // smooth-union radius with the rest of the body
  int bound = 0;        // joint whose transform moves this part
};

struct CreatureSpec {
  std::string name;
  Skeleton skeleton;
  std::vector<Part> parts;
  double grid_spacing = 0.012;  // sampling step of the implicit field
  int vertex_budget = 3000;     // target vertex count after decimation
  int smoothing_iterations = 20;
};

// A pose: a local rotation per joint (axis-angle, world-frame axis at rest),
// applied about the joint's rest position to the joint's subtree. Joints not
// named keep their rest orientation.
struct JointRotation {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double angle = 0.0;  // radians
};
using Pose = std::map<std::string, JointRotation>;

// The two creatures. seed 0 gives the bundled files; another seed perturbs
// the proportions slightly (a few percent), still deterministically.
CreatureSpec quadruped_spec(unsigned seed = 0);
CreatureSpec longneck_spec(unsigned seed = 0);
// The galloping pose, by joint name (both creatures share the names).
Pose gallop_pose();

// Signed distance (approximate, negative inside) of the blended body at p.
double body_field(const CreatureSpec& spec, const Eigen::Vector3d& p);

// The rest surface: one closed, manifold, outward-oriented triangle mesh.
// Throws cagex::Error(NumericalFailure) naming the creature if the mesher
// does not give one component.
SurfaceMesh generate_surface(const CreatureSpec& spec);

// Skinning weights W (#V by #joints): for each vertex, normalised weights
// exp(-(d_p - d_min) / falloff) over the parts' distances d_p, summed per
// bound joint, then smoothed over the mesh's edges (`smoothing` Jacobi steps).
// Rows are non-negative and sum to 1.
Eigen::MatrixXd skinning_weights(const CreatureSpec& spec, const SurfaceMesh& rest,
                                 int smoothing = 10);

// Global rigid transform (4x4) of every joint for a pose:
//   G_j = G_parent(j) * T(rest_j) * R_j * T(-rest_j).
std::vector<Eigen::Matrix4d> joint_transforms(const Skeleton& skeleton, const Pose& pose);

// Linear-blend skinning: x_i' = sum_j W(i,j) G_j x_i.
// V  #V by 3 rest positions, W  #V by #joints.
Eigen::MatrixX3d linear_blend_skinning(const Eigen::MatrixX3d& V, const Eigen::MatrixXd& W,
                                       const std::vector<Eigen::Matrix4d>& transforms);

// Quad-dominant version of a triangle mesh with the same vertices: adjacent
// triangle pairs are merged into convex quads, greedily (best first: a
// quad's score is the largest deviation of its corner angles from 90 degrees),
// then improved by short augmenting paths of the matching. Pairs folded by
// more than 50 degrees across the shared edge, or scoring above
// max_score_deg, stay triangles. Face order follows the input triangles.
SurfaceMesh pair_triangles_into_quads(const SurfaceMesh& tri, double max_score_deg = 60.0);

// Removes the faces whose centroid lies within `radius` of `centre`, then the
// vertices no longer used. kept_vertices receives, for each output vertex, its
// index in the input (so per-vertex data can follow). The caller checks that
// the result has one boundary loop (the generator does).
SurfaceMesh cut_opening(const SurfaceMesh& mesh, const Eigen::Vector3d& centre, double radius,
                        std::vector<int>* kept_vertices = nullptr);

// The whole bundled set, in the order of example_file_names().
struct ExampleSet {
  SurfaceMesh quadruped_rest, quadruped_gallop;
  SurfaceMesh longneck_rest, longneck_gallop_reference;
  SurfaceMesh longneck_quad_rest, longneck_quad_gallop_reference;
  SurfaceMesh longneck_open_rest, longneck_open_gallop_reference;
  std::vector<const SurfaceMesh*> all() const;
};
ExampleSet generate_examples(unsigned seed = 0);
std::vector<std::string> example_file_names();  // "quadruped-rest.obj", ...

// OBJ text of a mesh, positions with %.9g (small files, plenty for examples).
void write_obj(const std::filesystem::path& path, const SurfaceMesh& mesh,
               const std::string& comment);
// Writes every file of the set into dir (created if needed).
void write_examples(const std::filesystem::path& dir, const ExampleSet& set);

}  // namespace cagex::examples
