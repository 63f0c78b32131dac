// Shape-space interpolation: exact endpoints; a rigid rotation keeps every
// edge length with Arap and Geodesic while Linear shrinks; edge-length
// deviation geodesic <= arap <= linear on bent tubes and the horse; the
// geodesic path energy decreases; rigid blending; bad inputs.
#include "cagex/shape/interpolation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "detail_test_meshes.h"
#include "test_support.h"

namespace cagex {
namespace {

Eigen::MatrixX3d rotated(const Eigen::MatrixX3d& V, double angle, const Eigen::Vector3d& axis,
                         const Eigen::RowVector3d& shift) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return (V * R.transpose()).rowwise() + shift;
}

InterpolationResult run(const SurfaceMesh& P0, const Eigen::MatrixX3d& P1, InterpolationMethod m, int frames,
                        bool blend_rigid = false) {
  InterpolationOptions o;
  o.method = m;
  o.frames = frames;
  o.blend_rigid = blend_rigid;
  return interpolate(P0, P1, o);
}

const InterpolationMethod kMethods[] = {InterpolationMethod::Linear, InterpolationMethod::Arap,
                                        InterpolationMethod::Geodesic};

TEST(Interpolation, EndpointsAreExactAndFrameCountIsNPlusTwo) {
  const SurfaceMesh tube = test::quad_tube(12, 8);
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 1.5);
  for (InterpolationMethod m : kMethods)
    for (int n : {0, 1, 4}) {
      const InterpolationResult r = run(tube, bent, m, n);
      ASSERT_EQ(static_cast<int>(r.frames.size()), n + 2) << to_string(m);
      EXPECT_TRUE(r.frames.front() == tube.V) << to_string(m);
      EXPECT_TRUE(r.frames.back() == bent) << to_string(m);
      for (const auto& f : r.frames) EXPECT_TRUE(f.allFinite());
    }
}

TEST(Interpolation, RigidRotationKeepsEdgeLengthsWithArapAndGeodesic) {
  const Eigen::Vector3d axis(1, 2, 0.5);
  const Eigen::RowVector3d shift(0.3, -0.2, 1.0);
  for (const SurfaceMesh& mesh : {test::icosphere(2), test::quad_torus(16, 8)}) {
    const Eigen::MatrixX3d P1 = rotated(mesh.V, 0.5 * M_PI, axis, shift);
    const InterpolationResult lin = run(mesh, P1, InterpolationMethod::Linear, 5);
    const InterpolationResult arap = run(mesh, P1, InterpolationMethod::Arap, 5);
    const InterpolationResult geo = run(mesh, P1, InterpolationMethod::Geodesic, 5);
    EXPECT_GT(lin.edge_length_deviation_max, 0.2);  // the middle frame shrinks by 1 - cos 45
    EXPECT_LT(arap.edge_length_deviation_max, 1e-9);
    EXPECT_LT(geo.edge_length_deviation_max, 1e-3);
    // Linear blending of the similarity keeps the lengths too.
    const InterpolationResult blended = run(mesh, P1, InterpolationMethod::Linear, 5, true);
    EXPECT_LT(blended.edge_length_deviation_max, 1e-9);
  }
}

// A flat strip in the x-z plane rolled into a cylinder arc about z: an
// isometric pose change. Arap is exact here (every face only rotates); the
// geodesic keeps lengths to the bias of its small L2 term; linear shrinks.
TEST(Interpolation, ArapAndGeodesicKeepLengthsOnARolledStrip) {
  SurfaceMesh strip = test::quad_grid(24, 4);
  strip.V.col(0) *= 4.0 / 24.0;
  strip.V.col(2) = strip.V.col(1) * (1.0 / 4.0);
  strip.V.col(1).setZero();
  for (const SurfaceMesh& mesh : {strip, test::triangulated(strip)}) {
    const Eigen::MatrixX3d rolled = test::bend_along_x(mesh.V, 4.0, 3.0);
    const InterpolationResult lin = run(mesh, rolled, InterpolationMethod::Linear, 3);
    const InterpolationResult arap = run(mesh, rolled, InterpolationMethod::Arap, 3);
    const InterpolationResult geo = run(mesh, rolled, InterpolationMethod::Geodesic, 3);
    EXPECT_LT(arap.edge_length_deviation_max, lin.edge_length_deviation_max);
    EXPECT_LT(arap.edge_length_deviation_mean, lin.edge_length_deviation_mean);
    EXPECT_LT(arap.edge_length_deviation_max, 1e-6);
    EXPECT_LT(geo.edge_length_deviation_mean, 1e-3);
    EXPECT_LT(geo.edge_length_deviation_max, 0.01);
    EXPECT_GT(lin.edge_length_deviation_max, 0.05);
  }
}

// On a non-isometric bend (a tube: the inside shrinks, the outside stretches)
// the geodesic spreads the change of squared lengths evenly; its path energy
// falls monotonically from the Arap start and ends below Arap and Linear.
TEST(Interpolation, GeodesicPathEnergyDecreasesOnABentTube) {
  for (const SurfaceMesh& tube : {test::quad_tube(24, 10), test::triangulated(test::quad_tube(20, 8))}) {
    const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.5);
    const InterpolationResult lin = run(tube, bent, InterpolationMethod::Linear, 3);
    const InterpolationResult arap = run(tube, bent, InterpolationMethod::Arap, 3);
    const InterpolationResult geo = run(tube, bent, InterpolationMethod::Geodesic, 3);
    EXPECT_LT(arap.edge_length_deviation_mean, lin.edge_length_deviation_mean);
    ASSERT_GE(geo.energy.size(), 2u);
    for (std::size_t i = 1; i < geo.energy.size(); ++i) EXPECT_LE(geo.energy[i], geo.energy[i - 1]);
    EXPECT_NEAR(geo.energy.front(), arap.energy.front(), 1e-9 * arap.energy.front());
    EXPECT_LT(geo.energy.back(), arap.energy.front());
    EXPECT_LT(geo.energy.back(), lin.energy.front());
    EXPECT_NEAR(path_energy(tube, geo.frames), geo.energy.back(), 1e-9 * geo.energy.back());
  }
}

// The inexact Gauss-Newton keeps E monotone whatever the inner solve: one CG
// iteration per step (a preconditioned gradient step), the default, or a
// tight solve; more inner iterations reach a lower energy in as many steps.
TEST(Interpolation, GeodesicEnergyIsMonotoneForAnyInnerSolve) {
  const SurfaceMesh tube = test::triangulated(test::quad_tube(20, 8));
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.5);
  std::vector<double> last;
  for (int cg : {1, 5, 40}) {
    InterpolationOptions o;
    o.method = InterpolationMethod::Geodesic;
    o.frames = 4;
    o.max_iterations = 4;
    o.cg_max_iterations = cg;
    o.cg_tolerance = 1e-3;
    o.relative_tolerance = 0;
    const InterpolationResult r = interpolate(tube, bent, o);
    ASSERT_GE(r.energy.size(), 2u) << cg;
    for (std::size_t i = 1; i < r.energy.size(); ++i) EXPECT_LE(r.energy[i], r.energy[i - 1]) << cg;
    EXPECT_LT(r.energy.back(), r.energy.front()) << cg;
    EXPECT_LE(r.cg_iterations, cg * r.iterations + cg) << cg;
    EXPECT_EQ(r.factorizations, 1);
    EXPECT_NEAR(path_energy(tube, r.frames), r.energy.back(), 1e-9 * r.energy.back());
    last.push_back(r.energy.back());
  }
  EXPECT_LE(last[1], last[0]);
  EXPECT_LE(last[2], last[1] * (1 + 1e-9));
}

// For a rigid motion the starting (Arap) path is rigid, so the
// rotation-aligned preconditioner is the Gauss-Newton matrix up to its
// (here tiny) damping shift: the inner solve converges to 1e-6 in a few
// iterations (without the rotations, as first tried, CG stalled on the
// horse: residual 0.96 of the start after 20 iterations).
// One Gauss-Newton step with a tight inner solve on a rigid rotation of an
// icosphere.
InterpolationResult rigid_inner_solve(int levels, int frames) {
  const SurfaceMesh sphere = test::icosphere(levels);
  const Eigen::MatrixX3d P1 = rotated(sphere.V, 0.6 * M_PI, Eigen::Vector3d(1, 0.5, 0.2), Eigen::RowVector3d(1, 2, 3));
  InterpolationOptions o;
  o.method = InterpolationMethod::Geodesic;
  o.frames = frames;
  o.max_iterations = 1;
  o.cg_max_iterations = 100;
  o.cg_tolerance = 1e-6;
  o.preconditioner_damping = 1e-6;
  // The anisotropic preconditioner: exact for a rigid motion (the isotropic
  // default is not, and needs 63-100 iterations here).
  o.isotropic_preconditioner = false;
  return interpolate(sphere, P1, o);
}

TEST(Interpolation, GeodesicPreconditionerFollowsRotations) {
  // 11.5k unknowns, relative residual 1e-6: measured 4 iterations. From 256
  // frames on the preconditioner's sine transform runs by FFT (the dense
  // products would be O(n^2) per vertex coordinate): it is still the exact
  // inverse (it agreed with the dense one to 9e-15 at 300 and 1500 frames).
  // 300 frames (FFT length 602 = 2 x 7 x 43) and 1020 (2042 = 2 x 1021) run
  // through Bluestein's chirp-z, 1023 (2048) through the plain FFT.
  for (const auto& [levels, frames] : {std::pair{3, 6}, {2, 300}, {1, 1020}, {1, 1023}}) {
    const InterpolationResult r = rigid_inner_solve(levels, frames);
    EXPECT_LE(r.cg_iterations, 6) << frames;
    EXPECT_EQ(r.iterations, 1) << frames;
    EXPECT_LT(r.edge_length_deviation_max, 1e-4) << frames;
  }
}

// The isotropic preconditioner (the default) against the anisotropic one on
// a bent tube, 3 Gauss-Newton steps: monotone, and most of the anisotropic
// one's descent (here 91 %; on the Sumner and elephant paths it descends
// further: BENCHMARKS.md, "Geodesic preconditioner").
TEST(Interpolation, IsotropicPreconditionerDescendsAtLeastAsFar) {
  const SurfaceMesh tube = test::triangulated(test::quad_tube(20, 8));
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.5);
  InterpolationOptions o;
  o.method = InterpolationMethod::Geodesic;
  o.frames = 4;
  ASSERT_TRUE(o.isotropic_preconditioner);
  const InterpolationResult iso = interpolate(tube, bent, o);
  o.isotropic_preconditioner = false;
  const InterpolationResult aniso = interpolate(tube, bent, o);
  for (std::size_t i = 1; i < iso.energy.size(); ++i) EXPECT_LE(iso.energy[i], iso.energy[i - 1]);
  EXPECT_NEAR(iso.energy.front(), aniso.energy.front(), 1e-12 * aniso.energy.front());
  std::printf("bent tube, 4 frames: energy %.6g -> isotropic %.6g, anisotropic %.6g\n", iso.energy.front(),
              iso.energy.back(), aniso.energy.back());
  EXPECT_LT(iso.energy.back(), iso.energy.front());
  EXPECT_GT(iso.energy.front() - iso.energy.back(), 0.8 * (aniso.energy.front() - aniso.energy.back()));
  EXPECT_NEAR(path_energy(tube, iso.frames), iso.energy.back(), 1e-9 * iso.energy.back());
}

TEST(Interpolation, EdgeLengthDeviationOfAUniformScaleIsZero) {
  // Lengths change uniformly along a linear path between x and 2x.
  const SurfaceMesh s = test::icosphere(1);
  const InterpolationResult r = run(s, 2.0 * s.V, InterpolationMethod::Linear, 3);
  EXPECT_LT(r.edge_length_deviation_max, 1e-12);
}

TEST(Interpolation, EndpointsMetricOfThePaperAlsoDescends) {
  // Kilian et al.'s form (metric at both ends of each step): monotone energy,
  // and on a 90-degree rotation in 6 steps it shortens edges by O(step^2)
  // only (a few per cent), where linear interpolation loses 29 %.
  const SurfaceMesh sphere = test::icosphere(2);
  const Eigen::MatrixX3d P1 = rotated(sphere.V, 0.5 * M_PI, Eigen::Vector3d(0, 0, 1), Eigen::RowVector3d::Zero());
  InterpolationOptions o;
  o.method = InterpolationMethod::Geodesic;
  o.metric_at = PathMetric::Endpoints;
  o.frames = 5;
  const InterpolationResult r = interpolate(sphere, P1, o);
  ASSERT_GE(r.energy.size(), 2u);
  for (std::size_t i = 1; i < r.energy.size(); ++i) EXPECT_LE(r.energy[i], r.energy[i - 1]);
  EXPECT_LT(r.edge_length_deviation_max, 0.06);
  EXPECT_NEAR(path_energy(sphere, r.frames, o.l2_weight, PathMetric::Endpoints), r.energy.back(),
              1e-9 * r.energy.back());
}

TEST(Interpolation, BlendRigidWithArapOnARotatedScaledBend) {
  const SurfaceMesh tube = test::quad_tube(16, 8);
  const Eigen::MatrixX3d P1 =
      rotated(1.5 * test::bend_along_x(tube.V, 4.0, 1.0), 2.0, Eigen::Vector3d(1, 1, 0), Eigen::RowVector3d(5, 0, 0));
  for (InterpolationMethod m : kMethods) {
    const InterpolationResult r = run(tube, P1, m, 3, true);
    EXPECT_TRUE(r.frames.front() == tube.V);
    EXPECT_TRUE(r.frames.back() == P1);
    // Lengths grow by 1.5 along the way: the blended scale keeps the
    // deviation from uniform growth small even for linear.
    EXPECT_LT(r.edge_length_deviation_mean, 0.05) << to_string(m);
  }
}

struct CancelAfter : Progress {
  mutable int polls = 0;
  bool cancelled() const override { return ++polls > 1; }
};

TEST(Interpolation, CancelThroughProgress) {
  const SurfaceMesh tube = test::quad_tube(12, 8);
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 1.5);
  InterpolationOptions o;
  o.method = InterpolationMethod::Geodesic;
  o.frames = 4;
  CancelAfter cancel;
  try {
    interpolate(tube, bent, o, &cancel);
    FAIL() << "not cancelled";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Cancelled);
  }
}

TEST(Interpolation, RejectsBadInput) {
  const SurfaceMesh s = test::icosphere(1);
  try {
    run(s, Eigen::MatrixX3d::Zero(3, 3), InterpolationMethod::Arap, 2);
    FAIL() << "no error for a vertex-count mismatch";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Mismatch);
  }
  try {
    run(s, s.V, InterpolationMethod::Arap, -1);
    FAIL() << "no error for frames = -1";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
  }
  InterpolationOptions bad;
  bad.method = InterpolationMethod::Geodesic;
  bad.preconditioner_damping = -1;
  EXPECT_THROW(interpolate(s, s.V, bad), Error);
  bad.preconditioner_damping = 0.3;
  bad.cg_max_iterations = -1;
  EXPECT_THROW(interpolate(s, s.V, bad), Error);
  EXPECT_EQ(interpolation_method_from_string("geodesic"), InterpolationMethod::Geodesic);
  EXPECT_THROW(interpolation_method_from_string("spline"), Error);
}

TEST(InterpolationData, HorseGallopPathOrdering) {
  CAGEX_REQUIRE_SHARED(p0_path, "sumner/horse/horse-reference.obj");
  CAGEX_REQUIRE_SHARED(p1_path, "sumner/horse/horse-01.obj");
  const SurfaceMesh P0 = read_mesh(p0_path);
  const SurfaceMesh P1 = read_mesh(p1_path);
  // The paper's 3 frames, default options (inexact Gauss-Newton).
  const InterpolationResult lin = run(P0, P1.V, InterpolationMethod::Linear, 3);
  const InterpolationResult arap = run(P0, P1.V, InterpolationMethod::Arap, 3);
  const InterpolationResult geo = run(P0, P1.V, InterpolationMethod::Geodesic, 3);
  EXPECT_LE(arap.edge_length_deviation_mean, lin.edge_length_deviation_mean);
  ASSERT_GE(geo.energy.size(), 2u);
  for (std::size_t i = 1; i < geo.energy.size(); ++i) EXPECT_LE(geo.energy[i], geo.energy[i - 1]);
  // Measured: 328.2 -> 307.0 (isotropic preconditioner, the default), 319.5
  // (anisotropic). The lower path energy does not always mean a lower mean
  // edge-length deviation: here 0.00264 against Arap's 0.00249 (anisotropic:
  // 0.00223); on horse -> camel, cat -> lion and the elephant it is lower.
  EXPECT_LT(geo.energy.back(), 0.95 * geo.energy.front());
  InterpolationOptions aniso;
  aniso.method = InterpolationMethod::Geodesic;
  aniso.frames = 3;
  aniso.isotropic_preconditioner = false;
  const InterpolationResult geo_aniso = interpolate(P0, P1.V, aniso);
  EXPECT_LT(geo.energy.back(), geo_aniso.energy.back());
  EXPECT_LE(geo_aniso.edge_length_deviation_mean, arap.edge_length_deviation_mean);
  EXPECT_LT(geo.energy.back(), lin.energy.front());
  EXPECT_TRUE(geo.frames.back() == P1.V);
}

// ---- bounded work (issue 19) -------------------------------------------------

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// 100000 frames of a 54-vertex tube are 130 MB of output alone; the geodesic
// used to allocate a frames x frames matrix on top (80 GB). Refused at once,
// naming the parameter and the sizes, before anything is allocated.
TEST(Interpolation, HugeFrameCountsAreRefusedByTheMemoryLimit) {
  const SurfaceMesh tube = test::quad_tube(8, 6);
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.0);
  for (InterpolationMethod m : kMethods) {
    InterpolationOptions o;
    o.method = m;
    o.frames = 100000;
    o.memory_limit = std::size_t(64) << 20;
    EXPECT_GT(interpolation_memory_estimate(54, 96, o), o.memory_limit) << to_string(m);
    const auto start = std::chrono::steady_clock::now();
    try {
      interpolate(tube, bent, o);
      ADD_FAILURE() << to_string(m) << ": 100000 frames not refused";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      const std::string what = e.what();
      EXPECT_NE(what.find("interpolation.frames"), std::string::npos) << what;
      EXPECT_NE(what.find("64 MiB"), std::string::npos) << what;
    }
    EXPECT_LT(seconds_since(start), 1.0) << to_string(m);
  }
  // memory_limit 0: what the machine has available; a billion frames (1.3 TB
  // of output) are more than that anywhere.
  InterpolationOptions o;
  o.frames = 1000000000;
  try {
    interpolate(tube, bent, o);
    ADD_FAILURE() << "10^9 frames not refused";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    EXPECT_NE(std::string(e.what()).find("MemAvailable"), std::string::npos) << e.what();
  }
}

// The estimate counts the frames (the output) and grows linearly in frames
// (no n^2 term is left); Geodesic needs the most, Linear the least.
TEST(Interpolation, MemoryEstimateCountsTheFramesAndIsLinearInThem) {
  InterpolationOptions o;
  const int V = 10000, T = 20000;
  for (InterpolationMethod m : kMethods) {
    o.method = m;
    o.frames = 1000;
    const double e1 = static_cast<double>(interpolation_memory_estimate(V, T, o));
    o.frames = 100000;
    const double e2 = static_cast<double>(interpolation_memory_estimate(V, T, o));
    EXPECT_GE(e2, 100002.0 * V * 3 * sizeof(double)) << to_string(m);
    EXPECT_LT(e2, 110.0 * e1) << to_string(m);  // linear, not quadratic
  }
  auto estimate = [&](InterpolationMethod m) {
    o.method = m;
    return interpolation_memory_estimate(V, T, o);
  };
  EXPECT_LT(estimate(InterpolationMethod::Linear), estimate(InterpolationMethod::Arap));
  EXPECT_LT(estimate(InterpolationMethod::Arap), estimate(InterpolationMethod::Geodesic));
}

// 200 frames under a 64 MiB limit still work and give the path of the code
// before the change (the dense frames x frames sine transform and one Arap
// solve of all frames): numbers recorded from it.
TEST(Interpolation, ManyFramesGiveTheSamePathAsBefore) {
  const SurfaceMesh tube = test::quad_tube(8, 6);
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.0);
  struct Sample {
    int frame, vertex;
    double x, y, z;
  };
  struct Recorded {
    InterpolationMethod method;
    std::vector<double> energy;
    std::vector<Sample> samples;
  };
  const Recorded recorded[] = {
      {InterpolationMethod::Arap,
       {0.017944399702524625},
       {{1, 0, -0.0031651884741281666, 0.49857340494856728, 1.3225893045582383e-05},
        {57, 13, 0.83823491481079082, 0.24456349877447603, 0.43311618498918664},
        {100, 25, 1.6563753053702615, 0.60308593955255496, 0.43307426694745249},
        {163, 40, 2.4698501107236597, 1.4496143699329593, -0.43313601549097602},
        {200, 47, 1.7322111751303424, 2.3060722478841384, -0.43302158837016747}}},
      {InterpolationMethod::Geodesic,
       {0.017944399702524625, 0.017866202388980651, 0.01786366786491099, 0.017863419533359626},
       {{1, 0, -0.0034888202417970807, 0.49779128322742267, 0.00010100028320873186},
        {57, 13, 0.83645452967324485, 0.24395511999472463, 0.43906885176019511},
        {100, 25, 1.6553711031016911, 0.60564656610487977, 0.43619283802523579},
        {163, 40, 2.4713472519458031, 1.4508716146074163, -0.42980048523862852},
        {200, 47, 1.7322910278488926, 2.3061531493563163, -0.43326969968054718}}},
  };
  for (const Recorded& rec : recorded) {
    InterpolationOptions o;
    o.method = rec.method;
    o.frames = 200;
    o.memory_limit = std::size_t(64) << 20;
    o.isotropic_preconditioner = false;  // the recorded path's
    const InterpolationResult r = interpolate(tube, bent, o);
    ASSERT_EQ(r.frames.size(), 202u);
    ASSERT_EQ(r.energy.size(), rec.energy.size()) << to_string(rec.method);
    for (std::size_t i = 0; i < rec.energy.size(); ++i)
      EXPECT_NEAR(r.energy[i], rec.energy[i], 1e-12 * rec.energy[i]) << to_string(rec.method) << " energy " << i;
    for (const Sample& s : rec.samples)
      EXPECT_LT((r.frames[s.frame].row(s.vertex) - Eigen::RowVector3d(s.x, s.y, s.z)).norm(), 1e-12)
          << to_string(rec.method) << " frame " << s.frame << " vertex " << s.vertex;
  }
}

// Counts the polls; from poll `cancel_at` on (0: never) it says cancelled and
// notes when it first did.
struct CancelAtPoll : Progress {
  explicit CancelAtPoll(long at) : cancel_at(at) {}
  long cancel_at;
  mutable long polls = 0;
  mutable std::chrono::steady_clock::time_point cancelled_at;
  bool cancelled() const override {
    ++polls;
    if (cancel_at == 0 || polls < cancel_at) return false;
    if (polls == cancel_at) cancelled_at = std::chrono::steady_clock::now();
    return true;
  }
};

// Every long loop polls: the Arap frames (right-hand sides and solves in
// batches), the geodesic's products, preconditioner, line search and energy
// evaluations, batch by batch. The code before polled twice in Arap and once
// per conjugate-gradient iteration. Cancelling at any poll throws Cancelled
// promptly.
TEST(Interpolation, CancellationIsPolledInEveryLongLoop) {
  const SurfaceMesh tube = test::quad_tube(8, 6);
  const Eigen::MatrixX3d bent = test::bend_along_x(tube.V, 4.0, 2.0);
  for (InterpolationMethod m : {InterpolationMethod::Arap, InterpolationMethod::Geodesic}) {
    InterpolationOptions o;
    o.method = m;
    o.frames = 200;
    CancelAtPoll count(0);
    interpolate(tube, bent, o, &count);
    const long polls = count.polls;
    std::printf("%s, %d frames: %ld polls\n", to_string(m), o.frames, polls);
    EXPECT_GE(polls, m == InterpolationMethod::Arap ? 10 : 100) << to_string(m);
    for (long at : {1L, polls / 5, polls / 2, polls - 1, polls}) {
      CancelAtPoll cancel(std::max(at, 1L));
      try {
        interpolate(tube, bent, o, &cancel);
        ADD_FAILURE() << to_string(m) << ": not cancelled at poll " << at;
      } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Cancelled) << to_string(m);
        EXPECT_LT(seconds_since(cancel.cancelled_at), 0.25) << to_string(m) << " poll " << at;
      }
    }
  }
}

}  // namespace
}  // namespace cagex
