// Cages (paper Sec. 3.2): every kind is a closed, outward, self-intersection
// free triangle cage with the expected size that encloses every model point.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>

#include "cagex/cage_builder.h"
#include "cagex/error.h"
#include "cagex/mesh.h"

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
