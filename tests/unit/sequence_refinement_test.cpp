// Issue 15 for source sequences: every frame refined with one
// factorisation per target (ShapeRefiner) and Eq. 5 run from the refined
// frame, on a shared motion whose transfers fold faces; frame 0 is the
// single-pose run of its pose.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/sequence.h"
#include "cagex/shape/detail_optimization.h"
#include "cagex/shape/refinement.h"
#include "test_support.h"

namespace {
bool same_bits(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

// Issue 15 for sequences: the horse gallop onto the camel, three frames
// whose transfers fold faces (the cage's failure case, paper Fig. 18).
TEST(SequenceRefinement, EveryFrameIsRefinedWithOneFactorisationAndFrameZeroIsTheSinglePose) {
  CAGEX_REQUIRE_SHARED(horse, "sumner/horse/horse-reference.obj");
  CAGEX_REQUIRE_SHARED(camel, "sumner/camel/camel-reference.obj");
  CAGEX_REQUIRE_SHARED(gallop, "horse-gallop/horse-gallop-0021.obj");
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(horse);
  in.t0 = {cagex::read_mesh(camel)};
  for (int k : {21, 22, 23}) {
    char name[64];
    std::snprintf(name, sizeof name, "horse-gallop/horse-gallop-%04d.obj", k);
    in.s1_frames.push_back(cagex::read_mesh(cagex::test::shared_data_dir() / name).V);
  }
  in.s1 = in.s0;
  in.s1.V = in.s1_frames[0];
  cagex::PipelineParams params;
  params.interpolation.frames = 0;
  // The global cage: a sequence decides its local cages on its furthest
  // frame, so its frames would not be their single poses' runs.
  params.local_cages.enabled = false;
  params.optimize = false;
  const cagex::SurfaceMesh& T0 = in.t0[0];

  // The transfers alone (no refinement) and the refined sequence.
  cagex::PipelineParams plain = params;
  plain.refine = false;
  const cagex::PipelineResult t1 = cagex::run_pipeline(in, plain);
  const cagex::PipelineResult r = cagex::run_pipeline(in, params);
  const cagex::SequenceTarget& st = r.sequence.targets[0];
  ASSERT_EQ(st.frames.size(), 3u);
  ASSERT_EQ(st.refine_iterations.size(), 3u);
  ASSERT_EQ(st.refined_inverted_faces.size(), 3u);
  ASSERT_EQ(st.transfer_inverted_faces.size(), 3u);
  for (const auto& w : r.warnings()) EXPECT_EQ(w.find("not applied to a source sequence"), std::string::npos) << w;
  int folded_frames = 0;
  for (int f = 0; f < 3; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    // The frame is refine_shape of its transfer, to the bit (one refiner, one factorisation).
    const cagex::RefineResult alone = cagex::refine_shape(T0, t1.sequence.targets[0].frames[f], params.refinement);
    EXPECT_TRUE(same_bits(st.frames[f], alone.X));
    EXPECT_EQ(st.refine_iterations[f], alone.iterations);
    EXPECT_GT(st.refine_iterations[f], 0);
    EXPECT_EQ(st.transfer_inverted_faces[f], t1.sequence.targets[0].inverted_faces[f]);
    EXPECT_EQ(st.refined_inverted_faces[f], alone.inverted_after);
    EXPECT_EQ(st.inverted_faces[f], alone.inverted_after);  // the output is T_ref
    if (st.transfer_inverted_faces[f] > 0) {
      ++folded_frames;
      EXPECT_LT(st.refined_inverted_faces[f], st.transfer_inverted_faces[f]);
    }
  }
  EXPECT_GT(folded_frames, 0) << "no frame of the transfer folds: the test shows nothing";

  // With Eq. 5 (from the refined frame): frame 0 is the single-pose run of
  // S1 = frame 0, T_ref and T_op to the bit.
  params.optimize = true;
  const cagex::PipelineResult seq = cagex::run_pipeline(in, params);
  cagex::PipelineInputs one = in;
  one.s1_frames.clear();
  const cagex::PipelineResult single = cagex::run_pipeline(one, params);
  ASSERT_TRUE(single.targets[0].refined && single.targets[0].optimized);
  EXPECT_TRUE(same_bits(seq.targets[0].T_ref.V, single.targets[0].T_ref.V));
  EXPECT_TRUE(same_bits(seq.sequence.targets[0].frames[0], single.targets[0].T_op.V));
  EXPECT_EQ(seq.sequence.targets[0].refined_inverted_faces[0], single.targets[0].refine.inverted_after);
  EXPECT_EQ(seq.sequence.targets[0].inverted_faces[0], single.targets[0].T_op_inverted_faces);
  EXPECT_EQ(seq.sequence.targets[0].detail_iterations.size(), 3u);
  // Eq. 5 runs from T_ref: frame 1's T_op is Eq. 5 of frame 1's refinement
  // (warm-started, so compared by value: the same fixed point).
  const cagex::DetailResult cold = cagex::optimize_detail(T0, r.sequence.targets[0].frames[1], params.detail);
  EXPECT_LT((seq.sequence.targets[0].frames[1] - cold.X).cwiseAbs().maxCoeff(),
            0.01 * cagex::bounding_box_diagonal(T0.V));
}

}  // namespace
