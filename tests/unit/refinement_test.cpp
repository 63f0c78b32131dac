// Shape-preserving refinement (ARAP towards T0 with a pull to T1, fold
// repair, area repair): monotone energy, rigid motions of T0 are fixed
// points, polygon meshes, scale invariance, a constructed fold repaired, a
// pinched patch thickened, bad inputs.
#include "cagex/shape/refinement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstring>
#include <random>

#include "cagex/mesh/error.h"
#include "cagex/quality/distortion.h"
#include "cagex/quality/folds.h"
#include "detail_test_meshes.h"

namespace cagex {
namespace {

void expect_monotone(const std::vector<double>& energy) {
  ASSERT_GE(energy.size(), 2u);
  for (std::size_t i = 1; i < energy.size(); ++i) EXPECT_LE(energy[i], energy[i - 1]) << "iteration " << i;
}

// A bent tube, squashed across (the cage's flattened limb) with noise: T1.
Eigen::MatrixX3d squashed_bend(const SurfaceMesh& tube, double angle, unsigned seed = 5) {
  Eigen::MatrixX3d X = test::bend_along_x(tube.V, 4.0, angle);
  X.col(2) *= 0.4;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  for (int v = 0; v < X.rows(); ++v)
    for (int c = 0; c < 3; ++c) X(v, c) += u(rng);
  return X;
}

// Sum over mesh edges of (|x_i - x_j| - |p_i - p_j|)^2: how far from locally rigid.
double edge_length_misfit(const SurfaceMesh& mesh, const Eigen::MatrixX3d& X) {
  const Eigen::MatrixX2i E = mesh_edges(mesh);
  double s = 0;
  for (int e = 0; e < E.rows(); ++e) {
    const double d = (X.row(E(e, 0)) - X.row(E(e, 1))).norm() - (mesh.V.row(E(e, 0)) - mesh.V.row(E(e, 1))).norm();
    s += d * d;
  }
  return s;
}

TEST(Refinement, EnergyDecreasesMonotonicallyAndMatchesTheStatedEnergy) {
  const SurfaceMesh tube = test::triangulated(test::quad_tube(24, 12));
  const Eigen::MatrixX3d T1 = squashed_bend(tube, 1.2);
  RefineOptions o;
  o.max_iterations = 60;
  o.relative_tolerance = 0;
  const RefineResult r = refine_shape(tube, T1, o);
  expect_monotone(r.energy);
  EXPECT_EQ(r.iterations, 60);
  EXPECT_LT(r.energy.back(), 0.5 * r.energy.front());
  // The reported energies are those of the stated energy.
  EXPECT_NEAR(r.energy.front(), refinement_energy(tube, T1, T1, o.weight), 1e-9 * r.energy.front());
  EXPECT_NEAR(r.energy.back(), refinement_energy(tube, r.X, T1, o.weight), 1e-9 * r.energy.front());
  // The cross-sections get their shape back: edge lengths closer to T0's.
  EXPECT_LT(edge_length_misfit(tube, r.X), 0.25 * edge_length_misfit(tube, T1));
}

TEST(Refinement, RigidMotionOfT0IsAFixedPoint) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(3.0, -1.0, 0.25);
  for (const SurfaceMesh& mesh : {test::icosphere(2), test::quad_torus(12, 6), test::open_disc(3)}) {
    const Eigen::MatrixX3d T1 = (mesh.V * R.transpose()).rowwise() + t;
    const RefineResult r = refine_shape(mesh, T1);
    EXPECT_LT((r.X - T1).lpNorm<Eigen::Infinity>(), 1e-9) << mesh.num_vertices() << " vertices";
    EXPECT_LT(r.energy.front(), 1e-12);
    EXPECT_EQ(r.inverted_after, 0);
    EXPECT_TRUE(r.repair_note.empty());
  }
}

TEST(Refinement, PolygonMeshesUseThePolygonLaplacian) {
  // Quads and a mix of quads and triangles: the energy falls, monotonically,
  // and the quad result is close to that of its triangulation (the same
  // surface, another discretisation).
  const SurfaceMesh quads = test::quad_tube(24, 12);
  const Eigen::MatrixX3d T1 = squashed_bend(quads, 1.2);
  RefineOptions o;
  o.max_iterations = 40;
  o.relative_tolerance = 0;
  const RefineResult rq = refine_shape(quads, T1, o);
  expect_monotone(rq.energy);
  EXPECT_LT(edge_length_misfit(quads, rq.X), 0.25 * edge_length_misfit(quads, T1));
  const RefineResult rt = refine_shape(test::triangulated(quads), T1, o);
  const double diag = (T1.colwise().maxCoeff() - T1.colwise().minCoeff()).norm();
  EXPECT_LT((rq.X - rt.X).rowwise().norm().maxCoeff(), 0.05 * diag);
  EXPECT_GT((rq.X - T1).rowwise().norm().maxCoeff(), 0.01 * diag);  // it did move
}

TEST(Refinement, ScaleInvariant) {
  const SurfaceMesh tube = test::quad_tube(16, 10);
  const Eigen::MatrixX3d T1 = squashed_bend(tube, 0.8);
  RefineOptions o;
  o.max_iterations = 15;
  o.relative_tolerance = 0;
  const RefineResult a = refine_shape(tube, T1, o);
  for (double s : {1e-6, 1e6}) {
    SurfaceMesh scaled = tube;
    scaled.V *= s;
    const RefineResult b = refine_shape(scaled, s * T1, o);
    EXPECT_LT((b.X / s - a.X).lpNorm<Eigen::Infinity>(), 1e-7) << "scale " << s;
    EXPECT_EQ(b.iterations, a.iterations);
  }
}

TEST(Refinement, FoldRepairRemovesAConstructedFold) {
  // A vertex of a sphere slid along the surface across its ring (past a
  // neighbour) turns the faces of its fan over; with no ARAP steps the
  // repair alone must undo it.
  const SurfaceMesh sphere = test::icosphere(3);
  const int pushed = 17;
  int n = -1;
  for (int f = 0; f < sphere.num_faces() && n < 0; ++f)
    for (int k = 0; k < 3; ++k)
      if (sphere.face(f)[k] == pushed) n = sphere.face(f)[(k + 1) % 3];
  Eigen::MatrixX3d T1 = sphere.V;
  T1.row(pushed) = (sphere.V.row(pushed) + 2.0 * (sphere.V.row(n) - sphere.V.row(pushed))).normalized();
  ASSERT_GT(inverted_faces(sphere, T1).size(), 0u);
  RefineOptions o;
  o.max_iterations = 0;
  const RefineResult r = refine_shape(sphere, T1, o);
  EXPECT_GT(r.inverted_before, 0);
  EXPECT_EQ(r.inverted_after_arap, r.inverted_before);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_GE(r.repaired_regions, 1);
  EXPECT_TRUE(r.repair_note.empty());
  EXPECT_TRUE(inverted_faces(sphere, r.X).empty());
  // Only the neighbourhood moved.
  int moved = 0;
  for (int v = 0; v < sphere.num_vertices(); ++v) moved += (r.X.row(v) - T1.row(v)).norm() > 1e-12;
  EXPECT_GT(moved, 0);
  EXPECT_LT(moved, sphere.num_vertices() / 4);
  // Off, the fold stays and the stage says why (with the area repair off
  // too: its faces are also out of the area band, and that repair removes
  // the fold as well).
  o.repair_folds = false;
  o.area_band = 0;
  const RefineResult off = refine_shape(sphere, T1, o);
  EXPECT_EQ(off.inverted_after, off.inverted_before);
  EXPECT_NE(off.repair_note.find("off"), std::string::npos);
}

SurfaceMesh with_positions(const SurfaceMesh& mesh, const Eigen::MatrixX3d& V) {
  SurfaceMesh out = mesh;
  out.V = V;
  return out;
}

TEST(Refinement, AreaRepairThickensAPinchedPatch) {
  // The ring of one sphere vertex pulled towards it: its fan shrinks to a
  // tenth of its area (log2 -3.3) and the faces beyond stretch, as a cage
  // flattens a limb. With no ARAP steps the area repair alone must bring
  // them back within +-0.5 without folding a face, moving only their
  // neighbourhood; off, they stay.
  // Two such patches far apart: two clusters of one pass.
  const SurfaceMesh sphere = test::icosphere(3);
  Eigen::MatrixX3d T1 = sphere.V;
  int far = 0;
  for (int v = 0; v < sphere.num_vertices(); ++v)
    if ((sphere.V.row(v) - sphere.V.row(17)).norm() > (sphere.V.row(far) - sphere.V.row(17)).norm()) far = v;
  for (const int centre : {17, far})
    for (int f = 0; f < sphere.num_faces(); ++f)
      for (int k = 0; k < 3; ++k)
        if (sphere.face(f)[k] == centre)
          for (int u : sphere.face(f))
            if (u != centre) T1.row(u) = sphere.V.row(centre) + 0.3 * (sphere.V.row(u) - sphere.V.row(centre));
  const Eigen::VectorXd before = face_area_log2_ratio(sphere, with_positions(sphere, T1));
  const int outside_before = static_cast<int>((before.array().abs() > 0.5).count());
  ASSERT_GE(outside_before, 12);
  ASSERT_LT(before.minCoeff(), -3.0);
  ASSERT_TRUE(inverted_faces(sphere, T1).empty());
  RefineOptions o;
  o.max_iterations = 0;
  const RefineResult r = refine_shape(sphere, T1, o);
  EXPECT_EQ(r.outside_band_before, outside_before);
  EXPECT_EQ(r.outside_band_after, 0);
  EXPECT_GE(r.area_repaired_regions, 2);
  const Eigen::VectorXd after = face_area_log2_ratio(sphere, with_positions(sphere, r.X));
  EXPECT_LE(after.cwiseAbs().maxCoeff(), 0.5);
  EXPECT_EQ(r.inverted_after, 0);
  EXPECT_TRUE(inverted_faces(sphere, r.X).empty());
  int moved = 0;
  for (int v = 0; v < sphere.num_vertices(); ++v) moved += (r.X.row(v) - T1.row(v)).norm() > 1e-12;
  EXPECT_GT(moved, 0);
  EXPECT_LT(moved, sphere.num_vertices() / 4);
  // Off: nothing moves, nothing is counted.
  o.area_band = 0;
  const RefineResult off = refine_shape(sphere, T1, o);
  EXPECT_TRUE(off.X.isApprox(T1, 0)) << (off.X - T1).norm();
  EXPECT_EQ(off.outside_band_before, 0);
  EXPECT_EQ(off.area_repaired_regions, 0);
  // T0 itself has nothing out of the band.
  EXPECT_EQ(refine_shape(sphere, sphere.V, o = {}).outside_band_before, 0);
}

TEST(Refinement, SeveralComponentsAndOpenBoundaries) {
  const SurfaceMesh mesh = test::disjoint_union(test::open_disc(4), test::icosphere(2), Eigen::RowVector3d(3, 0, 0));
  Eigen::MatrixX3d T1 = mesh.V;
  T1.col(1) *= 1.3;
  const RefineResult r = refine_shape(mesh, T1);
  expect_monotone(r.energy);
  EXPECT_TRUE(r.X.allFinite());
  EXPECT_EQ(r.inverted_after, 0);
}

bool same_bits(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

void expect_same_result(const RefineResult& a, const RefineResult& b) {
  EXPECT_TRUE(same_bits(a.X, b.X));
  EXPECT_EQ(a.energy, b.energy);  // every double equal
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.inverted_before, b.inverted_before);
  EXPECT_EQ(a.inverted_after_arap, b.inverted_after_arap);
  EXPECT_EQ(a.inverted_after, b.inverted_after);
  EXPECT_EQ(a.repaired_regions, b.repaired_regions);
  EXPECT_EQ(a.repair_note, b.repair_note);
  EXPECT_EQ(a.outside_band_before, b.outside_band_before);
  EXPECT_EQ(a.outside_band_after, b.outside_band_after);
  EXPECT_EQ(a.area_repaired_regions, b.area_repaired_regions);
}

TEST(Refinement, TheRefinerMadeOnceIsRefineShapeToTheBit) {
  // One refiner, several T1s in turn (a sequence's frames, one of them
  // folded so the repair runs): each result is refine_shape's of that T1.
  const SurfaceMesh sphere = test::icosphere(3);
  int n = -1;  // a neighbour of vertex 17: sliding 17 past it folds its fan
  for (int f = 0; f < sphere.num_faces() && n < 0; ++f)
    for (int k = 0; k < 3; ++k)
      if (sphere.face(f)[k] == 17) n = sphere.face(f)[(k + 1) % 3];
  Eigen::MatrixX3d folded = sphere.V;
  folded.row(17) = (sphere.V.row(17) + 2.0 * (sphere.V.row(n) - sphere.V.row(17))).normalized();
  ASSERT_GT(inverted_faces(sphere, folded).size(), 0u);
  Eigen::MatrixX3d squashed = sphere.V;
  squashed.col(2) *= 0.5;
  for (int steps : {20, 0}) {  // no steps: the fold reaches the repair
    SCOPED_TRACE(steps);
    RefineOptions o;
    o.max_iterations = steps;
    const ShapeRefiner refiner(sphere, o);
    for (const Eigen::MatrixX3d* T1 : {&squashed, &folded, &squashed}) {
      const RefineResult a = refiner.refine(*T1);
      const RefineResult b = refine_shape(sphere, *T1, o);
      expect_same_result(a, b);
      EXPECT_FALSE(a.warm_started);
      EXPECT_EQ(a.seconds_factorize, refiner.refine(*T1).seconds_factorize);  // the constructor's, every time
    }
    if (steps == 0) {
      EXPECT_GT(refiner.refine(folded).repaired_regions, 0);  // the repair ran
    }
  }
  // The tube with the default options (the stopping rule decides the steps).
  const SurfaceMesh tube = test::triangulated(test::quad_tube(24, 12));
  const ShapeRefiner tubes(tube);
  for (double angle : {0.6, 1.2}) expect_same_result(tubes.refine(squashed_bend(tube, angle)),
                                                     refine_shape(tube, squashed_bend(tube, angle)));
}

TEST(Refinement, AWarmStartIsTakenOnlyWhenItsEnergyIsLower) {
  const SurfaceMesh tube = test::triangulated(test::quad_tube(24, 12));
  const Eigen::MatrixX3d T1 = squashed_bend(tube, 1.2);
  const ShapeRefiner refiner(tube);
  const RefineResult cold = refiner.refine(T1);
  // Its own answer: taken, and the energy ends no higher than the cold run's.
  const RefineResult warm = refiner.refine(T1, cold.X);
  EXPECT_TRUE(warm.warm_started);
  EXPECT_EQ(warm.energy.front(), cold.energy.front());  // energy[0] is x1's either way
  EXPECT_LE(warm.energy.back(), cold.energy.back());
  EXPECT_LE(warm.iterations, cold.iterations);
  // A worse start (far off): ignored, the result is the cold run's to the bit.
  const Eigen::MatrixX3d far = T1 * 3.0;
  const RefineResult ignored = refiner.refine(T1, far);
  EXPECT_FALSE(ignored.warm_started);
  expect_same_result(ignored, cold);
  EXPECT_THROW(refiner.refine(T1, Eigen::MatrixX3d::Zero(3, 3)), Error);
  EXPECT_THROW(refiner.refine(Eigen::MatrixX3d::Zero(3, 3)), Error);
}

TEST(Refinement, BadInputs) {
  const SurfaceMesh mesh = test::icosphere(1);
  EXPECT_THROW(refine_shape(mesh, Eigen::MatrixX3d::Zero(3, 3)), Error);
  RefineOptions o;
  o.weight = 0;
  EXPECT_THROW(refine_shape(mesh, mesh.V, o), Error);
  o.weight = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(refine_shape(mesh, mesh.V, o), Error);
  o = RefineOptions{};
  o.max_iterations = -1;
  EXPECT_THROW(refine_shape(mesh, mesh.V, o), Error);
  EXPECT_THROW(ShapeRefiner(mesh, o), Error);
  try {
    refine_shape(mesh, Eigen::MatrixX3d::Zero(3, 3));
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("3 vertices"), std::string::npos);
  }
}

}  // namespace
}  // namespace cagex
