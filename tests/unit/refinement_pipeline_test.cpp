// The refinement through the whole run on a shared pair (horse -> camel,
// pose 01, whose answer camel-01 is known): it lowers the error of T1, leaves
// no inverted faces, and the metrics carry its report. Skipped when the
// shared meshes are absent.
#include <gtest/gtest.h>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "test_support.h"

namespace cagex {
namespace {

TEST(RefinementPipeline, LowersTheErrorOnHorseToCamel) {
  CAGEX_REQUIRE_SHARED(dir, "sumner");
  CAGEX_REQUIRE_SHARED(answer, "sumner/camel/camel-01.obj");
  PipelineInputs in;
  in.s0 = read_mesh(dir / "horse/horse-reference.obj");
  in.s1 = read_mesh(dir / "horse/horse-01.obj");
  in.t0 = {read_mesh(dir / "camel/camel-reference.obj")};
  in.references = {read_mesh(answer)};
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
  for (std::size_t i = 1; i < t.refine.energy.size(); ++i) EXPECT_LE(t.refine.energy[i], t.refine.energy[i - 1]);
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

}  // namespace
}  // namespace cagex
