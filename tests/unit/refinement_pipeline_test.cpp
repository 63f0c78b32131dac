// The refinement through the whole run on a shared pair (horse -> camel,
// pose 01, whose answer camel-01 is known): it lowers the error of T1, leaves
// no inverted faces, and the metrics carry its report; the detail stage's
// area guard. Skipped when the shared meshes are absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "cagex/quality/distortion.h"
#include "test_support.h"

namespace cagex {
namespace {

// Horse -> camel pose 01 with its known answer.
PipelineInputs horse_to_camel(const std::filesystem::path& dir, const std::filesystem::path& answer) {
  PipelineInputs in;
  in.s0 = read_mesh(dir / "horse/horse-reference.obj");
  in.s1 = read_mesh(dir / "horse/horse-01.obj");
  in.t0 = {read_mesh(dir / "camel/camel-reference.obj")};
  in.references = {read_mesh(answer)};
  return in;
}

TEST(RefinementPipeline, LowersTheErrorOnHorseToCamel) {
  CAGEX_REQUIRE_SHARED(dir, "sumner");
  CAGEX_REQUIRE_SHARED(answer, "sumner/camel/camel-01.obj");
  const PipelineInputs in = horse_to_camel(dir, answer);
  PipelineParams params;
  params.optimize = false;
  params.interpolation.frames = 0;
  // The global cage's T1 (with the default local cages this pose's Eq. 5
  // folds no face, so the revert below would not happen).
  params.local_cages.enabled = false;
  ASSERT_TRUE(params.refine);  // on by default
  const PipelineResult r = run_pipeline(in, params);
  const TargetResult& t = r.targets[0];
  ASSERT_TRUE(t.refined && t.error && t.error_refined);
  EXPECT_LT(t.error_refined->rms, 0.95 * t.error->rms);
  EXPECT_EQ(t.refine.inverted_after, 0);
  EXPECT_EQ(&t.result(), &t.T_ref);
  for (std::size_t i = 1; i < t.refine.energy.size(); ++i)
    EXPECT_LE(t.refine.energy[i], t.refine.energy[i - 1]);
  const nlohmann::json m = metrics_json(params, r);
  EXPECT_EQ(m["targets"][0]["refine"]["inverted_faces_after"], 0);
  EXPECT_DOUBLE_EQ(m["targets"][0]["reference_refined"]["rms"].get<double>(), t.error_refined->rms);
  EXPECT_TRUE(m.contains("refine"));
  // Issue 12: T1's folds (this pose has some) are not the result's: the
  // warnings leave them out once the refinement has repaired them, the
  // metrics keep the count.
  auto mentions = [](const std::vector<std::string>& ws, const std::string& what) {
    for (const auto& w : ws)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  ASSERT_GT(t.check.inverted_faces, 0);
  ASSERT_FALSE(t.check.fold_warnings.empty());
  EXPECT_FALSE(mentions(r.warnings(), "faces of T1 are inverted"));
  EXPECT_FALSE(mentions(r.warnings(), "intersects itself"));
  EXPECT_GT(m["targets"][0]["inverted_faces"].get<int>(), 0);
  // Without the refinement T1 is the result, and the warning is there.
  PipelineParams plain = params;
  plain.refine = false;
  const PipelineResult r1 = run_pipeline(in, plain);
  EXPECT_TRUE(mentions(r1.warnings(), "faces of T1 are inverted"));
  // With Eq. 5 on top, the detail optimisation starts from T_ref.
  params.optimize = true;
  const PipelineResult both = run_pipeline(in, params);
  ASSERT_TRUE(both.targets[0].error_optimized);
  EXPECT_LT(both.targets[0].error_optimized->rms, t.error->rms);
  // Eq. 5 folded one face of the fold-free T_ref here; the input's positions
  // are put back around it, so the final result has no fold either, and the
  // error stays that of Eq. 5 (within 1e-5 of T_ref's).
  EXPECT_EQ(both.targets[0].T_op_inverted_faces, 0);
  EXPECT_GT(both.targets[0].detail.reverted_vertices, 0);
  EXPECT_FALSE(mentions(both.warnings(), "faces of T_op are inverted"));
  EXPECT_NEAR(both.targets[0].error_optimized->rms, t.error_refined->rms, 1e-5);
}

// Eq. 5 pushes hundreds of faces of T_ref out of log2 area change +-0.5 on
// this pose (305 with the defaults); the detail stage's guard puts T_ref's
// positions back around them, so T_op has no more faces out of the band
// than T_ref, at no cost in error.
TEST(RefinementPipeline, TheAreaGuardKeepsEq5FromThinningFaces) {
  CAGEX_REQUIRE_SHARED(dir, "sumner");
  CAGEX_REQUIRE_SHARED(answer, "sumner/camel/camel-01.obj");
  const PipelineInputs in = horse_to_camel(dir, answer);
  PipelineParams params;
  params.interpolation.frames = 0;
  ASSERT_EQ(params.detail.area_guard, 0.5);  // the default
  const PipelineResult guarded = run_pipeline(in, params);
  params.detail.area_guard = 0;
  const PipelineResult plain = run_pipeline(in, params);
  const SurfaceMesh& T0 = in.t0[0];
  auto outside = [&](const SurfaceMesh& X) {
    const Eigen::VectorXd a = face_area_log2_ratio(T0, X);
    return static_cast<int>((a.array().abs() > 0.5).count());
  };
  const TargetResult& g = guarded.targets[0];
  const TargetResult& p = plain.targets[0];
  const int ref = outside(g.T_ref);
  std::printf(
      "faces out of +-0.5: T_ref %d, T_op %d without the guard, %d with it (%d guarded, %d "
      "vertices put back)\n",
      ref, outside(p.T_op), outside(g.T_op), g.detail.guarded_faces, g.detail.reverted_vertices);
  EXPECT_GT(outside(p.T_op), 2 * ref);
  EXPECT_LE(outside(g.T_op), ref);
  EXPECT_GT(g.detail.guarded_faces, 100);
  EXPECT_GE(g.detail.reverted_vertices, g.detail.guarded_faces / 2);
  EXPECT_EQ(p.detail.guarded_faces, 0);
  EXPECT_EQ(g.T_op_inverted_faces, 0);
  EXPECT_NEAR(g.error_optimized->rms, p.error_optimized->rms, 1e-4);
  EXPECT_EQ(metrics_json(PipelineParams{}, guarded)["targets"][0]["optimize"]["area_guarded_faces"]
                .get<int>(),
            g.detail.guarded_faces);
}

}  // namespace
}  // namespace cagex
