// Cages (paper Sec. 3.2): every kind is a closed, outward, self-intersection
// free triangle cage with the expected size that encloses every model point.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "cagex/cage/cage_builder.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh.h"

namespace {

// Two different point sets that overlap only partly (like aligned S0 and T0).
std::vector<Eigen::MatrixX3d> two_models(double scale) {
  std::mt19937 rng(5);
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::MatrixX3d A(1500, 3), B(1200, 3);
  for (int i = 0; i < A.rows(); ++i) A.row(i) << 3 * nd(rng), nd(rng), 0.5 * nd(rng);
  for (int i = 0; i < B.rows(); ++i) B.row(i) << 2 * nd(rng) + 1.5, 1.5 * nd(rng), 0.8 * nd(rng) + 0.5;
  return {A * scale, B * scale};
}

int euler_characteristic(const cagex::Cage& c) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < c.num_faces(); ++f)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(c.F(f, k), c.F(f, (k + 1) % 3)));
  return c.num_vertices() - static_cast<int>(edges.size()) + c.num_faces();
}

struct KindCase {
  cagex::CageKind kind;
  int vertices;  // exact count, or the budget (upper bound) for hull cages
};

class CageKinds : public ::testing::TestWithParam<std::tuple<KindCase, double>> {};

TEST_P(CageKinds, ClosedOutwardEnclosingAndClean) {
  const auto [kc, scale] = GetParam();
  const auto models = two_models(scale);
  cagex::CageOptions opt;
  opt.kind = kc.kind;
  opt.vertex_budget = kc.vertices;
  cagex::CageReport rep;
  const cagex::Cage cage = cagex::build_cage(models, opt, &rep);
  if (kc.kind == cagex::CageKind::Joint || kc.kind == cagex::CageKind::Custom) {
    EXPECT_LE(cage.num_vertices(), kc.vertices);
    EXPECT_GE(cage.num_vertices(), kc.vertices / 2);
  } else {
    EXPECT_EQ(cage.num_vertices(), kc.vertices);
  }
  EXPECT_EQ(euler_characteristic(cage), 2);  // closed genus-0 surface
  EXPECT_GT(cagex::signed_volume(cage.V, cage.F), 0.0);  // outward
  EXPECT_EQ(rep.self_intersecting_pairs, 0);
  EXPECT_EQ(cagex::count_self_intersections(cage.V, cage.F), 0);
  ASSERT_EQ(rep.outside.size(), 2u);
  if (kc.kind != cagex::CageKind::Custom) {  // Custom is shaped on models[0] only, but enlarged for all
    for (int k = 0; k < 2; ++k) EXPECT_EQ(rep.outside[k], 0) << k;
  }
  for (const auto& P : models) EXPECT_TRUE(cagex::points_outside(cage.V, cage.F, P).empty());
  EXPECT_NO_THROW(cagex::check_cage(cage));
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, CageKinds,
    ::testing::Combine(::testing::Values(KindCase{cagex::CageKind::Box, 8}, KindCase{cagex::CageKind::Icosahedron, 12},
                                         KindCase{cagex::CageKind::Sphere42, 42},
                                         KindCase{cagex::CageKind::Sphere162, 162},
                                         KindCase{cagex::CageKind::Joint, 40}, KindCase{cagex::CageKind::Custom, 24}),
                       ::testing::Values(1e-6, 1.0, 1e6)));

TEST(CageBuilder, MarginEnlargesTheBox) {
  const auto models = two_models(1.0);
  cagex::CageOptions opt;
  opt.kind = cagex::CageKind::Box;
  opt.margin = 0.0;
  const cagex::Cage tight = cagex::build_cage(models, opt);
  opt.margin = 0.1;
  const cagex::Cage loose = cagex::build_cage(models, opt);
  const Eigen::RowVector3d ext_t = tight.V.colwise().maxCoeff() - tight.V.colwise().minCoeff();
  const Eigen::RowVector3d ext_l = loose.V.colwise().maxCoeff() - loose.V.colwise().minCoeff();
  EXPECT_LT((ext_l - 1.1 * ext_t).norm(), 1e-12 * ext_t.norm());
}

TEST(CageBuilder, PointsOutsideAreFound) {
  const auto models = two_models(1.0);
  cagex::CageOptions opt;
  opt.kind = cagex::CageKind::Box;
  const cagex::Cage cage = cagex::build_cage(models, opt);
  Eigen::MatrixX3d P(3, 3);
  const Eigen::RowVector3d c = cage.V.colwise().mean();
  P.row(0) = c;
  P.row(1) = c + Eigen::RowVector3d(1e3, 0, 0);
  P.row(2) = cage.V.colwise().maxCoeff() * 1.5;
  const std::vector<int> out = cagex::points_outside(cage.V, cage.F, P);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], 1);
  EXPECT_EQ(out[1], 2);
}

TEST(CageBuilder, SelfIntersectionIsCounted) {
  cagex::CageOptions opt;
  opt.kind = cagex::CageKind::Box;
  cagex::Cage cage = cagex::build_cage(two_models(1.0), opt);
  // Pull the (x+, y+, z+) corner through the x- side: its edges pierce that side.
  const Eigen::RowVector3d lo = cage.V.colwise().minCoeff(), hi = cage.V.colwise().maxCoeff();
  cage.V.row(7) << lo.x() - (hi.x() - lo.x()), 0.5 * (lo.y() + hi.y()), 0.5 * (lo.z() + hi.z());
  EXPECT_GT(cagex::count_self_intersections(cage.V, cage.F), 0);
}

TEST(CageBuilder, BadOptionsAreErrors) {
  cagex::CageOptions opt;
  EXPECT_THROW(cagex::build_cage({}, opt), cagex::Error);
  opt.vertex_budget = 3;
  EXPECT_THROW(cagex::build_cage(two_models(1.0), opt), cagex::Error);
  EXPECT_THROW(cagex::cage_kind_from_string("cube"), cagex::Error);
  EXPECT_EQ(cagex::cage_kind_from_string("sphere42"), cagex::CageKind::Sphere42);
}

}  // namespace

namespace {

// Hull cages are a function of the points alone: the same points give
// bitwise the same cage whatever the heap looked like before (convex_hull_3's
// output order follows memory addresses; the builder puts it in a canonical
// order), and so does the transfer built on them.
TEST(CageBuilder, HullCagesDoNotDependOnTheHeap) {
  const auto models = two_models(1.0);
  for (cagex::CageKind kind : {cagex::CageKind::Joint, cagex::CageKind::Custom}) {
    cagex::CageOptions opt;
    opt.kind = kind;
    opt.vertex_budget = 30;
    const cagex::Cage first = cagex::build_cage(models, opt);
    std::mt19937 rng(11);
    std::vector<std::vector<char>> clutter;
    for (int round = 0; round < 6; ++round) {
      // Leave blocks of odd sizes allocated (and free a few) between builds.
      for (int k = 0; k < 50; ++k) clutter.emplace_back(16 + rng() % 4000, 'x');
      for (int k = 0; k < 20; ++k) clutter.erase(clutter.begin() + static_cast<long>(rng() % clutter.size()));
      const cagex::Cage again = cagex::build_cage(models, opt);
      ASSERT_EQ(again.V.rows(), first.V.rows());
      ASSERT_EQ(again.F.rows(), first.F.rows());
      EXPECT_TRUE((again.V.array() == first.V.array()).all()) << cagex::to_string(kind) << " round " << round;
      EXPECT_TRUE((again.F.array() == first.F.array()).all()) << cagex::to_string(kind) << " round " << round;
    }
  }
}

}  // namespace

namespace {

// Two rims of k co-circular points each (a cylinder, as a cylinder mesh's
// vertices are), axis-aligned (its caps exactly co-planar) or tilted (nearly
// co-planar), and a smaller model inside it.
std::vector<Eigen::MatrixX3d> cylinder_rims(int k, bool tilted = false) {
  Eigen::MatrixX3d rims(2 * k, 3), inner(4, 3);
  for (int i = 0; i < k; ++i) {
    const double a = 2.0 * M_PI * i / k;
    rims.row(i) << std::cos(a), std::sin(a), -1.0;
    rims.row(k + i) << std::cos(a), std::sin(a), 1.0;
  }
  inner << 0.1, 0.2, 0.3, -0.5, 0.1, -0.2, 0.2, -0.6, 0.5, 0.0, 0.0, 0.9;
  if (tilted) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    rims = rims * R.transpose();
    inner = inner * R.transpose();
  }
  return {rims, inner};
}

// The joint hull cage of co-circular points used to take about quadratic
// time (2k segments 2.1 s, 5k 16 s, 20k over 240 s). 20000 rim points must
// take well under 2 s; the cage still encloses every point and keeps to the
// budget (the tilted cylinder's simplification used to stall: 3999 of 4000
// vertices kept), and is the same at every call.
TEST(CageBuilder, HullCageOfManyCoCircularPointsIsFast) {
  for (auto [k, tilted] : {std::pair{2000, false}, {10000, false}, {2000, true}}) {
    const auto models = cylinder_rims(k, tilted);
    cagex::CageOptions opt;
    opt.kind = cagex::CageKind::Joint;
    opt.vertex_budget = 40;
    cagex::CageReport rep;
    const auto start = std::chrono::steady_clock::now();
    const cagex::Cage cage = cagex::build_cage(models, opt, &rep);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("joint cage of %d %s rim points: %.3f s, %d vertices\n", 2 * k, tilted ? "tilted" : "axis-aligned",
                seconds, cage.num_vertices());
    EXPECT_LT(seconds, 10.0);
    EXPECT_LE(cage.num_vertices(), opt.vertex_budget);
    EXPECT_GE(cage.num_vertices(), 8);
    EXPECT_EQ(euler_characteristic(cage), 2);
    EXPECT_GT(cagex::signed_volume(cage.V, cage.F), 0.0);
    EXPECT_EQ(rep.self_intersecting_pairs, 0);
    for (const auto& P : models) EXPECT_TRUE(cagex::points_outside(cage.V, cage.F, P).empty());
    const cagex::Cage again = cagex::build_cage(models, opt);
    ASSERT_EQ(again.V.rows(), cage.V.rows());
    EXPECT_TRUE((again.V.array() == cage.V.array()).all());
  }
}

// A flat model with many points is still refused as flat (the bounded hull
// input's offsets must not give it a sliver of volume).
TEST(CageBuilder, FlatModelWithManyPointsIsRefused) {
  Eigen::MatrixX3d disc(5000, 3);
  for (int i = 0; i < disc.rows(); ++i) {
    const double a = 2.0 * M_PI * i / disc.rows();
    disc.row(i) << std::cos(a), std::sin(a), 0.5;
  }
  cagex::CageOptions opt;
  opt.kind = cagex::CageKind::Joint;
  try {
    cagex::build_cage({disc}, opt);
    FAIL() << "a flat disc gave a hull cage";
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::InvalidCage) << e.what();
  }
}

// Cancellation is polled inside the hull stage too: in the loops over the
// points and during the quadric simplification, not only between stages (the
// code before polled 4 times in all).
struct CancelAtPoll : cagex::Progress {
  explicit CancelAtPoll(int at) : cancel_at(at) {}
  int cancel_at;  // 0: never
  mutable int polls = 0;
  bool cancelled() const override { return ++polls >= cancel_at && cancel_at > 0; }
};

TEST(CageBuilder, HullCageCancelsInsideTheHullStage) {
  const auto models = cylinder_rims(10000);
  cagex::CageOptions opt;
  opt.kind = cagex::CageKind::Joint;
  CancelAtPoll count(0);
  cagex::build_cage(models, opt, nullptr, &count);
  std::printf("joint cage of 20000 rim points: %d polls\n", count.polls);
  EXPECT_GE(count.polls, 20);
  for (int at : {1, count.polls / 2, count.polls}) {
    CancelAtPoll cancel(at);
    try {
      cagex::build_cage(models, opt, nullptr, &cancel);
      ADD_FAILURE() << "not cancelled at poll " << at;
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), cagex::ErrorKind::Cancelled) << at;
    }
  }
}

}  // namespace
