// The two example creatures (skeletons, shaped parts), the galloping pose and
// the implicit body field (smooth union of the parts' distance fields).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "cagex/mesh/error.h"
#include "cagex/examples.h"
#include "internal.h"

namespace cagex::examples {

int Skeleton::find(const std::string& name) const {
  for (std::size_t j = 0; j < joints.size(); ++j)
    if (joints[j].name == name) return static_cast<int>(j);
  return -1;
}

namespace {

// Builds a spec by joint names, so the two creatures read like a table.
class SpecBuilder {
 public:
  SpecBuilder(const std::string& name, unsigned seed) : rng_(seed), perturb_(seed != 0) {
    spec_.name = name;
  }

  // Rest position perturbed by a few percent when seed != 0 (the raw
  // mt19937 output is specified by the standard, the distributions are not).
  void joint(const std::string& name, const std::string& parent, double x, double y, double z) {
    Joint j;
    j.name = name;
    j.parent = parent.empty() ? -1 : index(parent);
    j.rest = Eigen::Vector3d(x, y, z) * jitter();
    spec_.skeleton.joints.push_back(j);
  }

  // Left/right pair: z on the left (+z) side, mirrored for the right.
  void joint_pair(const std::string& stem, const std::string& parent_stem, bool parent_is_pair,
                  double x, double y, double z) {
    const double s = jitter();
    for (int side = 0; side < 2; ++side) {
      const std::string suffix = side == 0 ? "_l" : "_r";
      Joint j;
      j.name = stem + suffix;
      j.parent = index(parent_is_pair ? parent_stem + suffix : parent_stem);
      j.rest = Eigen::Vector3d(x, y, side == 0 ? z : -z) * s;
      spec_.skeleton.joints.push_back(j);
    }
  }

  Part& cone(const std::string& a, const std::string& b, double ra, double rb, double blend,
             const std::string& bound = "") {
    Part p;
    p.kind = Part::RoundCone;
    p.a = index(a);
    p.b = index(b);
    p.ra = ra;
    p.rb = rb;
    p.blend = blend;
    p.bound = index(bound.empty() ? a : bound);
    spec_.parts.push_back(p);
    return spec_.parts.back();
  }
  void cone_pair(const std::string& a, const std::string& b, double ra, double rb, double blend) {
    cone(a + "_l", b + "_l", ra, rb, blend);
    cone(a + "_r", b + "_r", ra, rb, blend);
  }

  Part& ellipsoid(const std::string& a, const std::string& b, double end_pad, double up,
                  double side, double blend, const std::string& bound = "") {
    Part p;
    p.kind = Part::Ellipsoid;
    p.a = index(a);
    p.b = index(b);
    p.ra = end_pad;
    p.rb = up;
    p.rc = side;
    p.blend = blend;
    p.bound = index(bound.empty() ? a : bound);
    spec_.parts.push_back(p);
    return spec_.parts.back();
  }

  CreatureSpec& spec() { return spec_; }

 private:
  int index(const std::string& name) const {
    const int j = spec_.skeleton.find(name);
    if (j < 0) throw Error(ErrorKind::InvalidArgument, spec_.name + ": unknown joint '" + name + "'");
    return j;
  }
  double jitter() {
    if (!perturb_) return 1.0;
    const double u = static_cast<double>(rng_()) / 4294967295.0;  // [0, 1]
    return 1.0 + 0.04 * (u - 0.5);
  }

  CreatureSpec spec_;
  std::mt19937 rng_;
  bool perturb_;
};

// Shared joint names (both creatures use them, so one pose drives both):
//   root, chest, pelvis, neck, head, muzzle, ear_{l,r}, tail, tail_mid, tail_tip,
//   front legs: shoulder, elbow, fetlock, hoof_front; hind legs: hip, stifle, hock, hoof_hind.
void add_legs(SpecBuilder& s, double fx, double hx, double top, double z, double front_len,
              double hind_len) {
  // Front leg: shoulder -> elbow -> fetlock -> hoof, nearly straight down.
  s.joint_pair("shoulder", "chest", false, fx, top, z);
  s.joint_pair("elbow", "shoulder", true, fx - 0.02, top - 0.40 * front_len, z);
  s.joint_pair("fetlock", "elbow", true, fx + 0.01, top - 0.85 * front_len, z);
  s.joint_pair("hoof_front", "fetlock", true, fx + 0.04, top - front_len, z);
  // Hind leg: hip -> stifle (forward) -> hock (back) -> hoof.
  s.joint_pair("hip", "pelvis", false, hx, top + 0.02, z);
  s.joint_pair("stifle", "hip", true, hx + 0.10, top - 0.33 * hind_len, z);
  s.joint_pair("hock", "stifle", true, hx - 0.10, top - 0.62 * hind_len, z);
  s.joint_pair("hoof_hind", "hock", true, hx - 0.05, top - hind_len, z * 0.95);
}

}  // namespace

CreatureSpec quadruped_spec(unsigned seed) {
  // A horse-like quadruped, about 2.3 long and 2.1 high (x forward, y up).
  SpecBuilder s("quadruped", seed);
  s.joint("root", "", 0.0, 1.20, 0.0);
  s.joint("chest", "root", 0.45, 1.20, 0.0);
  s.joint("pelvis", "root", -0.45, 1.22, 0.0);
  s.joint("neck", "chest", 0.58, 1.38, 0.0);
  s.joint("head", "neck", 0.98, 1.90, 0.0);
  s.joint("muzzle", "head", 1.30, 1.50, 0.0);
  s.joint_pair("ear", "head", false, 0.93, 2.10, 0.07);
  s.joint("tail", "pelvis", -0.70, 1.36, 0.0);
  s.joint("tail_mid", "tail", -0.88, 1.08, 0.0);
  s.joint("tail_tip", "tail_mid", -0.94, 0.72, 0.0);
  add_legs(s, 0.45, -0.47, 1.05, 0.15, 1.03, 1.05);

  // Body: barrel, chest and rump.
  s.ellipsoid("pelvis", "chest", 0.20, 0.27, 0.22, 0.0, "root");
  s.cone("chest", "chest", 0.23, 0.23, 0.12).offset_a = Eigen::Vector3d(0.03, -0.05, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  s.cone("pelvis", "pelvis", 0.26, 0.26, 0.10).offset_a = Eigen::Vector3d(-0.06, 0.02, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  // Neck, head (cheek + tapering face), ears.
  s.ellipsoid("neck", "head", 0.04, 0.17, 0.11, 0.10);
  s.cone("head", "head", 0.12, 0.12, 0.06).offset_a = Eigen::Vector3d(0.02, -0.04, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  s.cone("head", "muzzle", 0.11, 0.075, 0.05);
  s.cone("ear_l", "ear_l", 0.012, 0.012, 0.03, "head").offset_a = Eigen::Vector3d(0.0, -0.14, -0.01);
  s.spec().parts.back().ra = 0.035;
  s.cone("ear_r", "ear_r", 0.012, 0.012, 0.03, "head").offset_a = Eigen::Vector3d(0.0, -0.14, 0.01);
  s.spec().parts.back().ra = 0.035;
  // Tail.
  s.cone("tail", "tail_mid", 0.06, 0.05, 0.06);
  s.cone("tail_mid", "tail_tip", 0.05, 0.03, 0.03);
  // Legs.
  s.cone_pair("shoulder", "elbow", 0.11, 0.07, 0.07);
  s.cone_pair("elbow", "fetlock", 0.065, 0.042, 0.03);
  s.cone_pair("fetlock", "hoof_front", 0.046, 0.058, 0.02);
  s.cone_pair("hip", "stifle", 0.14, 0.085, 0.08);
  s.cone_pair("stifle", "hock", 0.08, 0.05, 0.04);
  s.cone_pair("hock", "hoof_hind", 0.048, 0.058, 0.02);

  s.spec().grid_spacing = 0.012;
  s.spec().vertex_budget = 3000;
  return s.spec();
}

CreatureSpec longneck_spec(unsigned seed) {
  // A llama/giraffe-like creature: compact body, very long neck, short legs,
  // small head with long ears, short tail.
  SpecBuilder s("longneck", seed);
  s.joint("root", "", 0.0, 0.90, 0.0);
  s.joint("chest", "root", 0.34, 0.92, 0.0);
  s.joint("pelvis", "root", -0.34, 0.90, 0.0);
  s.joint("neck", "chest", 0.46, 1.04, 0.0);
  s.joint("head", "neck", 0.74, 2.02, 0.0);
  s.joint("muzzle", "head", 1.02, 1.92, 0.0);
  s.joint_pair("ear", "head", false, 0.68, 2.26, 0.08);
  s.joint("tail", "pelvis", -0.55, 1.00, 0.0);
  s.joint("tail_mid", "tail", -0.64, 0.88, 0.0);
  s.joint("tail_tip", "tail_mid", -0.68, 0.74, 0.0);
  add_legs(s, 0.34, -0.36, 0.78, 0.13, 0.76, 0.78);

  s.ellipsoid("pelvis", "chest", 0.18, 0.23, 0.19, 0.0, "root");
  s.cone("chest", "chest", 0.21, 0.21, 0.08).offset_a = Eigen::Vector3d(0.04, -0.02, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  s.cone("pelvis", "pelvis", 0.21, 0.21, 0.08).offset_a = Eigen::Vector3d(-0.04, 0.02, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  s.cone("neck", "head", 0.13, 0.075, 0.10);
  s.cone("head", "head", 0.095, 0.095, 0.05).offset_a = Eigen::Vector3d(0.0, -0.01, 0.0);
  s.spec().parts.back().offset_b = s.spec().parts.back().offset_a;
  s.cone("head", "muzzle", 0.085, 0.06, 0.04);
  s.cone("ear_l", "ear_l", 0.01, 0.01, 0.025, "head").offset_a = Eigen::Vector3d(0.01, -0.17, -0.02);
  s.spec().parts.back().ra = 0.03;
  s.cone("ear_r", "ear_r", 0.01, 0.01, 0.025, "head").offset_a = Eigen::Vector3d(0.01, -0.17, 0.02);
  s.spec().parts.back().ra = 0.03;
  s.cone("tail", "tail_mid", 0.055, 0.045, 0.05);
  s.cone("tail_mid", "tail_tip", 0.045, 0.03, 0.03);
  s.cone_pair("shoulder", "elbow", 0.085, 0.06, 0.06);
  s.cone_pair("elbow", "fetlock", 0.055, 0.04, 0.03);
  s.cone_pair("fetlock", "hoof_front", 0.042, 0.05, 0.02);
  s.cone_pair("hip", "stifle", 0.10, 0.07, 0.06);
  s.cone_pair("stifle", "hock", 0.065, 0.045, 0.04);
  s.cone_pair("hock", "hoof_hind", 0.043, 0.05, 0.02);

  s.spec().grid_spacing = 0.0105;
  s.spec().vertex_budget = 2400;
  return s.spec();
}

Pose gallop_pose() {
  // Rotations about the lateral axis z (positive swings a downward limb forward).
  // Left fore reaching forward, right fore folded under, left hind pushing back,
  // right hind coming forward; neck stretched forward, head up, tail raised.
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  Pose p;
  p["shoulder_l"] = {z, 0.55};
  p["elbow_l"] = {z, 0.10};
  p["fetlock_l"] = {z, 0.25};
  p["shoulder_r"] = {z, 0.25};
  p["elbow_r"] = {z, -1.05};
  p["fetlock_r"] = {z, -0.35};
  p["hip_l"] = {z, -0.50};
  p["stifle_l"] = {z, 0.15};
  p["hock_l"] = {z, -0.20};
  p["hip_r"] = {z, 0.45};
  p["stifle_r"] = {z, -0.35};
  p["hock_r"] = {z, 0.40};
  p["neck"] = {z, -0.30};
  p["head"] = {z, 0.25};
  p["tail"] = {z, -0.60};
  p["tail_mid"] = {z, -0.25};
  p["root"] = {z, 0.04};
  return p;
}

namespace {

// Inigo Quilez's exact round-cone distance (two spheres and their hull).
double round_cone(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  double r1, double r2) {
  const Eigen::Vector3d ba = b - a;
  const double l2 = ba.squaredNorm();
  if (l2 < 1e-18) return (p - a).norm() - std::max(r1, r2);
  const double rr = r1 - r2;
  const double a2 = l2 - rr * rr;
  const double il2 = 1.0 / l2;
  const Eigen::Vector3d pa = p - a;
  const double y = pa.dot(ba);
  const double z = y - l2;
  const double x2 = (pa * l2 - ba * y).squaredNorm();
  const double y2 = y * y * l2;
  const double z2 = z * z * l2;
  const double k = (rr > 0 ? 1.0 : (rr < 0 ? -1.0 : 0.0)) * rr * rr * x2;
  if ((z > 0 ? 1.0 : (z < 0 ? -1.0 : 0.0)) * a2 * z2 > k) return std::sqrt(x2 + z2) * il2 - r2;
  if ((y > 0 ? 1.0 : (y < 0 ? -1.0 : 0.0)) * a2 * y2 < k) return std::sqrt(x2 + y2) * il2 - r1;
  return (std::sqrt(x2 * a2 * il2) + y * rr) * il2 - r1;
}

// Quilez's ellipsoid bound k0 (k0 - 1) / k1 in the ellipsoid's frame.
double ellipsoid(const Eigen::Vector3d& q, const Eigen::Vector3d& r) {
  const double k0 = q.cwiseQuotient(r).norm();
  const double k1 = q.cwiseQuotient(r.cwiseProduct(r)).norm();
  if (k1 < 1e-18) return -r.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

// Polynomial smooth minimum (Quilez): equals min(a, b) when |a - b| >= k.
double smooth_min(double a, double b, double k) {
  if (k <= 0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

double part_distance(const CreatureSpec& spec, const Part& part, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = spec.skeleton.joints[part.a].rest + part.offset_a;
  const Eigen::Vector3d b = spec.skeleton.joints[part.b].rest + part.offset_b;
  if (part.kind == Part::RoundCone) return round_cone(p, a, b, part.ra, part.rb);
  const Eigen::Vector3d c = 0.5 * (a + b);
  Eigen::Vector3d e1 = b - a;
  const double half = 0.5 * e1.norm();
  e1 = half > 0 ? Eigen::Vector3d(e1 / (2 * half)) : Eigen::Vector3d::UnitX();
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY() - e1 * e1.y();
  if (e2.norm() < 1e-9) e2 = Eigen::Vector3d::UnitX() - e1 * e1.x();
  e2.normalize();
  const Eigen::Vector3d e3 = e1.cross(e2);
  const Eigen::Vector3d d = p - c;
  return ellipsoid(Eigen::Vector3d(d.dot(e1), d.dot(e2), d.dot(e3)),
                   Eigen::Vector3d(half + part.ra, part.rb, part.rc));
}

double body_field(const CreatureSpec& spec, const Eigen::Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Part& part : spec.parts) {
    const double dp = part_distance(spec, part, p);
    d = std::isinf(d) ? dp : smooth_min(d, dp, part.blend);
  }
  return d;
}

}  // namespace cagex::examples
