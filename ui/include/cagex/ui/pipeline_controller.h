// The logic side of cage-explorer (Slicer's Logic vs Widgets): owns the VTK
// pipeline of the transfer (one branch, or two in comparison mode), the input
// meshes and every stage's state; runs pipeline updates on a worker thread and
// hands finished copies (DeepCopy) of the outputs to the widgets. No widget
// code here, and the widgets never touch the pipeline objects.
#pragma once

#include <QObject>
#include <QString>
#include <QStringList>
#include <QVariant>

#include <array>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <vtkSmartPointer.h>

#include "cagex/pipeline/pipeline.h"

class vtkPolyData;
class QThread;

namespace cagex::ui {

struct StagePipeline;  // the filters (src/pipeline_binding.h)
struct RunBook;        // per-filter bookkeeping (src/pipeline_controller.cpp)
struct RunState;       // what a worker run hands back

// The pipeline's nodes (paper Sec. 3: alignment 3.1, cage 3.2, coordinates,
// cage fit Eq. 4, transfer, shape-preserving refinement, detail optimisation
// Eq. 5, interpolation Eq. 6).
enum class StageId { Inputs, Align, Cage, Coordinates, Fit, Transfer, Refine, Optimise, Interpolate };
constexpr int kStageCount = 9;
const char* stage_name(StageId stage);  // "Inputs", "Align", ...
const char* stage_key(StageId stage);   // "inputs", "align", ... (project file keys)
inline StageId stage_at(int index) { return static_cast<StageId>(index); }

enum class NodeState { Empty, OutOfDate, UpToDate, Running, Failed, Warning };
const char* to_string(NodeState state);

struct NodeStatus {
  NodeState state = NodeState::Empty;
  double progress = 0.0;      // of the current run, [0, 1]
  double last_seconds = -1;   // wall time of the last execution, < 0: never ran
  int executions = 0;         // filter executions since start (all branches)
  QString message;            // last warning or error
};

// The input slots: the two source poses, the target, an optional reference
// answer for T0 (same vertex order) used by the error colour map.
enum class InputSlot { S0, S1, T0, Reference };
constexpr int kInputCount = 4;
const char* input_name(InputSlot slot);  // "S0", "S1", "T0", "reference"

// One parameter of a stage, made from lib/core's parameter table
// (cagex/pipeline/parameters.h): key, label, range, choices and help are the core's.
// get() reads the controller's parameters (branch A).
struct ParameterSpec {
  enum Kind { Double, Int, Choice, Bool, Path };
  QString key;    // the parameter table's key, e.g. "detail.omega"
  QString label;  // shown in the panel
  Kind kind = Double;
  double minimum = 0, maximum = 1;
  double step = 0;      // spin boxes: one click
  QStringList choices;  // Choice: the values (strings)
  QString tooltip;      // the core's help, with its default and range
  bool is_file = false;  // Path: a file name (a browse button beside the field), not a matrix
  std::function<QVariant()> get;
};

// Finished copies of one branch's outputs (all optional, null when not made).
struct BranchResults {
  // What `cagex run` computes from the same inputs and parameters (the
  // filters' own results; stage times are not filled in): the metrics and
  // the exported files are made from it by lib/core.
  std::shared_ptr<const PipelineResult> result;
  // metrics_json(params, *result): made on the worker with the result (the
  // inputs' validation of three meshes took ~0.1-0.3 s on the elephant,
  // too long for the GUI thread); null without a result.
  std::shared_ptr<const nlohmann::json> metrics;
  PipelineParams params;  // the parameters (and input paths) it was made with
  vtkSmartPointer<vtkPolyData> aligned_s0, aligned_s1, cage, deformed_cage, t1, t_op;
  // The local cages' boxes (all of them in one mesh each; null without
  // local cages): around T0 and fitted to S1, drawn in the Target and
  // Transfer views beside the global cage.
  vtkSmartPointer<vtkPolyData> local_cages_rest, local_cages_deformed;
  std::vector<vtkSmartPointer<vtkPolyData>> frames;  // T0 -> T_op
  // What the branch's stages cost: each stage's last execution (a stage that
  // was up to date counts what it cost when it ran), as in result->stage_seconds.
  double seconds = 0;
  double run_seconds = 0;  // wall time of the branch's last run (only what was out of date)
  QStringList warnings;
  QString label;  // e.g. "MVC, custom cage"
  // What the transfer filter used (a finished run of branch A), so that the
  // cage editing's T1 = A_t V (+ B_t N(V)) is the run's own product: the
  // target's coordinates, the rest cage, the fit's deformed cage before the
  // correction.
  std::shared_ptr<const CageCoordinates> target_coordinates;
  std::shared_ptr<const Cage> rest_cage;
  Eigen::MatrixX3d fitted_cage;
  // The run's local cages (weights and positions on T0), null without: the
  // preview's T1 is then blend_local_cages(*local_cages, A_t V (+ B_t N(V))),
  // the run's T1 for the same local cages.
  std::shared_ptr<const LocalCages> local_cages;
};

class PipelineController : public QObject {
  Q_OBJECT
 public:
  explicit PipelineController(QObject* parent = nullptr);
  ~PipelineController() override;

  // Reads a mesh (lib/core's read_mesh). On failure returns false, logs the
  // reason and keeps the previous mesh. Refused while a run is going.
  bool load_input(InputSlot slot, const QString& path);
  QString input_path(InputSlot slot) const;
  vtkPolyData* input_mesh(InputSlot slot) const;  // GUI-owned copy, may be null

  const std::vector<ParameterSpec>& parameters(StageId stage) const;
  QVariant parameter(StageId stage, const QString& key) const;
  // Checks the value (lib/core's set_parameter; a refusal is logged with the
  // reason) and writes it to both branches' filters, except the settings the
  // comparison owns; marks downstream nodes out of date. Refused (false)
  // while running. An Align or Cage parameter (like a new S0 or T0) makes
  // another cage: the cage correction is reset then (logged).
  bool set_parameter(StageId stage, const QString& key, const QVariant& value);
  // Branch A's parameters with the loaded inputs' paths (what a project
  // file saves), and B's.
  PipelineParams params(int branch = 0) const;
  // Every stage parameter at once (a project file): branch B keeps the
  // comparison's settings. Paths are ignored (load the inputs).
  void set_params(const PipelineParams& params);

  // Comparison mode: a second branch on the same inputs, with its own
  // coordinate kind and cage kind (MVC vs GC by default).
  void set_comparison(bool on);
  bool comparison() const { return comparison_; }
  bool set_comparison_setting(const QString& key, const QVariant& value);  // "coords", "cage"
  QVariant comparison_setting(const QString& key) const;

  const NodeStatus& status(StageId stage) const { return status_[static_cast<int>(stage)]; }
  bool is_running() const { return worker_ != nullptr; }
  bool inputs_complete() const;
  bool anything_out_of_date() const;

  // Starts a run of whatever is out of date; returns false when nothing to
  // do, inputs are missing, or a run is already going.
  bool run();
  void cancel();
  // For tests and scripts: processes events until the run ends (true) or
  // msec pass (false).
  bool wait_for_run(int msec);

  const BranchResults& results(int branch) const { return results_[branch]; }

  // ---- Cage editing (branch A; the comparison's branch B has its own cage).
  // The user's correction on top of the fit (PipelineParams::cage_correction,
  // saved in the project file).
  const CageCorrection& cage_correction() const { return params_[0].cage_correction; }
  // Sets it on branch A's filters (Transfer and what follows become out of
  // date; the fit does not) and shows it (preview_cage). Refused (false,
  // logged) while running or for a vertex the cage does not have.
  bool set_cage_correction(const CageCorrection& correction);
  // A finished run left what preview_cage needs.
  bool can_edit_cage() const;
  // The edited deformed cage (the fit plus correction) and its T1, written
  // into results(0).deformed_cage and .t1 (the views' copies) by one matrix
  // product, without a pipeline update; the other results stay those of the
  // last run until the next one. Emits preview_changed.
  bool preview_cage(const CageCorrection& correction);
  // The edited deformed cage shown now (Nc by 3), empty without a result.
  Eigen::MatrixX3d edited_cage() const;
  double last_preview_seconds() const { return preview_seconds_; }

 signals:
  void status_changed(cagex::ui::StageId stage);
  void progress(double fraction, const QString& text);
  void run_started();
  void run_finished(bool ok);
  void results_changed();
  void inputs_changed();
  void preview_changed();  // results(0).t1 and .deformed_cage moved (cage editing)
  void params_replaced();  // set_params: every parameter at once (a project opened)
  void log_message(int severity, const QString& text);  // 0 info, 1 warning, 2 error

 private:
  void refresh_states();
  void drop_cage_correction(const QString& why);  // logged; the filters are set by the caller
  void on_worker_done();
  void log(int severity, const QString& text) { emit log_message(severity, text); }
  // "A (MVC, joint cage) / Transfer" in comparison mode, else "Transfer".
  QString where_of(int branch, StageId stage) const;
  QString branch_label(int branch) const;  // "MVC, joint cage"

  std::unique_ptr<StagePipeline> pipeline_;
  std::unique_ptr<RunBook> book_;
  std::shared_ptr<RunState> run_;
  std::array<NodeStatus, kStageCount> status_;
  std::array<QString, kInputCount> input_paths_;
  std::array<vtkSmartPointer<vtkPolyData>, kInputCount> inputs_;
  std::array<BranchResults, 2> results_;
  std::array<std::vector<ParameterSpec>, kStageCount> parameters_;
  std::array<PipelineParams, 2> params_;  // A and B: the filters' parameters
  bool comparison_ = false;
  QThread* worker_ = nullptr;
  bool cancel_requested_ = false;
  double preview_seconds_ = 0;
};

}  // namespace cagex::ui
