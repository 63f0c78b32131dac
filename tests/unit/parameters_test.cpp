// The parameter table (cagex/pipeline/parameters.h): one description of every stage
// parameter, whose checks the command line, project files, the filters and
// the window all go through.
#include "cagex/pipeline/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/project.h"

namespace {

using cagex::ParameterInfo;
using cagex::ParameterType;
using cagex::PipelineParams;
using nlohmann::json;

TEST(Parameters, EveryKeyOnceEveryDefaultValidWithHelp) {
  std::set<std::string> keys, options;
  for (const ParameterInfo& p : cagex::parameter_table()) {
    EXPECT_TRUE(keys.insert(p.key).second) << "duplicate key " << p.key;
    if (!p.cli.empty()) {
      EXPECT_TRUE(options.insert(p.cli).second) << "duplicate option " << p.cli;
    }
    EXPECT_FALSE(p.help.empty()) << p.key;
    EXPECT_FALSE(p.label.empty()) << p.key;
    if (p.type == ParameterType::Int || p.type == ParameterType::Double) {
      EXPECT_LT(p.minimum, p.maximum) << p.key;
    }
    if (p.type == ParameterType::Choice) {
      EXPECT_FALSE(p.choices.empty()) << p.key;
    }
    // The default is the option struct's and passes its own checks.
    PipelineParams q;
    EXPECT_NO_THROW(cagex::set_parameter(q, p.key, cagex::parameter_default(p), "test")) << p.key;
  }
  EXPECT_NO_THROW(cagex::validate_parameters(PipelineParams{}, "defaults"));
}

// What the issue found getting through silently: each is refused with a
// message naming the origin and the key.
TEST(Parameters, BadValuesAreRefusedNamingTheKey) {
  const std::vector<std::pair<std::string, json>> bad = {{"interpolation.frames", 2.7},
                                                         {"interpolation.frames", -5},
                                                         {"interpolation.frames", 1e10},
                                                         {"cage.vertices", 4294967296.0},
                                                         {"detail.omega", -1.0},
                                                         {"detail.omega", 0.0},
                                                         {"fit.weight", -0.1},
                                                         {"fit.mode", "fast"},
                                                         {"coordinates.kind", 3},
                                                         {"align.scale_to_target", 1},
                                                         {"coordinates.harmonic_resolution", 1e-6},
                                                         {"align.matrix", json::array({1, 2, 3})}};
  for (const auto& [key, value] : bad) {
    PipelineParams p;
    try {
      cagex::set_parameter(p, key, value, "p.json");
      ADD_FAILURE() << key << " = " << value.dump() << " was accepted";
    } catch (const cagex::Error& e) {
      EXPECT_EQ(e.kind(), cagex::ErrorKind::InvalidArgument);
      const std::string m = e.what();
      EXPECT_NE(m.find("p.json"), std::string::npos) << m;
      EXPECT_NE(m.find(key), std::string::npos) << m;
    }
  }
  PipelineParams p;
  EXPECT_THROW(cagex::set_parameter_text(p, "detail.omega", "nan", "--omega"), cagex::Error);
  EXPECT_THROW(cagex::set_parameter_text(p, "detail.omega", "0.1x", "--omega"), cagex::Error);
  EXPECT_THROW(cagex::set_parameter(p, "no.such.key", 1, "x"), cagex::Error);
  p.detail.omega = std::numeric_limits<double>::quiet_NaN();  // built in code
  EXPECT_THROW(cagex::validate_parameters(p, "code"), cagex::Error);
}

TEST(Parameters, TextIsParsedByType) {
  PipelineParams p;
  cagex::set_parameter_text(p, "interpolation.frames", "7", "--frames");
  cagex::set_parameter_text(p, "detail.omega", "0.25", "--omega");
  cagex::set_parameter_text(p, "fit.regularizer", "smoothness", "--regularizer");
  cagex::set_parameter_text(p, "align.scale_to_target", "true", "--scale");
  cagex::set_parameter_text(p, "align.matrix", "2,0,0,1, 0,2,0,0, 0,0,2,0", "--align-matrix");
  EXPECT_EQ(p.interpolation.frames, 7);
  EXPECT_EQ(p.detail.omega, 0.25);
  EXPECT_EQ(p.fit.regularizer, cagex::Regularizer::Smoothness);
  EXPECT_TRUE(p.align.scale_to_target);
  EXPECT_EQ(p.align.matrix(0, 0), 2.0);
  EXPECT_EQ(p.align.matrix(0, 3), 1.0);
  EXPECT_EQ(p.align.matrix(3, 3), 1.0);
}

// Every parameter survives the project file, at a value that is not its
// default (so a key that is written but not read would show).
TEST(Parameters, ProjectRoundTripOfEveryParameter) {
  PipelineParams p;
  for (const ParameterInfo& info : cagex::parameter_table()) {
    const json d = cagex::parameter_default(info);
    json v = d;
    switch (info.type) {
      case ParameterType::Bool:
        v = !d.get<bool>();
        break;
      case ParameterType::Int:
        v = d.get<int>() < info.maximum ? d.get<int>() + 1 : d.get<int>() - 1;
        break;
      case ParameterType::Double:
        v = d.get<double>() < info.maximum * 0.5 ? d.get<double>() * 1.5 + 1e-3
                                                 : d.get<double>() * 0.5;
        break;
      case ParameterType::Choice:
        v = info.choices.back() == d.get<std::string>() ? info.choices.front()
                                                        : info.choices.back();
        break;
      case ParameterType::Path:
        v = "/tmp/cage.obj";
        break;
      case ParameterType::Matrix: {
        auto m = d.get<std::vector<double>>();
        m[3] = 1.5;
        v = m;
        break;
      }
    }
    cagex::set_parameter(p, info.key, v, "test");
  }
  const PipelineParams q =
      cagex::project_from_json(cagex::project_to_json(p, "/tmp"), "/tmp", "round trip");
  for (const ParameterInfo& info : cagex::parameter_table())
    EXPECT_EQ(info.get(q), info.get(p)) << info.key;
}

TEST(Parameters, VersionOneProjectKeysStillRead) {
  const json v1 =
      json::parse(R"({"coords": "gc", "omega": -1, "frames": 4, "interp": "arap", "optimize": false,
      "harmonic_resolution": 0.05, "threads": 1, "align": {"mode": "pca-flips", "flips": [false, true, false]},
      "version": 1})");
  const PipelineParams p = cagex::project_from_json(v1, "/tmp", "v1.json");
  EXPECT_EQ(p.coords, cagex::CoordinateKind::Green);
  EXPECT_EQ(p.detail.omega, PipelineParams{}.detail.omega) << "-1 meant the default";
  EXPECT_EQ(p.interpolation.frames, 4);
  EXPECT_EQ(p.interpolation.method, cagex::InterpolationMethod::Arap);
  EXPECT_FALSE(p.optimize);
  EXPECT_EQ(p.coord_options.harmonic_resolution, 0.05);
  EXPECT_EQ(p.align.mode, cagex::AlignMode::PcaFlips);
  EXPECT_TRUE(p.align.flips[1]);
  EXPECT_THROW(
      cagex::project_from_json(json::parse(R"({"fit": {"weigth": 1}})"), "/tmp", "typo.json"),
      cagex::Error);
}

}  // namespace
