// Local cages (cagex/pipeline/local_cages.h, issue 15): on a bar whose end
// rotates about a joint (S0 -> S1), transferred to a thicker, differently
// meshed bar whose answer is the same rigid rotation of its end, local cages
// lower the error of one global cage; their weights are a smooth partition
// of unity; the options go through the parameter table and project files.
#include "cagex/pipeline/local_cages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cagex/coordinates/coordinates.h"
#include "cagex/fit/transfer.h"
#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/quality/distortion.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "test_support.h"

namespace cagex {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A closed tube along x from 0 to length (rings along x, n around), capped,
// outward oriented.
SurfaceMesh bar(double length, double radius, int rings, int n) {
  SurfaceMesh m;
  m.V.resize(rings * n + 2, 3);
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = 2 * kPi * j / n;
      m.V.row(i * n + j) << length * i / (rings - 1), radius * std::cos(a), radius * std::sin(a);
    }
  const int c0 = rings * n, c1 = rings * n + 1;
  m.V.row(c0) << 0, 0, 0;
  m.V.row(c1) << length, 0, 0;
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * n + j, b = (i + 1) * n + j, c = (i + 1) * n + (j + 1) % n, d = i * n + (j + 1) % n;
      m.add_face({a, c, b});
      m.add_face({a, d, c});
    }
  for (int j = 0; j < n; ++j) {
    m.add_face({c0, (j + 1) % n, j});
    m.add_face({c1, (rings - 1) * n + j, (rings - 1) * n + (j + 1) % n});
  }
  return m;
}

// An elbow: every point turned about the z axis through (joint, 0, 0) by
// angle times a smoothstep of x over [joint - 0.4, joint + 0.4]; the two
// ends move rigidly, the elbow bends without folding (the turn rate stays
// below 1 / radius).
Eigen::MatrixX3d bend(const Eigen::MatrixX3d& V, double joint, double angle) {
  Eigen::MatrixX3d X = V;
  for (int i = 0; i < V.rows(); ++i) {
    const double u = std::clamp((V(i, 0) - joint + 0.4) / 0.8, 0.0, 1.0);
    const double a = angle * u * u * (3 - 2 * u);
    const double c = std::cos(a), s = std::sin(a);
    const double x = V(i, 0) - joint, y = V(i, 1);
    X(i, 0) = joint + c * x - s * y;
    X(i, 1) = s * x + c * y;
  }
  return X;
}

struct BarCase {
  PipelineInputs in;
  BarCase() {
    in.s0 = bar(3.0, 0.25, 61, 12);
    in.s1 = in.s0;
    in.s1.V = bend(in.s0.V, 2.0, kPi / 4);
    const SurfaceMesh t0 = bar(3.0, 0.3, 121, 10);  // thicker, finer along x, coarser around
    SurfaceMesh answer = t0;
    answer.V = bend(t0.V, 2.0, kPi / 4);
    in.t0 = {t0};
    in.references = {answer};
  }
};

PipelineParams bar_params(CoordinateKind kind, bool local) {
  PipelineParams p;
  p.coords = kind;
  p.align.mode = AlignMode::None;
  p.refine = false;
  p.optimize = false;
  p.interpolation.frames = 0;
  p.local_cages.enabled = local;
  p.local_cages.parts = 2;
  p.local_cages.blend = 0.08;
  return p;
}

TEST(LocalCages, SegmentationFindsTheTwoRigidPartsOfABentBar) {
  const BarCase c;
  const RigidSegmentation seg = segment_rigid_parts(c.in.s0, c.in.s1.V, 2);
  ASSERT_EQ(seg.num_parts, 2);
  // The fixed end (x < 1.6) is in the larger part, the turned end (x > 2.4)
  // in the other; the elbow between goes either way.
  int wrong = 0;
  for (int v = 0; v < c.in.s0.num_vertices(); ++v) {
    const double x = c.in.s0.V(v, 0);
    if (std::abs(x - 2.0) < 0.4) continue;
    wrong += seg.part[v] != (x > 2.0 ? 1 : 0);
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(seg.sizes[0], seg.sizes[1]);
  // Deterministic.
  EXPECT_EQ(segment_rigid_parts(c.in.s0, c.in.s1.V, 2).part, seg.part);
}

TEST(LocalCages, LowerTheErrorOfTheGlobalCageForMvcAndGc) {
  const BarCase c;
  for (CoordinateKind kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
    SCOPED_TRACE(to_string(kind));
    const PipelineResult global = run_pipeline(c.in, bar_params(kind, false));
    const PipelineResult local = run_pipeline(c.in, bar_params(kind, true));
    const TargetResult& g = global.targets[0];
    const TargetResult& l = local.targets[0];
    ASSERT_TRUE(g.error && l.error);
    ASSERT_TRUE(l.local);
    EXPECT_FALSE(g.local);
    ASSERT_EQ(l.local_cages.caged_parts, 1);
    const LocalPartReport& part = l.local_cages.parts[1];
    EXPECT_TRUE(part.caged);
    EXPECT_EQ(part.cage_vertices, 8);
    // The box reproduces the end's rigid motion: its fit is far better than
    // the global cage's (measured 0.1 of it for MVC, 0.23 for GC: it is also
    // fitted to the elbow's points within one blend width, fit.local_margin).
    EXPECT_LT(part.local_residual_relative, 0.3 * part.global_residual_relative);
    // Measured: MVC 0.052 -> 0.032, GC 0.043 -> 0.028; inverted faces 253 -> 105, 129 -> 46.
    EXPECT_LT(l.error->rms, 0.7 * g.error->rms) << "global " << g.error->rms << " local " << l.error->rms;
    EXPECT_LT(l.check.inverted_faces, g.check.inverted_faces / 2);
    // The metrics report the parts.
    const nlohmann::json m = metrics_json(bar_params(kind, true), local);
    const nlohmann::json& lj = m["targets"][0]["local_cages"];
    EXPECT_EQ(lj["parts"], 2);
    EXPECT_EQ(lj["caged_parts"], 1);
    EXPECT_EQ(lj["per_part"][1]["cage_vertices"], 8);
    EXPECT_DOUBLE_EQ(lj["per_part"][1]["local_residual_relative"].get<double>(), part.local_residual_relative);
    EXPECT_FALSE(metrics_json(bar_params(kind, false), global)["targets"][0].contains("local_cages"));
  }
}

TEST(LocalCages, WorkWithTheRefinementAndEq5) {
  const BarCase c;
  for (CoordinateKind kind : {CoordinateKind::MeanValue, CoordinateKind::Green}) {
    SCOPED_TRACE(to_string(kind));
    PipelineParams pg = bar_params(kind, false), pl = bar_params(kind, true);
    pg.refine = pl.refine = true;
    pg.optimize = pl.optimize = true;
    const TargetResult g = run_pipeline(c.in, pg).targets[0];
    const TargetResult l = run_pipeline(c.in, pl).targets[0];
    ASSERT_TRUE(g.error_optimized && l.error_optimized);
    EXPECT_LT(l.error_optimized->rms, g.error_optimized->rms);
    EXPECT_EQ(l.T_op_inverted_faces, 0);
  }
}

TEST(LocalCages, WeightsAreASmoothPartitionOfUnity) {
  const BarCase c;
  PipelineParams p = bar_params(CoordinateKind::MeanValue, true);
  const PipelineResult r = run_pipeline(c.in, p);
  const TargetResult& t = r.targets[0];
  p.local_cages.enabled = false;
  const TargetResult g = run_pipeline(c.in, p).targets[0];
  const SurfaceMesh& T0 = c.in.t0[0];
  const Eigen::MatrixXd& W = t.local_cages.weights;
  ASSERT_EQ(W.rows(), T0.num_vertices());
  ASSERT_EQ(W.cols(), 2);
  EXPECT_LT((W.rowwise().sum().array() - 1.0).abs().maxCoeff(), 1e-12);
  EXPECT_GE(W.minCoeff(), 0.0);
  EXPECT_LE(W.maxCoeff(), 1.0);
  // The local cage moves the end, the global one the rest.
  double tip = 0, root = 0;
  for (int v = 0; v < T0.num_vertices(); ++v) {
    if (T0.V(v, 0) > 2.6) tip = std::max(tip, 1.0 - W(v, 1));
    if (T0.V(v, 0) < 1.4) root = std::max(root, W(v, 1));
  }
  EXPECT_LT(tip, 0.05);
  EXPECT_LT(root, 0.05);
  // No seam: along every edge the weight changes by little (the step 0 -> 1
  // is spread over several rings), and T1's edges are stretched no more
  // than the global cage's T1 stretches them (edge length over the
  // answer's, at most).
  double jump = 0, stretch = 0, stretch_global = 0;
  const SurfaceMesh& answer = c.in.references[0];
  for (int f = 0; f < T0.num_faces(); ++f) {
    const FaceRef face = T0.face(f);
    for (int i = 0; i < face.size; ++i) {
      const int a = face[i], b = face[(i + 1) % face.size];
      jump = std::max(jump, std::abs(W(a, 1) - W(b, 1)));
      const double len = (answer.V.row(a) - answer.V.row(b)).norm();
      stretch = std::max(stretch, (t.T1.V.row(a) - t.T1.V.row(b)).norm() / len);
      stretch_global = std::max(stretch_global, (g.T1.V.row(a) - g.T1.V.row(b)).norm() / len);
    }
  }
  EXPECT_LT(jump, 0.25);
  EXPECT_LE(stretch, stretch_global);
}

TEST(LocalCages, OptionsGoThroughTheTableAndTheProjectFile) {
  PipelineParams p;
  // On by default, 6 parts, blend 0.03, margin 1, the linear blend (chosen
  // by leave-one-pose-out).
  EXPECT_TRUE(p.local_cages.enabled);
  EXPECT_EQ(p.local_cages.parts, 6);
  EXPECT_EQ(p.local_cages.blend, 0.03);
  EXPECT_EQ(p.local_cages.margin, 1.0);
  EXPECT_EQ(p.local_cages.anchor, 0.0);
  EXPECT_EQ(p.coords, CoordinateKind::MeanValue);
  set_parameter(p, "fit.local_cages", false, "test");
  EXPECT_FALSE(p.local_cages.enabled);
  set_parameter(p, "fit.local_cages", true, "test");
  set_parameter_text(p, "fit.local_parts", "5", "test");
  EXPECT_TRUE(p.local_cages.enabled);
  EXPECT_EQ(p.local_cages.parts, 5);
  EXPECT_EQ(parameter_info("fit.local_cages").cli, "--local-cages");
  EXPECT_EQ(parameter_info("fit.local_parts").cli, "--local-parts");
  EXPECT_EQ(parameter_info("fit.local_margin").cli, "--local-margin");
  EXPECT_EQ(parameter_info("fit.local_anchor").cli, "--local-anchor");
  set_parameter_text(p, "fit.local_margin", "2", "test");
  set_parameter_text(p, "fit.local_anchor", "0.1", "test");
  EXPECT_THROW(set_parameter_text(p, "fit.local_anchor", "-1", "test"), Error);
  EXPECT_THROW(set_parameter_text(p, "fit.local_margin", "-1", "test"), Error);
  const test::TempDir dir("local-cages");
  write_project(dir / "p.json", p);
  const PipelineParams q = read_project(dir / "p.json");
  EXPECT_TRUE(q.local_cages.enabled);
  EXPECT_EQ(q.local_cages.parts, 5);
  EXPECT_EQ(q.local_cages.margin, 2.0);
  EXPECT_EQ(q.local_cages.anchor, 0.1);
  // Bad values are refused, naming the key.
  for (const nlohmann::json& bad : {nlohmann::json(0), nlohmann::json(65), nlohmann::json(2.5), nlohmann::json("x")})
    EXPECT_THROW(set_parameter(p, "fit.local_parts", bad, "test"), Error) << bad.dump();
  EXPECT_THROW(set_parameter(p, "fit.local_cages", nlohmann::json("yes"), "test"), Error);
  EXPECT_THROW(set_parameter_text(p, "fit.local_parts", "many", "test"), Error);
  try {
    set_parameter(p, "fit.local_parts", 0, "p.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("p.json: fit.local_parts"), std::string::npos) << e.what();
  }
  PipelineParams code;
  code.local_cages.parts = 0;
  EXPECT_THROW(validate_parameters(code, "run"), Error);
  const SurfaceMesh b = bar(1, 0.1, 5, 6);
  EXPECT_THROW(segment_rigid_parts(b, b.V, 0), Error);
  EXPECT_THROW(segment_rigid_parts(b, b.V.topRows(3), 2), Error);
}

// The window's cage editing (and `cagex run` with a cage_correction) moves
// the global cage: with local cages, T1 moves by the global cage's weight
// times the global product, w0 .* phi(:, v) d^T (the parts are ranked by
// the fit before the correction, so the same parts are caged); the window's
// preview blends the same way (pipeline_controller.cpp).
TEST(LocalCages, ACageCorrectionMovesT1ByTheGlobalWeightTimesItsProduct) {
  const BarCase c;
  PipelineParams p = bar_params(CoordinateKind::MeanValue, true);
  const PipelineResult plain = run_pipeline(c.in, p);
  ASSERT_TRUE(plain.targets[0].local);
  const LocalCages& lc = plain.targets[0].local_cages;
  ASSERT_GT(lc.caged_parts, 0);
  p.cage_correction = {{3, Eigen::Vector3d(0.01, -0.02, 0.015)}};
  const PipelineResult edited = run_pipeline(c.in, p);
  ASSERT_EQ(edited.targets[0].local_cages.caged_parts, lc.caged_parts);
  ASSERT_TRUE(edited.targets[0].local_cages.weights == lc.weights);
  // The parts are ranked by the fit before the correction: the same global
  // residuals, whatever the edit.
  for (std::size_t k = 0; k < lc.parts.size(); ++k)
    EXPECT_EQ(edited.targets[0].local_cages.parts[k].global_residual_relative, lc.parts[k].global_residual_relative);
  const CageCoordinates ct = compute_coordinates(p.coords, c.in.t0[0].V, plain.cage, p.coord_options);
  const Eigen::MatrixX3d change = ct.phi.col(3) * p.cage_correction[0].offset.transpose();
  const Eigen::MatrixX3d expected = lc.weights.col(0).asDiagonal() * change;
  EXPECT_LT((edited.targets[0].T1.V - plain.targets[0].T1.V - expected).cwiseAbs().maxCoeff(), 1e-12);
  // Inside a local box the edit is (mostly) overridden: the global weight is
  // below one somewhere.
  EXPECT_LT(lc.weights.col(0).minCoeff(), 0.5);
}

// fit.local_margin: a local cage is also fitted to the source points within
// margin blend widths of its part that lie inside its box (and judged on
// its part's own points). On this bar's smooth elbow that costs a little
// (measured T1 0.0320 -> 0.0334 for MVC: the box is one affine compromise
// and the elbow bends); on the Sumner pairs and the examples it lowers the
// error (BENCHMARKS.md "Local cages (issue 15)").
TEST(LocalCages, TheFitMarginAddsTheSourcePointsAroundThePart) {
  const BarCase c;
  PipelineParams p = bar_params(CoordinateKind::MeanValue, true);
  p.local_cages.margin = 0;
  const TargetResult without = run_pipeline(c.in, p).targets[0];
  p.local_cages.margin = 1;
  const TargetResult with = run_pipeline(c.in, p).targets[0];
  ASSERT_EQ(without.local_cages.caged_parts, 1);
  ASSERT_EQ(with.local_cages.caged_parts, 1);
  const LocalPartReport &a = without.local_cages.parts[1], &b = with.local_cages.parts[1];
  EXPECT_EQ(a.fit_vertices, a.source_vertices);
  EXPECT_EQ(b.source_vertices, a.source_vertices);
  // One blend width is 0.08 of the bar's diagonal (about 0.24 along x): at
  // 12 vertices a ring and 20 rings a unit, some 4 to 5 rings of the other part.
  EXPECT_GT(b.fit_vertices, a.fit_vertices + 3 * 12);
  EXPECT_LT(b.fit_vertices, a.fit_vertices + 7 * 12);
  // The part's own fit is still far better than the global cage's.
  EXPECT_LT(b.local_residual_relative, 0.3 * b.global_residual_relative);
  const nlohmann::json m = metrics_json(p, run_pipeline(c.in, p));
  EXPECT_EQ(m["targets"][0]["local_cages"]["per_part"][1]["fit_vertices"], b.fit_vertices);
  EXPECT_EQ(m["targets"][0]["local_cages"]["margin"], 1.0);
  p.local_cages.margin = -1;
  EXPECT_THROW(run_pipeline(c.in, p), Error);
}

// The gradient blend (local_cages.h, 4.), on a bar 4 long and 0.6 thick
// whose two maps are the identity and a quarter turn about the z axis
// through its middle, blended over x in [2 - half_zone, 2 + half_zone]: the
// linear blend shrinks the joint's cross-section (at the middle it is
// (I + R) / 2, which scales the plane by cos 45 deg), the gradient blend
// turns its faces by 45 deg instead.
struct TwoMaps {
  SurfaceMesh T0 = bar(4.0, 0.3, 81, 16);
  LocalCages local;
  Eigen::MatrixX3d identity;
  explicit TwoMaps(double half_zone = 0.3) {
    identity = T0.V;
    Eigen::MatrixX3d turned = T0.V;
    for (int i = 0; i < T0.num_vertices(); ++i) {
      const double x = T0.V(i, 0) - 2.0, y = T0.V(i, 1);
      turned(i, 0) = 2.0 - y;  // (x, y) -> (-y, x) about (2, 0)
      turned(i, 1) = x;
    }
    local.caged_parts = 1;
    local.weights.resize(T0.num_vertices(), 2);
    for (int i = 0; i < T0.num_vertices(); ++i) {
      const double u = std::clamp((T0.V(i, 0) - 2.0 + half_zone) / (2 * half_zone), 0.0, 1.0);
      const double w = u * u * (3 - 2 * u);
      local.weights(i, 0) = 1 - w;
      local.weights(i, 1) = w;
    }
    local.positions = {turned};
  }
};

double lowest_area_log2(const SurfaceMesh& rest, const Eigen::MatrixX3d& X) {
  SurfaceMesh d = rest;
  d.V = X;
  return face_area_log2_ratio(rest, d).minCoeff();
}

TEST(LocalCages, TheGradientBlendKeepsAJointsCrossSectionWhereTheLinearBlendShrinksIt) {
  TwoMaps c(0.6);
  const Eigen::MatrixX3d linear = blend_local_cages(c.local, c.identity);
  // An anchor of a quarter of the diagonal.
  const double diagonal = (c.T0.V.colwise().maxCoeff() - c.T0.V.colwise().minCoeff()).norm();
  c.local.gradient = make_gradient_blend(c.T0, 0.25 * diagonal);
  const Eigen::MatrixX3d gradient = blend_local_cages(c.local, c.identity);
  // The joint's middle ring (x = 2) across the bend, in the xy plane (0.6
  // at rest; a bend that keeps the cross-section keeps it): the linear
  // blend's is cos 45 deg of it.
  auto width = [&c](const Eigen::MatrixX3d& X) {
    double w = 0;
    for (int i = 0; i < c.T0.num_vertices(); ++i)
      for (int j = 0; j < c.T0.num_vertices(); ++j)
        if (std::abs(c.T0.V(i, 0) - 2.0) < 1e-9 && std::abs(c.T0.V(j, 0) - 2.0) < 1e-9)
          w = std::max(w, (X.row(i).head<2>() - X.row(j).head<2>()).norm());
    return w;
  };
  // Measured: width 0.424 -> 0.528, the lowest log2 area ratio -2.35 ->
  // -0.75 (a bend this tight compresses its inner side: the least-squares
  // integration of turned, unstretched gradients cannot reach 0.6).
  EXPECT_NEAR(width(linear), 0.6 * std::cos(kPi / 4), 0.005);
  EXPECT_GT(width(gradient), 0.5);
  const double lo_linear = lowest_area_log2(c.T0, linear), lo_gradient = lowest_area_log2(c.T0, gradient);
  EXPECT_LT(lo_linear, -2.0);
  EXPECT_GT(lo_gradient, -1.0);
  // Each end stays near its own map: the anchor holds the transition between
  // the maps' positions (measured 0.08, of a bar 4 long).
  double end_error = 0;
  for (int i = 0; i < c.T0.num_vertices(); ++i) {
    const double x = c.T0.V(i, 0);
    if (x < 0.5) end_error = std::max(end_error, (gradient.row(i) - c.identity.row(i)).norm());
    if (x > 3.5) end_error = std::max(end_error, (gradient.row(i) - c.local.positions[0].row(i)).norm());
  }
  EXPECT_LT(end_error, 0.12);
  std::printf("width %.3f -> %.3f, lowest log2 area ratio %.3f -> %.3f, ends %.3f\n", width(linear), width(gradient),
              lo_linear, lo_gradient, end_error);
}

TEST(LocalCages, TheGradientBlendOfMapsThatAgreeIsThatMap) {
  // Every map the same bend: whatever the weights, the blend is the bend.
  TwoMaps c;
  const Eigen::MatrixX3d bent = bend(c.T0.V, 2.0, kPi / 3);
  c.local.positions = {bent};
  c.local.gradient = make_gradient_blend(c.T0, 0.1 * 4.0);
  EXPECT_LT((blend_local_cages(c.local, bent) - bent).cwiseAbs().maxCoeff(), 1e-9);
  // And where one map has all the weight everywhere, it is that map.
  c.local.weights.col(0).setOnes();
  c.local.weights.col(1).setZero();
  const Eigen::MatrixX3d other = bend(c.T0.V, 1.0, -kPi / 5);
  EXPECT_LT((blend_local_cages(c.local, other) - other).cwiseAbs().maxCoeff(), 1e-9);
  // A mismatched T1 is refused.
  EXPECT_THROW(blend_local_cages(c.local, other.topRows(10)), Error);
  EXPECT_THROW(make_gradient_blend(c.T0, 0.0), Error);
}

// A source sequence (the bar bending 15, 30, 45 and 30 degrees): the parts
// are decided once, on the frame furthest from S0 (45 degrees), and every
// frame keeps them (the same caged part and weights), its box fitted to that
// frame; every bent frame is closer to its answer than the global cage's, and
// the deciding frame is its single pose's run (MVC: the same linear fit).
TEST(LocalCages, ASourceSequenceKeepsThePartsOfItsFurthestFrame) {
  const BarCase c;
  const double angles[] = {kPi / 12, kPi / 6, kPi / 4, kPi / 6};
  PipelineInputs in = c.in;
  in.references.clear();
  for (double a : angles) {
    in.s1_frames.push_back(bend(c.in.s0.V, 2.0, a));
    SurfaceMesh answer = c.in.t0[0];
    answer.V = bend(c.in.t0[0].V, 2.0, a);
    in.sequence_references.push_back(answer.V);
  }
  in.s1.V = in.s1_frames[0];
  in.references = {c.in.t0[0]};
  in.references[0].V = in.sequence_references[0];
  const PipelineResult local = run_pipeline(in, bar_params(CoordinateKind::MeanValue, true));
  const PipelineResult global = run_pipeline(in, bar_params(CoordinateKind::MeanValue, false));
  EXPECT_EQ(local.local_cages_frame, 2);
  ASSERT_TRUE(local.targets[0].local);
  EXPECT_EQ(local.targets[0].local_cages.caged_parts, 1);
  const auto& le = local.sequence.targets[0].reference_error;
  const auto& ge = global.sequence.targets[0].reference_error;
  ASSERT_EQ(le.size(), 4u);
  ASSERT_EQ(ge.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    std::printf("frame %zu: error %.4f with the local cages, %.4f with the global cage\n", f, le[f].rms, ge[f].rms);
    EXPECT_LT(le[f].rms, 0.8 * ge[f].rms) << "frame " << f;
  }
  // The deciding frame alone.
  PipelineInputs one = c.in;
  one.s1.V = in.s1_frames[2];
  one.references = {c.in.t0[0]};
  one.references[0].V = in.sequence_references[2];
  const PipelineResult alone = run_pipeline(one, bar_params(CoordinateKind::MeanValue, true));
  EXPECT_EQ(alone.local_cages_frame, 0);
  const double diag = bounding_box_diagonal(c.in.t0[0].V);
  EXPECT_LT((local.sequence.targets[0].frames[2] - alone.targets[0].T1.V).cwiseAbs().maxCoeff(), 1e-10 * diag);
  EXPECT_EQ(metrics_json(bar_params(CoordinateKind::MeanValue, true), local)["targets"][0]["local_cages"]
                ["decided_on_frame"],
            2);
}

// The rig posed on its deciding pose is fit_local_cages, to the bit; posed
// on another pose it keeps the weights and fits the boxes to that pose.
TEST(LocalCages, ARigPosedOnItsDecidingPoseIsFitLocalCages) {
  const BarCase c;
  const PipelineResult r = run_pipeline(c.in, bar_params(CoordinateKind::MeanValue, false));
  const CageCoordinates cs = compute_coordinates(CoordinateKind::MeanValue, r.S0_aligned.V, r.cage);
  const CageCoordinates ct = compute_coordinates(CoordinateKind::MeanValue, c.in.t0[0].V, r.cage);
  const Eigen::MatrixX3d T1g = transfer(ct, r.cage, r.deformed_cage_V);
  const LocalCageOptions o = bar_params(CoordinateKind::MeanValue, true).local_cages;
  const RigidSegmentation seg = segment_rigid_parts(r.S0_aligned, r.S1_aligned.V, o.parts);
  const LocalCages once = fit_local_cages(r.S0_aligned, r.S1_aligned.V, seg, cs, r.cage, r.deformed_cage_V,
                                          c.in.t0[0], T1g, CoordinateKind::MeanValue, {}, {}, o);
  const LocalCageRig rig(r.S0_aligned, r.S1_aligned.V, seg, cs, r.cage, r.deformed_cage_V, c.in.t0[0],
                         CoordinateKind::MeanValue, {}, {}, o);
  const LocalCages posed = rig.pose(r.S1_aligned.V, T1g);
  ASSERT_EQ(once.caged_parts, 1);
  ASSERT_EQ(posed.caged_parts, 1);
  EXPECT_TRUE((blend_local_cages(posed, T1g).array() == blend_local_cages(once, T1g).array()).all());
  EXPECT_TRUE((rig.decided(T1g).positions[0].array() == once.positions[0].array()).all());
  // Another pose: the same weights, the box moved less (a smaller bend).
  const Eigen::MatrixX3d S1b = bend(r.S0_aligned.V, 2.0, kPi / 8);
  const LocalCages other = rig.pose(S1b, T1g);
  EXPECT_TRUE((other.weights.array() == once.weights.array()).all());
  const double moved = (once.deformed_cages[0].V - once.rest_cages[0].V).norm();
  const double moved_b = (other.deformed_cages[0].V - other.rest_cages[0].V).norm();
  EXPECT_LT(moved_b, 0.7 * moved);
  EXPECT_THROW(rig.pose(S1b.topRows(10), T1g), Error);
}

}  // namespace
}  // namespace cagex
