// Issue 15: on the bundled example (quadruped -> longneck, the project's own
// models) the refinement keeps the legs' thickness: the area change
// log2(area of T_op / area of T0) of every leg face lies within +-0.5 (the
// linear cage map alone flattened the forward front leg to -1.3), with the
// global cage (MVC and GC) and with the local cages (the default, MVC 6
// parts / blend 0.03 / margin 1, and the gradient blend). With the local
// cages one face at the right elbow, where two leg boxes blend (T1 -1.32:
// the linear blend of two motions shrinks a joint, linear blend skinning's
// collapse), stayed at -0.93 after the ARAP steps; the refinement's area
// repair brings it inside. Eq. 5's area guard keeps Eq. 5 from thinning the
// faces around it again (without the guard Eq. 5 pushes more faces out than
// T_ref has). The known answer itself, made by linear blend skinning, has 5
// leg faces outside +-0.5 (the lowest -0.73). Leg faces are those whose
// vertices all have their largest skinning weight on a leg joint below the
// shoulder or hip (examples.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <utility>

#include "cagex/examples.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/quality/distortion.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;

bool is_leg_joint(const std::string& name) {
  for (const char* prefix : {"elbow", "fetlock", "hoof_front", "stifle", "hock", "hoof_hind"})
    if (name.rfind(prefix, 0) == 0) return true;
  return false;
}

TEST(ExampleLegs, DefaultPipelineKeepsTheLegsThickness) {
  const fs::path ex = cagex::test::source_dir() / "resources/examples";
  if (!fs::exists(ex / "quadruped-rest.obj")) GTEST_SKIP() << "no examples in " << ex;
  cagex::PipelineInputs in;
  in.s0 = cagex::read_mesh(ex / "quadruped-rest.obj");
  in.s1 = cagex::read_mesh(ex / "quadruped-gallop.obj");
  in.t0 = {cagex::read_mesh(ex / "longneck-rest.obj")};
  const cagex::examples::CreatureSpec spec = cagex::examples::longneck_spec();
  const Eigen::MatrixXd W = cagex::examples::skinning_weights(spec, in.t0[0]);
  ASSERT_EQ(W.rows(), in.t0[0].num_vertices());
  std::vector<char> leg(static_cast<std::size_t>(W.rows()));
  for (Eigen::Index v = 0; v < W.rows(); ++v) {
    Eigen::Index j = 0;
    W.row(v).maxCoeff(&j);
    leg[static_cast<std::size_t>(v)] = is_leg_joint(spec.skeleton.joints[static_cast<std::size_t>(j)].name);
  }
  in.references = {cagex::read_mesh(ex / "longneck-gallop-reference.obj")};
  auto leg_stats = [&](const cagex::SurfaceMesh& mesh) {
    const Eigen::VectorXd a = cagex::face_area_log2_ratio(in.t0[0], mesh);
    struct {
      double lo = 0, hi = 0;
      int faces = 0, outside = 0;
    } st;
    for (int f = 0; f < in.t0[0].num_faces(); ++f) {
      bool all = true;
      for (int v : in.t0[0].face(f)) all = all && leg[static_cast<std::size_t>(v)];
      if (!all) continue;
      ++st.faces;
      st.lo = std::min(st.lo, a(f));
      st.hi = std::max(st.hi, a(f));
      if (std::abs(a(f)) > 0.5) ++st.outside;
    }
    return st;
  };
  const auto answer = leg_stats(in.references[0]);
  std::printf("the known answer: %d leg faces, log2 area ratio %.3f .. %.3f, %d outside +-0.5\n", answer.faces,
              answer.lo, answer.hi, answer.outside);
  using K = cagex::CoordinateKind;
  struct Case {
    K kind;
    bool local;
    double anchor;
  };
  // The default without Eq. 5's area guard: Eq. 5 pushes faces out that
  // T_ref has inside.
  {
    cagex::PipelineParams params;
    params.interpolation.frames = 0;
    params.detail.area_guard = 0;
    const cagex::PipelineResult r = cagex::run_pipeline(in, params);
    const auto st = leg_stats(r.targets[0].result());
    const auto ref = leg_stats(r.targets[0].T_ref);
    std::printf("mvc local cages, no area guard T_op: %d outside +-0.5 (T_ref %d), lowest %.3f\n", st.outside,
                ref.outside, st.lo);
    EXPECT_GT(st.outside, ref.outside);
  }
  for (const Case& cs : {Case{K::MeanValue, false, 0.0}, Case{K::Green, false, 0.0}, Case{K::MeanValue, true, 0.0},
                         Case{K::MeanValue, true, 0.2}}) {
    const K kind = cs.kind;
    const bool local = cs.local;
    cagex::PipelineParams params;  // the defaults
    params.coords = kind;
    params.local_cages.enabled = local;
    params.local_cages.anchor = cs.anchor;
    params.interpolation.frames = 0;
    const cagex::PipelineResult r = cagex::run_pipeline(in, params);
    const cagex::TargetResult& t = r.targets[0];
    struct Row {
      const char* name;
      const cagex::SurfaceMesh* mesh;
    };
    for (const Row& row : {Row{"T1", &t.T1}, Row{"T_op", &t.result()}}) {
      const auto st = leg_stats(*row.mesh);
      std::printf("%s%s%s %s: %d leg faces, log2 area ratio %.3f .. %.3f, %d outside +-0.5; error %.4f\n",
                  cagex::to_string(kind), local ? " local cages" : "", cs.anchor > 0 ? " gradient blend" : "",
                  row.name, st.faces, st.lo, st.hi, st.outside,
                  row.mesh == &t.T1 ? t.error->rms : t.error_optimized->rms);
      ASSERT_GT(st.faces, 200);
      if (row.mesh != &t.result()) continue;
      // The goal, every case.
      EXPECT_EQ(st.outside, 0) << cagex::to_string(kind) << (local ? " local cages" : "");
      EXPECT_GE(st.lo, -0.5) << cagex::to_string(kind) << (local ? " local cages" : "");
      EXPECT_LE(st.hi, 0.5) << cagex::to_string(kind) << (local ? " local cages" : "");
    }
  }
}

}  // namespace
