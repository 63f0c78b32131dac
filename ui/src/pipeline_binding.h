// The window's pipeline: the input producers and two branches of lib/vtk's
// stage pipeline (cagex/vtk/stage_pipeline.h; [1] runs in comparison mode
// only), and the parameter specs of the property panels, made from lib/core's
// parameter table (cagex/pipeline/parameters.h).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <vtkAlgorithm.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>

#include "cagex/vtk/stage_pipeline.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/ui/pipeline_controller.h"

namespace cagex::ui {

struct StagePipeline {
  std::array<vtkSmartPointer<vtkTrivialProducer>, kInputCount> producers;
  std::array<cagex::vtk::StageBranch, 2> branches;
};

std::unique_ptr<StagePipeline> make_stage_pipeline();
// The filters of a stage of a branch (Coordinates has two: source and target).
std::vector<vtkAlgorithm*> stage_algorithms(const cagex::vtk::StageBranch& branch, StageId stage);
// The window's node of a parameter-table stage.
StageId node_of(ParameterStage stage);
// One spec per parameter of the table shown in the panels, per node.
std::array<std::vector<ParameterSpec>, kStageCount> parameter_specs();
// The parameter keys the comparison sets per branch (B's coordinates and cage).
bool comparison_owned(const std::string& key);

}  // namespace cagex::ui
