// The window's pipeline and its parameter specs. Every stage is lib/vtk's
// filter for it, wired by cagex::vtk::make_stage_branch; every parameter is
// lib/core's (name, range, choices, help, default), so that the project
// file and the numbers are the command line's.
#include "pipeline_binding.h"

#include <cmath>

#include "cagex/pipeline/parameters.h"

namespace cagex::ui {

std::unique_ptr<StagePipeline> make_stage_pipeline() {
  auto p = std::make_unique<StagePipeline>();
  for (auto& producer : p->producers) producer = vtkSmartPointer<vtkTrivialProducer>::New();
  for (auto& branch : p->branches)
    branch = cagex::vtk::make_stage_branch(p->producers[0]->GetOutputPort(),
                                           p->producers[1]->GetOutputPort(),
                                           p->producers[2]->GetOutputPort());
  return p;
}

std::vector<vtkAlgorithm*> stage_algorithms(const cagex::vtk::StageBranch& b, StageId stage) {
  switch (stage) {
    case StageId::Inputs:
      return {};
    case StageId::Align:
      return {b.align};
    case StageId::Cage:
      return {b.cage};
    case StageId::Coordinates:
      return {b.coords_source, b.coords_target};
    case StageId::Fit:
      return {b.fit};
    case StageId::Transfer:
      return {b.correct, b.transfer};  // the user's cage correction, then T1
    case StageId::Refine:
      return {b.refine};
    case StageId::Optimise:
      return {b.detail};
    case StageId::Interpolate:
      return {b.interpolate};
  }
  return {};
}

StageId node_of(ParameterStage stage) {
  switch (stage) {
    case ParameterStage::Align:
      return StageId::Align;
    case ParameterStage::Cage:
      return StageId::Cage;
    case ParameterStage::Coordinates:
      return StageId::Coordinates;
    case ParameterStage::Fit:
      return StageId::Fit;
    case ParameterStage::Refine:
      return StageId::Refine;
    case ParameterStage::Detail:
      return StageId::Optimise;
    case ParameterStage::Interpolation:
      return StageId::Interpolate;
  }
  return StageId::Inputs;
}

std::array<std::vector<ParameterSpec>, kStageCount> parameter_specs() {
  std::array<std::vector<ParameterSpec>, kStageCount> out;
  for (const ParameterInfo& info : parameter_table()) {
    if (!info.in_panel) continue;
    ParameterSpec s;
    s.key = QString::fromStdString(info.key);
    s.label = QString::fromStdString(info.label);
    s.tooltip = QString::fromStdString(parameter_help(info));
    s.minimum = info.minimum;
    s.maximum = info.maximum;
    for (const auto& c : info.choices) s.choices << QString::fromStdString(c);
    // ParameterType order: Bool, Int, Double, Choice, Path, Matrix (edited as text).
    static const ParameterSpec::Kind kinds[] = {ParameterSpec::Bool,   ParameterSpec::Int,
                                                ParameterSpec::Double, ParameterSpec::Choice,
                                                ParameterSpec::Path,   ParameterSpec::Path};
    s.kind = kinds[int(info.type)];
    s.is_file = info.type == ParameterType::Path;
    // A step of a tenth of the default's order of magnitude (omega 0.1 moves
    // by 0.01 a click), at least the range's thousandth.
    const nlohmann::json def = parameter_default(info);
    const double d = def.is_number() ? std::abs(def.get<double>()) : 0.0;
    s.step = d > 0 ? std::pow(10.0, std::floor(std::log10(d)) - 1.0)
                   : (info.maximum - info.minimum) / 1000.0;
    if (info.type == ParameterType::Int) s.step = 1;
    out[int(node_of(info.stage))].push_back(s);
  }
  return out;
}

bool comparison_owned(const std::string& key) {
  return key == "coordinates.kind" || key == "cage.kind";
}

}  // namespace cagex::ui
