// The user's cage correction (transfer.h, the window's cage editing): offsets
// added to the fitted cage before the transfer, kept in the project file and
// applied by run_pipeline, so that `cagex run` of an edited project gives the
// window's T1 (T1 = A_t (V_C1 + D) for mean value coordinates).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "cagex/fit/transfer.h"
#include "cagex/mesh/error.h"
#include "cagex/pipeline/pipeline.h"
#include "cagex/pipeline/project.h"
#include "test_meshes.h"

namespace cagex {
namespace {

TEST(CageCorrection, AddsTheOffsetsAndRefusesWhatDoesNotFit) {
  Eigen::MatrixX3d fitted(4, 3);
  fitted << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  const CageCorrection c = {{2, Eigen::Vector3d(0.5, -0.25, 1)}, {0, Eigen::Vector3d(0, 0, -1)}};
  const Eigen::MatrixX3d V = corrected_cage(fitted, c);
  EXPECT_EQ(Eigen::Vector3d(V.row(2)), Eigen::Vector3d(0.5, 0.75, 1));
  EXPECT_EQ(Eigen::Vector3d(V.row(0)), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(V.row(1), fitted.row(1));
  EXPECT_EQ(corrected_cage(fitted, {}), fitted);
  auto message = [&](const CageCorrection& bad) {
    try {
      corrected_cage(fitted, bad);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::InvalidArgument);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{4, Eigen::Vector3d::Zero()}}).find("vertex 4, but the cage has 4 vertices"),
            std::string::npos);
  EXPECT_NE(message({{-1, Eigen::Vector3d::Zero()}}).find("vertex -1"), std::string::npos);
  EXPECT_NE(
      message({{1, Eigen::Vector3d::Zero()}, {1, Eigen::Vector3d::Ones()}}).find("listed twice"),
      std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message({{3, Eigen::Vector3d(0, nan, 0)}}).find("not finite"), std::string::npos);
}

TEST(CageCorrection, ProjectFileKeepsItExactly) {
  PipelineParams p;
  EXPECT_FALSE(project_to_json(p, {}).contains("cage_correction"));  // no key without an edit
  p.cage_correction = {{7, Eigen::Vector3d(0.1, 1.0 / 3.0, -2e-17)},
                       {11, Eigen::Vector3d(-0.7, 0, 5)}};
  const nlohmann::json j = project_to_json(p, {});
  ASSERT_TRUE(j.contains("cage_correction"));
  EXPECT_EQ(j["cage_correction"][0]["vertex"], 7);
  // Through text, as a project file: the same doubles.
  const PipelineParams q = project_from_json(nlohmann::json::parse(j.dump()), {}, "p.json");
  EXPECT_TRUE(q.cage_correction == p.cage_correction);
  // metrics.json's parameters carry it too (project_to_json).
  auto error_of = [](nlohmann::json bad) {
    try {
      project_from_json(bad, {}, "p.json");
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::ParseError);
      return std::string(e.what());
    }
    return std::string("no error");
  };
  nlohmann::json bad = j;
  bad["cage_correction"][1]["vertex"] = -3;
  EXPECT_NE(error_of(bad).find("p.json: cage_correction: entry 1: vertex"), std::string::npos);
  bad = j;
  bad["cage_correction"][0]["offset"] = {1, 2};
  EXPECT_NE(error_of(bad).find("entry 0: offset must be three numbers"), std::string::npos);
  bad = j;
  bad["cage_correction"][1]["vertex"] = 7;
  EXPECT_NE(error_of(bad).find("listed twice"), std::string::npos);
  bad = j;
  bad["cage_correction"] = "7";
  EXPECT_NE(error_of(bad).find("p.json: cage_correction"), std::string::npos);
  bad = j;
  bad["cage_correction"][0]["weight"] = 1;
  EXPECT_NE(error_of(bad).find("entry 0"), std::string::npos);
}

TEST(CageCorrection, RunPipelineTransfersThroughTheCorrectedCage) {
  PipelineInputs in;
  in.s0 = test::icosphere(2, 1.0);
  in.s1 = in.s0;
  in.s1.V.col(0) *= 1.3;  // a stretch along x
  in.t0 = {test::icosphere(1, 0.8)};
  PipelineParams params;
  params.align.mode = AlignMode::None;
  params.cage.kind = CageKind::Box;
  params.coords = CoordinateKind::MeanValue;
  params.local_cages.enabled = false;  // the global cage's product (below: with them)
  params.refine = false;
  params.optimize = false;
  params.interpolation.frames = 0;
  const PipelineResult plain = run_pipeline(in, params);
  params.cage_correction = {{5, Eigen::Vector3d(0.2, -0.1, 0.3)}};
  const PipelineResult edited = run_pipeline(in, params);
  // The fit is the fit's; the cage the transfer used is corrected.
  EXPECT_EQ(edited.fit.deformed_cage_V, plain.fit.deformed_cage_V);
  EXPECT_EQ(edited.deformed_cage_V, corrected_cage(plain.deformed_cage_V, params.cage_correction));
  // T1 moves by phi(:, 5) d^T (mean value coordinates: linear in the cage).
  const CageCoordinates ct =
      compute_coordinates(params.coords, in.t0[0].V, plain.cage, params.coord_options);
  const Eigen::MatrixX3d change = ct.phi.col(5) * params.cage_correction[0].offset.transpose();
  EXPECT_LT((edited.targets[0].T1.V - plain.targets[0].T1.V - change).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(change.cwiseAbs().maxCoeff(), 1e-3);
  // A vertex the cage does not have (8 box corners) is refused, naming it.
  params.cage_correction = {{8, Eigen::Vector3d::Zero()}};
  try {
    run_pipeline(in, params);
    ADD_FAILURE() << "a correction of vertex 8 of a box cage was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 8, but the cage has 8 vertices"),
              std::string::npos);
  }
  // A source sequence refits every frame: no correction there.
  params.cage_correction = {{0, Eigen::Vector3d::Zero()}};
  in.s1_frames = {in.s1.V, in.s1.V};
  EXPECT_THROW(run_pipeline(in, params), Error);
}

}  // namespace
}  // namespace cagex
