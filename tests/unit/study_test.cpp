// Studies (study.h) on the bundled example: the shared stages give the same
// results as separate runs bit for bit, the cache computes each stage once,
// the ranking follows its rule, the cross-validation holds its fold out,
// and a bad axis value is one error naming it.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "cagex/mesh/error.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/study.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using namespace cagex;

PipelineInputs example_inputs(bool with_reference = true) {
  const fs::path ex = cagex::test::source_dir() / "resources/examples";
  PipelineInputs in;
  in.s0 = read_mesh(ex / "quadruped-rest.obj");
  in.s1 = read_mesh(ex / "quadruped-gallop.obj");
  in.t0 = {read_mesh(ex / "longneck-rest.obj")};
  if (with_reference) in.references = {read_mesh(ex / "longneck-gallop-reference.obj")};
  return in;
}

PipelineParams fast_base() {
  PipelineParams p;
  p.interpolation.frames = 0;  // the path does not depend on what is shared; it only costs time here
  return p;
}

const StudyCache::Count* count_of(const StudyCache& cache, const std::string& stage) {
  for (const auto& c : cache.counts())
    if (c.stage == stage) return &c;
  return nullptr;
}

TEST(Study, SharedStagesGiveSeparateRunsResultsBitForBit) {
  const PipelineInputs in = example_inputs();
  StudyAxes axes;
  axes.coords = {"mvc", "gc"};
  axes.cage = {"box", "joint:20"};
  axes.regularizer = {"smoothness"};
  axes.regularize = {"0.1", "0.3"};
  const std::vector<StudyConfig> configs = study_configurations(fast_base(), axes);
  ASSERT_EQ(configs.size(), 8u);
  StudyCache cache;
  int compared = 0;
  for (const StudyConfig& c : configs) {
    const PipelineResult shared = run_pipeline(in, c.params, cache);
    const PipelineResult alone = run_pipeline(in, c.params);
    ASSERT_EQ(shared.targets.size(), 1u);
    // Exact equality: the same functions on the same inputs.
    EXPECT_TRUE(shared.targets[0].T1.V == alone.targets[0].T1.V) << c.label;
    EXPECT_TRUE(shared.targets[0].T_ref.V == alone.targets[0].T_ref.V) << c.label;
    EXPECT_TRUE(shared.targets[0].T_op.V == alone.targets[0].T_op.V) << c.label;
    EXPECT_TRUE(shared.deformed_cage_V == alone.deformed_cage_V) << c.label;
    EXPECT_EQ(shared.targets[0].check.inverted_faces, alone.targets[0].check.inverted_faces);
    EXPECT_EQ(shared.targets[0].error->rms, alone.targets[0].error->rms);
    ++compared;
  }
  EXPECT_EQ(compared, 8);
  // Alignment once, each cage once, each (cage, kind) once for S0 and T0, the
  // detail factorisation of T0 once.
  ASSERT_NE(count_of(cache, "align"), nullptr);
  EXPECT_EQ(count_of(cache, "align")->computed, 1);
  EXPECT_EQ(count_of(cache, "align")->reused, 7);
  EXPECT_EQ(count_of(cache, "cage")->computed, 2);
  EXPECT_EQ(count_of(cache, "coordinates")->computed, 2 * 2 * 2);
  EXPECT_EQ(count_of(cache, "coordinates")->reused, 8 * 2 - 8);
  EXPECT_EQ(count_of(cache, "detail_factorisation")->computed, 1);
  EXPECT_EQ(count_of(cache, "detail_factorisation")->reused, 7);
}

TEST(Study, RankingFollowsTheRule) {
  const PipelineInputs in = example_inputs();
  StudyAxes axes;
  axes.coords = {"mvc", "gc"};
  axes.cage = {"box", "icosahedron", "joint:20"};
  axes.regularizer = {"linear"};
  axes.regularize = {"0.1"};
  PipelineParams base = fast_base();
  base.refine = false;
  base.optimize = false;
  const auto configs = study_configurations(base, axes);
  StudyCache cache;
  StudyOptions options;
  int seen = 0;
  options.on_result = [&](const StudyEntry& e, const PipelineResult& r) {
    // The measures are the run's own numbers.
    EXPECT_EQ(e.measures.inverted_faces, r.targets[0].check.inverted_faces);
    EXPECT_EQ(e.measures.deformed_cage_self_intersections, r.targets[0].check.deformed_cage_self_intersections);
    EXPECT_EQ(e.measures.cage_vertices, r.cage.num_vertices());
    EXPECT_EQ(*e.measures.error_rms, r.targets[0].error->rms);
    EXPECT_EQ(*e.measures.error_rms_offset_removed, r.targets[0].error->rms_offset_removed);
    EXPECT_EQ(e.measures.fit_residual_relative, r.fit.residual_relative);
    EXPECT_GT(e.measures.conformal_distortion_mean, 1.0);
    ++seen;
  };
  const StudyResult res = run_study(in, configs, options, cache);
  EXPECT_EQ(seen, 6);
  // 3 cages x 2 kinds x (S0, T0), nothing reused (the cross-validation's own
  // look-up of S0's coordinates is not counted).
  EXPECT_EQ(count_of(cache, "coordinates")->computed, 12);
  EXPECT_EQ(count_of(cache, "coordinates")->reused, 0);
  EXPECT_EQ(count_of(cache, "cage")->computed, 3);
  EXPECT_EQ(count_of(cache, "cage")->reused, 3);
  ASSERT_EQ(res.ranked.size(), 6u);
  EXPECT_TRUE(res.with_reference);
  for (std::size_t i = 0; i + 1 < res.ranked.size(); ++i) {
    const StudyMeasures& a = res.ranked[i].measures;
    const StudyMeasures& b = res.ranked[i + 1].measures;
    EXPECT_EQ(res.ranked[i].rank, static_cast<int>(i + 1));
    EXPECT_LE(a.problems(), b.problems());
    if (a.problems() == b.problems()) {
      // With a reference: the error with the mean offset removed.
      EXPECT_LE(*a.error_rms_offset_removed, *b.error_rms_offset_removed);
    }
  }
  // The sentence names the winner's axis values and says why.
  const StudyConfig& best = res.ranked.front().config;
  EXPECT_NE(res.recommendation.find("Use " + best.coords + " with " + best.cage + " and linear 0.1"),
            std::string::npos)
      << res.recommendation;
  EXPECT_NE(res.recommendation.find("lowest error to the reference with the mean offset removed"), std::string::npos)
      << res.recommendation;
  // Without the reference's errors the rule ranks by the cross-validated residual.
  ASSERT_TRUE(res.without_reference.has_value());
  const StudyMeasures& blind = res.without_reference->measures;
  for (const StudyEntry& e : res.ranked) {
    EXPECT_LE(blind.problems(), e.measures.problems());
    if (e.measures.problems() == blind.problems()) {
      EXPECT_LE(blind.cv_residual_relative, e.measures.cv_residual_relative);
    }
  }
  ASSERT_TRUE(res.lowest_error.has_value());
  for (const StudyEntry& e : res.ranked)
    EXPECT_LE(*res.lowest_error->measures.error_rms_offset_removed, *e.measures.error_rms_offset_removed);
  // What the raw RMS error would rank first, for the report's comparison.
  ASSERT_TRUE(res.by_raw_error.has_value());
  for (const StudyEntry& e : res.ranked)
    if (e.measures.problems() == res.by_raw_error->measures.problems()) {
      EXPECT_LE(*res.by_raw_error->measures.error_rms, *e.measures.error_rms);
    }
  const nlohmann::json j = study_json(res);
  EXPECT_EQ(j["configurations"].size(), 6u);
  EXPECT_EQ(j["configurations"][0]["name"], best.name);
  EXPECT_EQ(j["ranked_by"], "error_rms_offset_removed");
  EXPECT_EQ(j["failed"], 0);
}

TEST(Study, WithoutReferenceRanksByCrossValidatedResidual) {
  std::vector<StudyEntry> e(3);
  e[0].config.name = "a";
  e[0].measures.cv_residual_relative = 0.03;
  e[1].config.name = "b";
  e[1].measures.cv_residual_relative = 0.01;
  e[1].measures.inverted_faces = 2;  // a problem: ranks after every clean one
  e[2].config.name = "c";
  e[2].measures.cv_residual_relative = 0.02;
  const auto r = rank_study(e);
  EXPECT_EQ(r[0].config.name, "c");
  EXPECT_EQ(r[1].config.name, "a");
  EXPECT_EQ(r[2].config.name, "b");
  EXPECT_NE(study_recommendation(r).find("cross-validated fit residual"), std::string::npos);
}

TEST(Study, CrossValidationHoldsOutEachFold) {
  const PipelineInputs in = example_inputs(false);
  CageOptions co;
  co.kind = CageKind::Joint;
  co.vertex_budget = 20;
  const Cage cage = build_cage({in.s0.V, in.t0[0].V}, co);
  const CageCoordinates cs = compute_coordinates(CoordinateKind::MeanValue, in.s0.V, cage);
  const std::vector<int> fold = spatial_folds(in.s0.V, 5);
  ASSERT_EQ(fold.size(), static_cast<std::size_t>(in.s0.num_vertices()));
  std::vector<int> size(5, 0);
  for (int f : fold) {
    ASSERT_GE(f, 0);
    ASSERT_LT(f, 5);
    ++size[f];
  }
  for (int s : size) EXPECT_GT(s, in.s0.num_vertices() / 20);  // every fold holds out a real part
  FitOptions fo;
  const CrossValidation cv = cross_validate_fit(cs, cage, in.s0.V, in.s1.V, fo, fold);
  ASSERT_EQ(cv.folds, 5);
  EXPECT_EQ(cv.fold_size, size);
  // Held-out points are predicted, not fitted: worse than the in-sample fit.
  const FitResult full = fit_cage(cs, cage, in.s0.V, in.s1.V, fo);
  EXPECT_GT(cv.residual_relative, full.residual_relative);
  // Moving S1 at fold 0's vertices leaves fold 0's cage exactly as it was
  // (those vertices were not in its fit) and changes its held-out residual;
  // the other folds, which fitted them, change.
  Eigen::MatrixX3d S1 = in.s1.V;
  for (int i = 0; i < S1.rows(); ++i)
    if (fold[i] == 0) S1(i, 1) += 0.05;
  const CrossValidation moved = cross_validate_fit(cs, cage, in.s0.V, S1, fo, fold);
  EXPECT_TRUE(moved.fold_cages[0] == cv.fold_cages[0]);
  EXPECT_NE(moved.fold_residual_relative[0], cv.fold_residual_relative[0]);
  for (int f = 1; f < 5; ++f) EXPECT_FALSE(moved.fold_cages[f] == cv.fold_cages[f]) << "fold " << f;
  EXPECT_THROW(spatial_folds(in.s0.V, 1), Error);
}

StudyEntry measured(const std::string& name, double raw, double offset_removed, int folded = 0) {
  StudyEntry e;
  e.config.name = name;
  e.config.label = name;
  e.config.coords = "mvc";
  e.config.cage = "box";
  e.config.regularizer = "linear";
  e.config.regularize = "0.1";
  e.measures.cv_residual_relative = 0.01;
  e.measures.error_rms = raw;
  e.measures.error_rms_offset_removed = offset_removed;
  e.measures.inverted_faces = folded;
  return e;
}

TEST(Study, WithReferenceRanksByTheErrorWithTheMeanOffsetRemoved) {
  // "a" has the lowest raw error only because its translation happens to
  // match the reference's; "b" makes the better shape. cat -> lion is like
  // this (BENCHMARKS.md "Studies": raw 0.185-0.216 against about 0.05-0.06).
  std::vector<StudyEntry> e = {measured("a", 0.150, 0.070), measured("b", 0.160, 0.050),
                               measured("c", 0.170, 0.050), measured("d", 0.100, 0.010, 3)};
  const StudyResult r = rank_study_result(e, 5);
  ASSERT_EQ(r.ranked.size(), 4u);
  EXPECT_EQ(r.ranked[0].config.name, "b");  // offset removed 0.050, raw breaks the tie with c
  EXPECT_EQ(r.ranked[1].config.name, "c");
  EXPECT_EQ(r.ranked[2].config.name, "a");
  EXPECT_EQ(r.ranked[3].config.name, "d");  // folds faces: after every clean one
  EXPECT_TRUE(r.with_reference);
  ASSERT_TRUE(r.by_raw_error.has_value());
  EXPECT_EQ(r.by_raw_error->config.name, "a");  // what ranking by the raw RMS error would pick
  EXPECT_EQ(r.by_raw_error->rank, 3);
  ASSERT_TRUE(r.lowest_error.has_value());
  EXPECT_EQ(r.lowest_error->config.name, "d");  // lowest of the grid, problems or not
  EXPECT_NE(r.recommendation.find("Use mvc with box and linear 0.1: lowest error to the reference with the mean "
                                  "offset removed (0.05 of the reference's diagonal; 0.16 with the offset)"),
            std::string::npos)
      << r.recommendation;
  const nlohmann::json j = study_json(r);
  EXPECT_EQ(j["ranked_by"], "error_rms_offset_removed");
  EXPECT_EQ(j["by_raw_error"]["name"], "a");
  EXPECT_EQ(j["configurations"][0]["error_rms_offset_removed"], 0.050);
  EXPECT_EQ(j["configurations"][0]["error_rms"], 0.160);
  // Without a reference on every configuration, the cross-validated residual ranks.
  e[1].measures.error_rms.reset();
  e[1].measures.error_rms_offset_removed.reset();
  EXPECT_FALSE(rank_study_result(e, 5).with_reference);
}

TEST(Study, AFailingConfigurationIsRecordedAndTheOthersRun) {
  // Harmonic coordinates at the finest resolution the table allows would take
  // about 1.1e7 tetrahedra in the box cage, over the 2e6 limit: hc fails, every
  // time, before meshing; mvc runs.
  const PipelineInputs in = example_inputs();
  StudyAxes axes;
  axes.coords = {"hc", "mvc"};
  axes.cage = {"box"};
  axes.regularizer = {"linear"};
  axes.regularize = {"0.1", "0.3"};
  PipelineParams base = fast_base();
  base.refine = false;
  base.optimize = false;
  base.coord_options.harmonic_resolution = 0.005;
  const auto configs = study_configurations(base, axes);
  ASSERT_EQ(configs.size(), 4u);
  ASSERT_EQ(configs[0].coords, "hc");
  StudyCache cache;
  StudyOptions options;
  std::vector<std::string> results, failures;
  options.on_result = [&](const StudyEntry& e, const PipelineResult&) {
    results.push_back(e.config.name);
    // A failure after the run (e.g. its folder cannot be written) fails that configuration too.
    if (e.config.regularize == "0.3") throw Error(ErrorKind::IoError, "runs/x: cannot write");
  };
  options.on_failure = [&](const StudyEntry& e) { failures.push_back(e.config.name); };
  const StudyResult res = run_study(in, configs, options, cache);
  EXPECT_EQ(results, (std::vector<std::string>{"mvc_box_linear_0.1", "mvc_box_linear_0.3"}));
  EXPECT_EQ(failures, (std::vector<std::string>{"hc_box_linear_0.1", "hc_box_linear_0.3", "mvc_box_linear_0.3"}));
  EXPECT_EQ(res.failed, 3);
  ASSERT_EQ(res.ranked.size(), 4u);
  // The one that ran is first; the failed ones follow in the grid's order, each with its one line.
  EXPECT_EQ(res.ranked[0].config.name, "mvc_box_linear_0.1");
  EXPECT_FALSE(res.ranked[0].failed());
  EXPECT_GT(res.ranked[0].measures.cv_residual_relative, 0.0);
  EXPECT_EQ(res.ranked[1].config.name, "hc_box_linear_0.1");
  EXPECT_EQ(res.ranked[2].config.name, "hc_box_linear_0.3");
  EXPECT_EQ(res.ranked[3].config.name, "mvc_box_linear_0.3");
  for (int i = 1; i < 4; ++i) {
    EXPECT_TRUE(res.ranked[i].failed());
    EXPECT_EQ(res.ranked[i].rank, i + 1);
    EXPECT_EQ(res.ranked[i].error.find('\n'), std::string::npos);
  }
  EXPECT_NE(res.ranked[1].error.find("harmonic_resolution"), std::string::npos) << res.ranked[1].error;
  EXPECT_NE(res.ranked[1].error.find("tetrahedra"), std::string::npos) << res.ranked[1].error;
  EXPECT_EQ(res.ranked[3].error, "runs/x: cannot write");
  EXPECT_NE(res.recommendation.find("Use mvc with box and linear 0.1"), std::string::npos) << res.recommendation;
  EXPECT_NE(res.recommendation.find("3 of 4 configurations failed"), std::string::npos) << res.recommendation;
  const nlohmann::json j = study_json(res);
  EXPECT_EQ(j["failed"], 3);
  EXPECT_EQ(j["configurations"][0]["status"], "ok");
  EXPECT_EQ(j["configurations"][1]["status"], "failed");
  EXPECT_EQ(j["configurations"][1]["error"], res.ranked[1].error);
  EXPECT_FALSE(j["configurations"][1].contains("cv_residual_relative"));
  // A job's result file reads back to the same entry.
  for (const StudyEntry& e : res.ranked) {
    const StudyEntry back = study_entry_from_json(study_entry_json(e));
    EXPECT_EQ(back.config.name, e.config.name);
    EXPECT_EQ(back.error, e.error);
    EXPECT_EQ(back.rank, e.rank);
    EXPECT_EQ(back.measures.cv_residual_relative, e.measures.cv_residual_relative);
    EXPECT_EQ(back.measures.error_rms_offset_removed, e.measures.error_rms_offset_removed);
    EXPECT_EQ(back.measures.conformal_distortion_mean, e.measures.conformal_distortion_mean);
    EXPECT_EQ(study_entry_json(back).dump(), study_entry_json(e).dump());
  }
  // Every configuration failing: no recommendation, each still listed.
  const StudyResult none = run_study(in, {configs[0], configs[1]}, StudyOptions{}, cache);
  EXPECT_EQ(none.failed, 2);
  EXPECT_EQ(none.recommendation.rfind("No configuration ran: all 2 failed", 0), 0u) << none.recommendation;
  // Cancelling still stops the study.
  struct Cancel : Progress {
    void report(const std::string&, double) override {}
    bool cancelled() const override { return true; }
  } cancel;
  EXPECT_THROW(run_study(in, configs, StudyOptions{}, cache, &cancel), Error);
}

void expect_error_naming(const StudyAxes& axes, const std::string& option, const std::string& value) {
  try {
    (void)study_configurations(PipelineParams{}, axes);
    ADD_FAILURE() << "no error for " << value;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
    const std::string what = e.what();
    EXPECT_NE(what.find(option), std::string::npos) << what;
    EXPECT_NE(what.find(value), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(Study, BadAxisValueIsOneErrorNamingIt) {
  StudyAxes a;
  a.coords = {"mvc", "xyz"};
  expect_error_naming(a, "--coords", "xyz");
  a = {};
  a.cage = {"box", "ball"};
  expect_error_naming(a, "--cage", "ball");
  a = {};
  a.cage = {"box:20"};
  expect_error_naming(a, "--cage", "box:20");
  a = {};
  a.cage = {"joint:many"};
  expect_error_naming(a, "--cage", "many");
  a = {};
  a.cage = {"joint:2"};
  expect_error_naming(a, "--cage", "joint:2");
  a = {};
  a.regularizer = {"linear", "lasso"};
  expect_error_naming(a, "--regularizer", "lasso");
  a = {};
  a.regularize = {"0.1", "-1"};
  expect_error_naming(a, "--regularize", "-1");
  a = {};
  a.regularize = {"0.1", "lots"};
  expect_error_naming(a, "--regularize", "lots");
  a = {};
  a.coords = {"gc", "gc"};
  expect_error_naming(a, "--coords", "gc");
}

TEST(Study, AxisValuesMeanWhatCagexRunsOptionsMean) {
  StudyAxes a;
  a.coords = {"hc"};
  a.cage = {"joint:80", "sphere42"};
  a.regularizer = {"tikhonov"};
  a.regularize = {"0", "0.3"};
  const auto c = study_configurations(PipelineParams{}, a);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].params.coords, CoordinateKind::Harmonic);
  EXPECT_EQ(c[0].params.cage.kind, CageKind::Joint);
  EXPECT_EQ(c[0].params.cage.vertex_budget, 80);
  EXPECT_EQ(c[0].params.fit.regularizer, Regularizer::None);  // --regularize 0: none, as for cagex run
  EXPECT_EQ(c[1].params.fit.regularizer, Regularizer::Tikhonov);
  EXPECT_EQ(c[1].params.fit.weight, 0.3);
  EXPECT_EQ(c[2].params.cage.kind, CageKind::Sphere42);
  EXPECT_EQ(c[1].name, "hc_joint80_tikhonov_0.3");
  std::set<std::string> names;
  for (const auto& x : c) names.insert(x.name);
  EXPECT_EQ(names.size(), c.size());
}

// A base with a cage correction (the window's cage edits, made on the base's
// joint:40 cage): the configurations with that cage keep it, the others
// (another budget, another kind) run without it; study.json says which.
TEST(Study, TheCageCorrectionStaysWithTheCageItWasMadeOn) {
  PipelineParams base;
  base.cage.kind = CageKind::Joint;
  base.cage.vertex_budget = 40;
  base.cage_correction = {{12, Eigen::Vector3d(0.01, -0.02, 0.0)}};
  StudyAxes a;
  a.coords = {"mvc", "gc"};
  a.cage = {"box", "joint:40", "joint:20", "joint"};
  a.regularizer = {"linear"};
  a.regularize = {"0.1"};
  const auto c = study_configurations(base, a);
  ASSERT_EQ(c.size(), 8u);
  for (const StudyConfig& x : c) {
    const bool own = x.cage == "joint:40" || x.cage == "joint";  // "joint": the base's budget
    EXPECT_EQ(x.cage_corrected, own) << x.name;
    EXPECT_EQ(x.params.cage_correction.size(), own ? 1u : 0u) << x.name;
    StudyEntry e;
    e.config = x;
    EXPECT_EQ(study_entry_from_json(study_entry_json(e)).config.cage_corrected, own) << x.name;
  }
}

}  // namespace
