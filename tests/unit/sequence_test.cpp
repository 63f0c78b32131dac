// Whole source sequences (issue 14): the file list of a sequence, the
// per-frame transfer against separate runs of the single-pose pipeline, the
// fitter and detail optimiser made once against their one-shot forms, and
// the temporal-coherence figure on known motions.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cagex/fit/cage_fit.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "cagex/pipeline/sequence.h"
#include "test_meshes.h"
#include "test_support.h"

namespace {

using cagex::test::TempDir;
namespace fs = std::filesystem;

void touch(const fs::path& p) { std::ofstream(p) << "v 0 0 0\n"; }

std::vector<std::string> names(const std::vector<fs::path>& v) {
  std::vector<std::string> out;
  for (const auto& p : v) out.push_back(p.filename().string());
  return out;
}

TEST(Sequence, NaturalOrderComparesDigitRunsAsNumbers) {
  EXPECT_TRUE(cagex::natural_less("frame-2.obj", "frame-10.obj"));
  EXPECT_FALSE(cagex::natural_less("frame-10.obj", "frame-2.obj"));
  EXPECT_TRUE(cagex::natural_less("f99", "f100"));
  EXPECT_TRUE(cagex::natural_less("a1b2", "a1b10"));
  EXPECT_TRUE(cagex::natural_less("a", "b"));
  EXPECT_FALSE(cagex::natural_less("same", "same"));
  EXPECT_TRUE(cagex::natural_less("f", "f1"));
}

TEST(Sequence, PrintfPatternsGlobsFoldersAndFilesExpandInFrameOrder) {
  TempDir dir("cagex-seq");
  for (int k : {1, 2, 10, 100, 9}) {
    char name[32];
    std::snprintf(name, sizeof name, "g_%02d.obj", k);
    touch(dir / name);
  }
  touch(dir / "other.txt");
  const std::vector<std::string> order = {"g_01.obj", "g_02.obj", "g_09.obj", "g_10.obj", "g_100.obj"};
  EXPECT_EQ(names(cagex::expand_sequence({(dir / "g_%02d.obj").string()})), order);
  EXPECT_EQ(names(cagex::expand_sequence({(dir / "g_*.obj").string()})), order);
  EXPECT_EQ(names(cagex::expand_sequence({dir.path().string()})), order);  // .txt is not a mesh
  // %d takes any digits; files given one by one keep their order.
  EXPECT_EQ(names(cagex::expand_sequence({(dir / "g_%d.obj").string()})), order);
  EXPECT_EQ(names(cagex::expand_sequence({(dir / "g_10.obj").string(), (dir / "g_01.obj").string()})),
            (std::vector<std::string>{"g_10.obj", "g_01.obj"}));
}

TEST(Sequence, PatternsThatMatchNothingOrAreMalformedNameThemselves) {
  TempDir dir("cagex-seq");
  for (const std::string& spec : {(dir / "x_%03d.obj").string(), (dir / "x_*.obj").string(), dir.path().string()}) {
    try {
      cagex::expand_sequence({spec});
      FAIL() << spec;
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), cagex::ErrorKind::FileNotFound);
      EXPECT_NE(std::string(e.what()).find(spec), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(cagex::expand_sequence({(dir / "x_%s.obj").string()}), cagex::Error);
  EXPECT_THROW(cagex::expand_sequence({(dir / "x_%d_%d.obj").string()}), cagex::Error);
}

// A bending sequence of a bumpy ellipsoid: S0 flat, frame k bent with
// radius decreasing with k.
std::vector<Eigen::MatrixX3d> bending(const cagex::SurfaceMesh& S0, int frames) {
  std::vector<Eigen::MatrixX3d> out;
  for (int k = 0; k < frames; ++k) out.push_back(cagex::test::bent(S0, 6.0 - 0.5 * k).V);
  return out;
}

cagex::PipelineParams small_params(cagex::CoordinateKind kind, bool optimize) {
  cagex::PipelineParams p;
  p.coords = kind;
  p.cage.kind = cagex::CageKind::Sphere42;
  p.align.mode = cagex::AlignMode::None;
  p.optimize = optimize;
  p.interpolation.frames = 0;
  // The global cage: a sequence decides its local cages on its furthest
  // frame, so its frames would not be their single poses' runs.
  p.local_cages.enabled = false;
  return p;
}

TEST(Sequence, EveryFrameEqualsARunOfThatPoseAlone) {
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(3);
  const cagex::SurfaceMesh T0 = cagex::test::quad_torus(24, 12, 0.8, 0.25);  // quads stay quads
  for (auto kind : {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green}) {
    SCOPED_TRACE(cagex::to_string(kind));
    const auto frames = bending(S0, 5);
    cagex::PipelineInputs in;
    in.s0 = S0;
    in.s1 = S0;
    in.s1.V = frames[0];
    in.s1_frames = frames;
    in.t0 = {T0};
    const cagex::PipelineParams params = small_params(kind, false);
    const cagex::PipelineResult r = cagex::run_pipeline(in, params);
    ASSERT_EQ(r.sequence.frames, 5);
    ASSERT_EQ(r.sequence.targets.size(), 1u);
    ASSERT_EQ(r.sequence.targets[0].frames.size(), 5u);
    EXPECT_GT(r.sequence.seconds_per_frame, 0.0);
    const double diag = cagex::bounding_box_diagonal(T0.V);
    for (int k = 0; k < 5; ++k) {
      cagex::PipelineInputs one;
      one.s0 = S0;
      one.s1 = S0;
      one.s1.V = frames[k];
      one.t0 = {T0};
      const cagex::PipelineResult alone = cagex::run_pipeline(one, params);
      // The same cage (built on S0 and T0 alone), the same fit: for MVC the
      // same frame up to round-off. For GC the Gauss-Newton fit is not
      // convex: started from the previous frame's cage it stops at a nearby
      // point of about the same residual (within 1 %).
      const bool mvc = kind == cagex::CoordinateKind::MeanValue;
      // Every frame is refined as the single pose is (refine is on by default).
      ASSERT_TRUE(alone.targets[0].refined);
      EXPECT_LT((r.sequence.targets[0].frames[k] - alone.targets[0].T_ref.V).cwiseAbs().maxCoeff(),
                (mvc ? 1e-10 : 2e-3) * diag)
          << "frame " << k;
      EXPECT_EQ(r.sequence.targets[0].refined_inverted_faces[k], alone.targets[0].refine.inverted_after);
      EXPECT_NEAR(r.sequence.fit_residual_relative[k], alone.fit.residual_relative,
                  mvc ? 1e-9 : 0.01 * alone.fit.residual_relative);
    }
    // The bending accelerates smoothly and the output follows it.
    const cagex::TemporalCoherence& tc = r.sequence.targets[0].coherence;
    EXPECT_GT(tc.source_acceleration_rms, 0.0);
    EXPECT_GT(tc.ratio, 0.0);
    EXPECT_LT(tc.ratio, 3.0);
  }
}

TEST(Sequence, WithoutPerFrameChecksTheFramesAreTheSameAndMarkedUnchecked) {
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(3);
  const cagex::SurfaceMesh T0 = cagex::test::quad_torus(24, 12, 0.8, 0.25);
  const auto frames = bending(S0, 4);
  cagex::PipelineInputs in;
  in.s0 = S0;
  in.s1 = S0;
  in.s1.V = frames[0];
  in.s1_frames = frames;
  in.t0 = {T0, S0};  // two targets: each gets its frames
  for (bool optimize : {false, true}) {
    cagex::PipelineParams checked = small_params(cagex::CoordinateKind::MeanValue, optimize);
    cagex::PipelineParams fast = checked;
    fast.sequence.check_frames = false;
    const cagex::PipelineResult a = cagex::run_pipeline(in, checked), b = cagex::run_pipeline(in, fast);
    ASSERT_EQ(b.sequence.targets.size(), 2u);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto &ta = a.sequence.targets[k], &tb = b.sequence.targets[k];
      ASSERT_EQ(tb.frames.size(), 4u);
      for (int f = 0; f < 4; ++f) EXPECT_EQ((ta.frames[f] - tb.frames[f]).cwiseAbs().maxCoeff(), 0.0);
      EXPECT_GE(ta.inverted_faces[3], 0);
      EXPECT_GE(tb.inverted_faces[0], 0);  // the first frame is the checked single pose
      EXPECT_EQ(tb.inverted_faces[3], -1);
    }
  }
}

TEST(Sequence, InBetweensFillTheGapsBetweenConsecutiveFrames) {
  TempDir dir("cagex-seq");
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(2);
  const cagex::SurfaceMesh T0 = cagex::test::quad_torus(16, 8, 0.8, 0.25);
  const auto frames = bending(S0, 3);
  cagex::PipelineInputs in;
  in.s0 = S0;
  in.s1 = S0;
  in.s1.V = frames[0];
  in.s1_frames = frames;
  in.t0 = {T0};
  cagex::PipelineParams p = small_params(cagex::CoordinateKind::MeanValue, false);
  p.interpolation.method = cagex::InterpolationMethod::Linear;
  p.sequence.inbetweens = 2;
  const cagex::PipelineResult r = cagex::run_pipeline(in, p);
  const auto& st = r.sequence.targets[0];
  ASSERT_EQ(st.frames.size(), 3u);
  ASSERT_EQ(st.output_frames.size(), 7u);  // 3 frames, 2 in-betweens in each of the 2 gaps
  for (int k = 0; k < 3; ++k) EXPECT_EQ((st.output_frames[3 * k] - st.frames[k]).cwiseAbs().maxCoeff(), 0.0);
  for (int k = 0; k < 2; ++k)
    for (int i = 1; i <= 2; ++i) {
      const Eigen::MatrixX3d expected = st.frames[k] + (i / 3.0) * (st.frames[k + 1] - st.frames[k]);
      EXPECT_LT((st.output_frames[3 * k + i] - expected).cwiseAbs().maxCoeff(), 1e-12) << k << " " << i;
    }
  // Written as the sequence's files, so the exports animate them too.
  p.out = dir / "run";
  const auto names = cagex::write_pipeline_outputs(p, r);
  EXPECT_TRUE(fs::exists(p.out / "sequence_006.obj"));
  EXPECT_FALSE(fs::exists(p.out / "sequence_007.obj"));
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(p.out / "metrics.json"));
  EXPECT_EQ(m["sequence"]["frames"], 3);
  EXPECT_EQ(m["sequence"]["output_frames"], 7);
}

TEST(Sequence, DetailOptimisationPerFrameReusesOneFactorisationAndStartsWarm) {
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(3);
  const cagex::SurfaceMesh T0 = cagex::test::bumpy_ellipsoid(3);
  const auto frames = bending(S0, 4);
  cagex::PipelineInputs in;
  in.s0 = S0;
  in.s1 = S0;
  in.s1.V = frames[0];
  in.s1_frames = frames;
  in.t0 = {T0};
  const cagex::PipelineParams params = small_params(cagex::CoordinateKind::MeanValue, true);
  const cagex::PipelineResult r = cagex::run_pipeline(in, params);
  const auto& st = r.sequence.targets[0];
  ASSERT_EQ(st.frames.size(), 4u);
  ASSERT_EQ(st.detail_iterations.size(), 4u);
  // The optimiser made once, fed Eq. 5's input (T_ref: the refinement is on
  // by default), is optimize_detail exactly.
  ASSERT_TRUE(r.targets[0].refined);
  const cagex::DetailOptimizer optimizer(T0, params.detail);
  const double diag = cagex::bounding_box_diagonal(T0.V);
  {
    const cagex::DetailResult a = optimizer.optimize(r.targets[0].T_ref.V);
    const cagex::DetailResult b = cagex::optimize_detail(T0, r.targets[0].T_ref.V, params.detail);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_LT((a.X - b.X).cwiseAbs().maxCoeff(), 1e-12 * diag);
    EXPECT_LT((st.frames[0] - b.X).cwiseAbs().maxCoeff(), 1e-12 * diag);
  }
  // Later frames: the Eq. 5 energy of the sequence's frame, warm-started
  // from the previous one, is no worse than a cold start's from its input
  // (T_ref).
  for (int k = 1; k < 4; ++k) {
    cagex::PipelineInputs one = in;
    one.s1.V = frames[k];
    one.s1_frames.clear();
    const cagex::PipelineResult alone = cagex::run_pipeline(one, params);
    const Eigen::MatrixX3d& T1 = alone.targets[0].transferred().V;
    const cagex::DetailResult cold = optimizer.optimize(T1);
    const cagex::DetailResult warm = optimizer.optimize(T1, st.frames[k]);  // its own answer: a fixed point
    EXPECT_LE(warm.energy.back(), cold.energy.back() * 1.02) << "frame " << k;
    EXPECT_LT((st.frames[k] - cold.X).cwiseAbs().maxCoeff(), 0.01 * diag) << "frame " << k;
  }
}

TEST(Sequence, TheFitterMadeOnceIsFitCage) {
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(3);
  cagex::CageOptions co;
  co.kind = cagex::CageKind::Sphere42;
  const cagex::Cage cage = cagex::build_cage({S0.V}, co);
  for (auto kind : {cagex::CoordinateKind::MeanValue, cagex::CoordinateKind::Green}) {
    const auto cs = cagex::compute_coordinates(kind, S0.V, cage);
    for (auto reg : {cagex::Regularizer::Linear, cagex::Regularizer::Smoothness, cagex::Regularizer::None}) {
      cagex::FitOptions fo;
      fo.regularizer = reg;
      const cagex::CageFitter fitter(cs, cage, S0.V, fo);
      for (const auto& S1 : bending(S0, 3)) {
        const cagex::FitResult a = fitter.fit(S1), b = cagex::fit_cage(cs, cage, S0.V, S1, fo);
        EXPECT_LT((a.deformed_cage_V - b.deformed_cage_V).cwiseAbs().maxCoeff(), 1e-12);
        EXPECT_EQ(a.rank, b.rank);
        EXPECT_DOUBLE_EQ(a.residual_relative, b.residual_relative);
        EXPECT_EQ(a.warnings, b.warnings);
      }
    }
  }
}

TEST(Sequence, CoherenceOfAMotionAndOfItsScaledCopyIsOne) {
  std::vector<Eigen::MatrixX3d> src, out, jitter;
  for (int k = 0; k < 6; ++k) {
    Eigen::MatrixX3d X(4, 3);
    const double t = 0.1 * k;
    X << 0, 0, 0, 1, t * t, 0, 0, 1, t, 1, 1, std::sin(t);
    src.push_back(X);
    out.push_back(3.0 * X);  // three times the size, three times the diagonal
    Eigen::MatrixX3d J = X;
    J(1, 2) += (k % 2 ? 0.05 : -0.05);  // a zig-zag the source does not have
    jitter.push_back(J);
  }
  const double d = cagex::bounding_box_diagonal(src[0]);
  const cagex::TemporalCoherence same = cagex::temporal_coherence(src, d, out, 3.0 * d);
  EXPECT_NEAR(same.ratio, 1.0, 1e-12);
  EXPECT_NEAR(same.max_frame_ratio, 1.0, 1e-12);
  const cagex::TemporalCoherence jittery = cagex::temporal_coherence(src, d, jitter, d);
  EXPECT_GT(jittery.ratio, 2.0);
  // Fewer than three frames have no acceleration.
  EXPECT_EQ(cagex::temporal_coherence({src[0], src[1]}, d, {out[0], out[1]}, d).ratio, 0.0);
  EXPECT_THROW(cagex::temporal_coherence(src, d, {out[0]}, d), cagex::Error);
}

TEST(Sequence, RunFolderHoldsT0AndEveryFrameAndMetricsDescribeTheSequence) {
  TempDir dir("cagex-seq");
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(2);
  const cagex::SurfaceMesh T0 = cagex::test::quad_torus(16, 8, 0.8, 0.25);
  cagex::write_mesh(dir / "S0.obj", S0);
  cagex::write_mesh(dir / "T0.obj", T0);
  const auto frames = bending(S0, 4);
  cagex::PipelineParams p = small_params(cagex::CoordinateKind::MeanValue, false);
  for (int k = 0; k < 4; ++k) {
    cagex::SurfaceMesh f = S0;
    f.V = frames[k];
    cagex::write_mesh(dir / ("s1_" + std::to_string(k) + ".obj"), f);
  }
  p.s0 = dir / "S0.obj";
  p.s1_frames = cagex::expand_sequence({(dir / "s1_%d.obj").string()});
  p.s1 = p.s1_frames.front();
  p.t0 = {dir / "T0.obj"};
  p.out = dir / "run";
  const cagex::PipelineInputs in = cagex::read_pipeline_inputs(p);
  ASSERT_EQ(in.s1_frames.size(), 4u);
  const cagex::PipelineResult r = cagex::run_pipeline(in, p);
  const auto written = cagex::write_pipeline_outputs(p, r);
  for (const char* name : {"T0.obj", "sequence_000.obj", "sequence_003.obj", "metrics.json"})
    EXPECT_TRUE(fs::exists(p.out / name)) << name;
  const cagex::SurfaceMesh f3 = cagex::read_mesh(p.out / "sequence_003.obj");
  EXPECT_TRUE(f3.same_faces(T0));  // quads stay quads
  EXPECT_TRUE(f3.is_quad_mesh());
  const nlohmann::json m = nlohmann::json::parse(std::ifstream(p.out / "metrics.json"));
  ASSERT_TRUE(m.contains("sequence"));
  EXPECT_EQ(m["sequence"]["frames"], 4);
  EXPECT_GT(m["sequence"]["seconds_per_frame"].get<double>(), 0.0);
  EXPECT_TRUE(m["sequence"]["temporal_coherence"].contains("ratio"));
  // Every frame refined (on by default): its folds before and after and its steps.
  const nlohmann::json& t = m["sequence"]["targets"][0];
  for (const char* key : {"transfer_inverted_faces", "refined_inverted_faces", "refine_iterations",
                          "refine_warm_started", "refine_seconds", "inverted_faces"})
    EXPECT_EQ(t[key].size(), 4u) << key;
  EXPECT_GT(t["refine_iterations"][3].get<int>(), 0);
  EXPECT_TRUE(t.contains("temporal_coherence_transfer"));
  EXPECT_TRUE(t.contains("refined_inverted_faces_sum"));
  for (const auto& w : m["warnings"]) EXPECT_EQ(w.get<std::string>().find("not applied"), std::string::npos) << w;
  // The project file keeps the sequence.
  const nlohmann::json pj = cagex::project_to_json(p, dir.path());
  ASSERT_TRUE(pj["s1"].is_array());
  const cagex::PipelineParams back = cagex::project_from_json(pj, dir.path());
  EXPECT_EQ(back.s1_frames, p.s1_frames);
  EXPECT_EQ(back.s1, p.s1);
}

TEST(Sequence, AFrameOfAnotherMeshIsRefusedNamingTheFile) {
  TempDir dir("cagex-seq");
  const cagex::SurfaceMesh S0 = cagex::test::bumpy_ellipsoid(2);
  cagex::write_mesh(dir / "S0.obj", S0);
  cagex::write_mesh(dir / "bad.obj", cagex::test::bumpy_ellipsoid(1));
  cagex::PipelineParams p;
  p.s0 = dir / "S0.obj";
  p.s1 = dir / "S0.obj";
  p.s1_frames = {dir / "S0.obj", dir / "bad.obj"};
  p.t0 = {dir / "S0.obj"};
  try {
    cagex::read_pipeline_inputs(p);
    FAIL();
  } catch (const cagex::Error& e) {
    EXPECT_EQ(e.kind(), cagex::ErrorKind::Mismatch);
    EXPECT_NE(std::string(e.what()).find("bad.obj (frame 1 of S1)"), std::string::npos) << e.what();
  }
}

}  // namespace
