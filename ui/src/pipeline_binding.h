// Which filters make up the pipeline and how the parameters bind to them.
// The one place that knows the filters' classes: everything else sees
// vtkAlgorithm pointers per stage.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include <vtkAlgorithm.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>

#include "cagex/ui/pipeline_controller.h"

namespace cagex::ui {

struct StageBranch {
  // Every filter of each stage (Coordinates has two: sources and target).
  std::array<std::vector<vtkSmartPointer<vtkAlgorithm>>, kStageCount> algorithms;
  vtkAlgorithm* interpolate = nullptr;  // the end of the branch
  // The interpolation's frames: how many, and update the filter to frame i
  // (returns false on failure). Called on the worker thread.
  std::function<int()> frame_count;
  std::function<bool(int)> update_frame;
  // Outputs copied to the views after a run.
  vtkAlgorithmOutput* aligned_s0 = nullptr;
  vtkAlgorithmOutput* aligned_s1 = nullptr;
  vtkAlgorithmOutput* cage = nullptr;
  vtkAlgorithmOutput* deformed_cage = nullptr;
  vtkAlgorithmOutput* t1 = nullptr;
  vtkAlgorithmOutput* t_op = nullptr;
};

struct StagePipeline {
  std::array<vtkSmartPointer<vtkTrivialProducer>, kInputCount> producers;
  std::array<StageBranch, 2> branches;  // [1] runs in comparison mode only
};

std::unique_ptr<StagePipeline> make_stage_pipeline();
// Parameter specs of branch 0's filters; set() mirrors to branch 1 except for
// the settings that the comparison owns (coordinate kind, cage kind).
std::array<std::vector<ParameterSpec>, kStageCount> bind_parameters(StagePipeline& pipeline);
bool set_branch_setting(StagePipeline& pipeline, int branch, const QString& key, const QVariant& value);
QVariant branch_setting(const StagePipeline& pipeline, int branch, const QString& key);

}  // namespace cagex::ui
