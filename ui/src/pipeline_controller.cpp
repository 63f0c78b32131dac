#include "cagex/ui/pipeline_controller.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileInfo>
#include <QThread>
#include <QTimer>

#include <atomic>
#include <chrono>
#include <map>
#include <stdexcept>

#include <vtkAlgorithmOutput.h>
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>

#include "cagex/mesh/error.h"
#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/stage_data.h"
#include "mesh_conversion.h"
#include "pipeline_binding.h"

namespace cagex::ui {

const char* stage_name(StageId stage) {
  static const char* names[] = {"Inputs", "Align", "Cage", "Coordinates",
                                "Fit", "Transfer", "Refine", "Optimise", "Interpolate"};
  return names[int(stage)];
}
const char* stage_key(StageId stage) {
  static const char* keys[] = {"inputs", "align", "cage", "coordinates",
                               "fit", "transfer", "refine", "optimise", "interpolate"};
  return keys[int(stage)];
}
const char* to_string(NodeState state) {
  static const char* names[] = {"empty", "out of date", "up to date", "running", "failed", "warning"};
  return names[int(state)];
}
const char* input_name(InputSlot slot) {
  static const char* names[] = {"S0", "S1", "T0", "reference"};
  return names[int(slot)];
}

namespace {

using Clock = std::chrono::steady_clock;

// Watches one filter on the worker thread and posts what it sees to the
// controller on the GUI thread (queued), so that no widget is touched from
// the worker.
class StageObserver : public vtkCommand {
 public:
  static StageObserver* New() { return new StageObserver; }
  PipelineController* controller = nullptr;
  std::function<void(std::function<void()>)> post;
  std::function<void(unsigned long, double, QString)> on_event;  // runs on the GUI thread
  std::function<void(double)> on_end;  // runs where the filter ran (the worker): its seconds
  void Execute(vtkObject* caller, unsigned long event, void* data) override {
    double value = 0;
    QString text;
    if (event == vtkCommand::StartEvent) {
      start_ = Clock::now();
      started = running = true;
      completed = false;
    } else if (event == vtkCommand::EndEvent) {
      value = std::chrono::duration<double>(Clock::now() - start_).count();
      if (on_end) on_end(value);
      // Ended by itself, not stopped by a cancel (the abort flag) or an error.
      auto* alg = vtkAlgorithm::SafeDownCast(caller);
      completed = !failed && alg && alg->GetAbortExecute() == 0;
      running = false;
    } else if (event == vtkCommand::ProgressEvent) {
      value = data ? *static_cast<double*>(data) : 0.0;
      // A filter that started after the cancel stops at its first report.
      auto* alg = vtkAlgorithm::SafeDownCast(caller);
      if (cancel && *cancel && alg && alg->GetAbortExecute() == 0) alg->SetAbortExecute(1);
    } else if (event == vtkCommand::ErrorEvent || event == vtkCommand::WarningEvent) {
      text = QString::fromLocal8Bit(data ? static_cast<const char*>(data) : "").trimmed();
      // VTK's "In /source/file.cxx, line 23 / vtkFilter (0x55...): message":
      // the user gets the message, not our source paths and pointers.
      const int at = text.lastIndexOf("): ");
      if (text.startsWith("ERROR: In ") || text.startsWith("Warning: In ") || text.contains("\n"))
        if (at >= 0) text = text.mid(at + 3).trimmed();
      if (event == vtkCommand::ErrorEvent) failed = true;
    }
    auto handler = on_event;
    post([handler, event, value, text] { handler(event, value, text); });
  }
  std::atomic<bool> failed{false};
  // In the current run: the filter started, and ended with its output made.
  std::atomic<bool> started{false}, completed{false};
  std::atomic<bool> running{false};  // between its start and end events
  const std::atomic<bool>* cancel = nullptr;  // the controller's: the current run is cancelled

 private:
  Clock::time_point start_;
};

// The local cages' boxes as one triangle mesh (each box its own vertices).
vtkSmartPointer<vtkPolyData> boxes_polydata(const std::vector<Cage>& boxes) {
  SurfaceMesh all;
  int rows = 0;
  for (const Cage& c : boxes) rows += c.num_vertices();
  all.V.resize(rows, 3);
  int base = 0;
  for (const Cage& c : boxes) {
    all.V.middleRows(base, c.num_vertices()) = c.V;
    for (int f = 0; f < c.num_faces(); ++f) all.add_face({base + c.F(f, 0), base + c.F(f, 1), base + c.F(f, 2)});
    base += c.num_vertices();
  }
  return cagex::vtk::to_polydata(all);
}

vtkSmartPointer<vtkPolyData> copy_of(vtkAlgorithmOutput* port) {
  if (!port) return nullptr;
  vtkAlgorithm* alg = port->GetProducer();
  auto* data = vtkPolyData::SafeDownCast(alg->GetOutputDataObject(port->GetIndex()));
  if (!data || data->GetNumberOfPoints() == 0) return nullptr;
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->DeepCopy(data);
  return copy;
}

// Warnings that a filter attached to its output as a string array in the
// field data (issue 6: "warnings attached to the output for the GUI to show").
QStringList attached_warnings(vtkAlgorithm* alg) {
  QStringList out;
  for (int port = 0; port < alg->GetNumberOfOutputPorts(); ++port) {
    vtkDataObject* data = alg->GetOutputDataObject(port);
    if (!data || !data->GetFieldData()) continue;
    vtkFieldData* fd = data->GetFieldData();
    for (int i = 0; i < fd->GetNumberOfArrays(); ++i) {
      auto* strings = vtkStringArray::SafeDownCast(fd->GetAbstractArray(i));
      if (!strings || !strings->GetName() || !QString(strings->GetName()).contains("arning")) continue;
      for (vtkIdType j = 0; j < strings->GetNumberOfValues(); ++j)
        out << QString::fromStdString(strings->GetValue(j));
    }
  }
  return out;
}

nlohmann::json to_json(const ParameterSpec& spec, const QVariant& v) {
  switch (spec.kind) {
    case ParameterSpec::Bool: return v.toBool();
    case ParameterSpec::Int:
      // A fractional value is refused by the check, not truncated here.
      if (v.type() == QVariant::Double) return v.toDouble();
      return v.toLongLong();
    case ParameterSpec::Double: return v.toDouble();
    case ParameterSpec::Choice:
    case ParameterSpec::Path: return v.toString().toStdString();
  }
  return nullptr;
}

QVariant to_variant(const nlohmann::json& j) {
  if (j.is_boolean()) return j.get<bool>();
  if (j.is_number_integer()) return j.get<int>();
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) return QString::fromStdString(j.get<std::string>());
  return QString::fromStdString(j.dump());
}

}  // namespace

// Seconds per branch and stage; < 0: never ran.
using StageSeconds = std::array<std::array<double, kStageCount>, 2>;

struct RunState {
  std::atomic<bool> cancel{false};
  std::array<bool, 2> branch_ok{{false, false}};
  std::array<BranchResults, 2> results;
  // Per branch: the warnings of the stages that ran in this run.
  std::array<std::array<QStringList, kStageCount>, 2> warnings;
  // What each branch's stages cost: this run's (written by the observers on
  // the worker thread, read after it ended) and, for stages that were up to
  // date, their last run's.
  StageSeconds seconds, previous;
  bool compare = false;
  std::shared_ptr<const SurfaceMesh> reference;  // for the result's errors, or null
  std::array<PipelineParams, 2> params;
};

// Per-filter bookkeeping of the controller.
struct RunBook {
  std::atomic<bool> cancel{false};  // cancel() of the current run, read by the observers (worker thread)
  std::map<vtkAlgorithm*, vtkMTimeType> run_mtime;  // filter MTime at its last good run
  std::map<vtkAlgorithm*, vtkSmartPointer<StageObserver>> observers;
  std::array<double, kStageCount> run_seconds{};
  std::array<bool, kStageCount> executed{};
  std::array<bool, kStageCount> failed{};
  std::array<QStringList, kStageCount> warnings;
  StageSeconds branch_seconds;  // per branch, each stage's last execution
};

// The stage names of metrics.json's stage_seconds (cagex run's).
static const char* stage_seconds_key(StageId stage) {
  static const char* keys[] = {"inputs", "align", "cage", "coordinates",
                               "fit", "transfer", "refine", "optimize", "interpolate"};
  return keys[int(stage)];
}

PipelineController::PipelineController(QObject* parent)
    : QObject(parent), pipeline_(make_stage_pipeline()), book_(std::make_unique<RunBook>()) {
  parameters_ = parameter_specs();
  for (auto& specs : parameters_)
    for (ParameterSpec& spec : specs) {
      const std::string key = spec.key.toStdString();
      spec.get = [this, key] { return to_variant(get_parameter(params_[0], key)); };
    }
  // Comparison default: MVC (A) against GC (B), paper Sec. 4.
  set_parameter_text(params_[1], "coordinates.kind", "gc", "comparison");
  for (int b = 0; b < 2; ++b) cagex::vtk::apply_parameters(pipeline_->branches[b], params_[b]);
  RunBook& book = *book_;
  for (auto& branch : book.branch_seconds) branch.fill(-1.0);
  for (int b = 0; b < 2; ++b) {
    for (int s = 0; s < kStageCount; ++s) {
      for (vtkAlgorithm* alg : stage_algorithms(pipeline_->branches[b], stage_at(s))) {
        const StageId stage = stage_at(s);
        vtkNew<StageObserver> obs;
        obs->cancel = &book.cancel;
        obs->post = [this](std::function<void()> f) {
          QMetaObject::invokeMethod(this, std::move(f), Qt::QueuedConnection);
        };
        // run_ is set before the worker starts and reset after it ended.
        obs->on_end = [this, b, s](double seconds) {
          if (const std::shared_ptr<RunState> state = run_) {
            double& slot = state->seconds[b][s];
            slot = (slot < 0 ? 0.0 : slot) + seconds;
          }
        };
        obs->on_event = [this, stage, b](unsigned long event, double value, QString text) {
          RunBook& bk = *book_;
          NodeStatus& st = status_[int(stage)];
          if (event == vtkCommand::StartEvent) {
            st.state = NodeState::Running;
            st.progress = 0;
            ++st.executions;
            bk.executed[int(stage)] = true;
          } else if (event == vtkCommand::EndEvent) {
            bk.run_seconds[int(stage)] += value;
            st.progress = 1;
          } else if (event == vtkCommand::ProgressEvent) {
            st.progress = value;
            emit progress(value, QString("%1: %2%").arg(stage_name(stage)).arg(int(100 * value)));
          } else if (event == vtkCommand::ErrorEvent) {
            bk.failed[int(stage)] = true;
            st.message = text;
            log(2, QString("%1: %2").arg(where_of(b, stage), text));
          } else if (event == vtkCommand::WarningEvent) {
            bk.warnings[int(stage)] << text;
            st.message = text;
            log(1, QString("%1: %2").arg(where_of(b, stage), text));
          }
          emit status_changed(stage);
        };
        for (unsigned long e : {vtkCommand::StartEvent, vtkCommand::EndEvent, vtkCommand::ProgressEvent,
                                vtkCommand::ErrorEvent, vtkCommand::WarningEvent})
          alg->AddObserver(e, obs);
        book.observers[alg] = obs;
      }
    }
  }
  refresh_states();
}

PipelineController::~PipelineController() {
  if (worker_) {
    cancel();
    worker_->wait();
    delete worker_;
    worker_ = nullptr;
  }
}

bool PipelineController::load_input(InputSlot slot, const QString& path) {
  if (is_running()) {
    log(1, QString("%1: not loaded, a run is going (cancel it first)").arg(path));
    return false;
  }
  vtkSmartPointer<vtkPolyData> mesh;
  try {
    mesh = read_polydata(path);
  } catch (const std::exception& e) {
    log(2, QString("could not load %1 as %2: %3 (the previous model is kept)")
               .arg(path, input_name(slot), QString::fromLocal8Bit(e.what())));
    return false;
  }
  // The two poses must be isomorphic: an S1 that cannot be S0's pose is
  // refused when it is loaded (naming both), not at the next run.
  const vtkPolyData* s0 = inputs_[int(InputSlot::S0)];
  const vtkPolyData* s1 = inputs_[int(InputSlot::S1)];
  if (slot == InputSlot::S1 && s0 && mesh->GetNumberOfPoints() != inputs_[int(InputSlot::S0)]->GetNumberOfPoints()) {
    log(2, QString("could not load %1 as S1: it has %2 vertices but S0 (%3) has %4; the poses must have the same "
                   "vertices and faces (the previous S1 is kept)")
               .arg(path)
               .arg(mesh->GetNumberOfPoints())
               .arg(QFileInfo(input_paths_[int(InputSlot::S0)]).fileName())
               .arg(inputs_[int(InputSlot::S0)]->GetNumberOfPoints()));
    return false;
  }
  const int i = int(slot);
  if (slot == InputSlot::S0 && s1 && mesh->GetNumberOfPoints() != inputs_[int(InputSlot::S1)]->GetNumberOfPoints()) {
    // A new source model: its old pose cannot stay.
    log(1, QString("S1 (%1) unloaded: it has %2 vertices, the new S0 %3; load S0's deformed pose")
               .arg(QFileInfo(input_paths_[int(InputSlot::S1)]).fileName())
               .arg(inputs_[int(InputSlot::S1)]->GetNumberOfPoints())
               .arg(mesh->GetNumberOfPoints()));
    inputs_[int(InputSlot::S1)] = nullptr;
    input_paths_[int(InputSlot::S1)].clear();
    pipeline_->producers[int(InputSlot::S1)]->SetOutput(vtkSmartPointer<vtkPolyData>::New());
  }
  inputs_[i] = mesh;
  input_paths_[i] = QFileInfo(path).absoluteFilePath();
  // The cage is built around S0 and T0 (the alignment reads both).
  if (slot == InputSlot::S0 || slot == InputSlot::T0) {
    drop_cage_correction(QString("a new %1 changes the cage").arg(input_name(slot)));
    cagex::vtk::apply_parameters(pipeline_->branches[0], params_[0]);
  }
  auto pipeline_copy = vtkSmartPointer<vtkPolyData>::New();
  pipeline_copy->DeepCopy(mesh);
  pipeline_->producers[i]->SetOutput(pipeline_copy);
  log(0, QString("loaded %1 = %2 (%3 vertices, %4 faces)")
             .arg(input_name(slot), QFileInfo(path).fileName())
             .arg(mesh->GetNumberOfPoints())
             .arg(mesh->GetNumberOfPolys()));
  refresh_states();
  emit inputs_changed();
  return true;
}

QString PipelineController::input_path(InputSlot slot) const { return input_paths_[int(slot)]; }
vtkPolyData* PipelineController::input_mesh(InputSlot slot) const { return inputs_[int(slot)]; }

const std::vector<ParameterSpec>& PipelineController::parameters(StageId stage) const {
  return parameters_[int(stage)];
}

QVariant PipelineController::parameter(StageId stage, const QString& key) const {
  for (const ParameterSpec& p : parameters_[int(stage)])
    if (p.key == key) return p.get();
  return {};
}

bool PipelineController::set_parameter(StageId stage, const QString& key, const QVariant& value) {
  if (is_running()) return false;
  for (const ParameterSpec& p : parameters_[int(stage)]) {
    if (p.key != key) continue;
    const std::string k = key.toStdString();
    try {
      const nlohmann::json v = to_json(p, value);
      cagex::set_parameter(params_[0], k, v, "window");
      if (!comparison_owned(k)) cagex::set_parameter(params_[1], k, v, "window");
    } catch (const cagex::Error& e) {
      log(2, QString::fromStdString(e.what()));
      return false;
    }
    // A new alignment or cage kind makes another cage: the edits of the old
    // one would move the wrong vertices.
    if (stage == StageId::Align || stage == StageId::Cage)
      drop_cage_correction(QString("%1 changes the cage").arg(key));
    for (int b = 0; b < 2; ++b) cagex::vtk::apply_parameters(pipeline_->branches[b], params_[b]);
    RunBook& book = *book_;
    for (int s = int(stage); s < kStageCount; ++s) book.failed[s] = false;
    refresh_states();
    return true;
  }
  return false;
}

PipelineParams PipelineController::params(int branch) const {
  PipelineParams p = params_[branch];
  auto path = [&](InputSlot slot) { return std::filesystem::path(input_path(slot).toStdString()); };
  p.s0 = path(InputSlot::S0);
  p.s1 = path(InputSlot::S1);
  if (!input_path(InputSlot::T0).isEmpty()) p.t0 = {path(InputSlot::T0)};
  if (!input_path(InputSlot::Reference).isEmpty()) p.reference = {path(InputSlot::Reference)};
  return p;
}

void PipelineController::set_params(const PipelineParams& params) {
  if (is_running()) return;
  PipelineParams b = params;
  b.coords = params_[1].coords;  // the comparison's own settings
  b.cage.kind = params_[1].cage.kind;
  b.cage_correction.clear();  // made on A's cage
  params_ = {params, b};
  for (int i = 0; i < 2; ++i) cagex::vtk::apply_parameters(pipeline_->branches[i], params_[i]);
  for (bool& f : book_->failed) f = false;
  refresh_states();
  emit params_replaced();
}

void PipelineController::set_comparison(bool on) {
  if (on == comparison_ || is_running()) return;
  comparison_ = on;
  refresh_states();
}

namespace {
const char* comparison_key(const QString& key) {
  if (key == "coords") return "coordinates.kind";
  if (key == "cage") return "cage.kind";
  return nullptr;
}
}  // namespace

bool PipelineController::set_comparison_setting(const QString& key, const QVariant& value) {
  if (is_running()) return false;
  const char* k = comparison_key(key);
  if (!k) return false;
  try {
    cagex::set_parameter(params_[1], k, value.toString().toStdString(), "comparison");
  } catch (const cagex::Error& e) {
    log(2, QString::fromStdString(e.what()));
    return false;
  }
  cagex::vtk::apply_parameters(pipeline_->branches[1], params_[1]);
  refresh_states();
  return true;
}

QVariant PipelineController::comparison_setting(const QString& key) const {
  const char* k = comparison_key(key);
  return k ? to_variant(get_parameter(params_[1], k)) : QVariant();
}

bool PipelineController::inputs_complete() const {
  return inputs_[0] && inputs_[1] && inputs_[2];
}

bool PipelineController::anything_out_of_date() const {
  for (const NodeStatus& s : status_)
    if (s.state == NodeState::OutOfDate || s.state == NodeState::Failed) return true;
  return false;
}

void PipelineController::refresh_states() {
  RunBook& book = *book_;
  const int branches = comparison_ ? 2 : 1;
  bool upstream_stale = false;
  for (int s = 0; s < kStageCount; ++s) {
    NodeStatus& st = status_[s];
    const NodeState before = st.state;
    if (!inputs_complete()) {
      st.state = NodeState::Empty;
    } else if (s == 0) {
      bool stale = false;
      for (int i = 0; i < 3; ++i) {
        auto it = book.run_mtime.find(pipeline_->producers[i]);
        stale |= it == book.run_mtime.end() || pipeline_->producers[i]->GetMTime() > it->second;
      }
      st.state = stale ? NodeState::OutOfDate : NodeState::UpToDate;
      upstream_stale = stale;
    } else {
      bool stale = upstream_stale;
      for (int b = 0; b < branches; ++b)
        for (vtkAlgorithm* alg : stage_algorithms(pipeline_->branches[b], stage_at(s))) {
          auto it = book.run_mtime.find(alg);
          stale |= it == book.run_mtime.end() || alg->GetMTime() > it->second;
        }
      if (book.failed[s]) st.state = NodeState::Failed;
      else if (stale) st.state = NodeState::OutOfDate;
      else if (!book.warnings[s].isEmpty()) st.state = NodeState::Warning;
      else st.state = NodeState::UpToDate;
      upstream_stale = stale;
    }
    if (st.state != before) emit status_changed(stage_at(s));
  }
}

QString PipelineController::branch_label(int branch) const {
  return QString("%1, %2 cage").arg(QString(cagex::to_string(params_[branch].coords)).toUpper(),
                                    QString(cagex::to_string(params_[branch].cage.kind)));
}

QString PipelineController::where_of(int branch, StageId stage) const {
  if (!comparison_) return stage_name(stage);
  return QString("%1 (%2) / %3").arg(branch == 0 ? "A" : "B", branch_label(branch), stage_name(stage));
}

bool PipelineController::run() {
  if (worker_) return false;
  if (!inputs_complete()) {
    log(1, "run: load S0, S1 and T0 first");
    return false;
  }
  refresh_states();
  if (!anything_out_of_date()) return false;
  RunBook& book = *book_;
  book.run_seconds = {};
  book.executed = {};
  book.failed = {};
  for (auto& w : book.warnings) w.clear();
  for (auto& [alg, obs] : book.observers) obs->failed = obs->started = obs->completed = obs->running = false;
  cancel_requested_ = false;
  book.cancel = false;

  auto state = std::make_shared<RunState>();
  state->compare = comparison_;
  for (int b = 0; b < 2; ++b) state->params[b] = params(b);
  // The reference's conversion is the worker's (a GUI-owned copy that no
  // one changes while the run goes: loading is refused meanwhile).
  vtkSmartPointer<vtkPolyData> reference_mesh = inputs_[int(InputSlot::Reference)];
  for (auto& branch : state->seconds) branch.fill(-1.0);
  state->previous = book.branch_seconds;
  run_ = state;
  StagePipeline* p = pipeline_.get();
  const std::array<QString, 2> labels{{branch_label(0), branch_label(1)}};
  // The worker: the GUI thread does not touch the pipeline until it ends.
  worker_ = QThread::create([p, state, labels, reference_mesh] {
    if (reference_mesh) {
      try {
        state->reference = std::make_shared<const SurfaceMesh>(cagex::vtk::from_polydata(reference_mesh, "reference"));
      } catch (const std::exception&) {
        // Not a mesh the error measure can use: the run goes on without it (as before, when loaded).
      }
    }
    for (int b = 0; b < (state->compare ? 2 : 1); ++b) {
      cagex::vtk::StageBranch& branch = p->branches[b];
      const auto start = Clock::now();
      vtkAlgorithm* interp = branch.interpolate;
      bool ok = true;
      std::vector<vtkSmartPointer<vtkPolyData>> frames;
      const int n = cagex::vtk::frame_count(branch);
      for (int i = 0; i < n && ok && !state->cancel; ++i) {
        ok = cagex::vtk::update_frame(branch, i);
        auto frame = vtkSmartPointer<vtkPolyData>::New();
        if (auto* out = vtkPolyData::SafeDownCast(interp->GetOutputDataObject(0))) frame->DeepCopy(out);
        frames.push_back(frame);
      }
      // T1's folds: warnings by cagex run's rule (pipeline.h).
      const bool folds_repaired =
          !cagex::t1_folds_are_warnings(branch.refine->GetEnabled(), branch.refine->GetResult());
      QStringList fold_warnings;
      for (const std::string& w : branch.transfer->GetCheck().fold_warnings) fold_warnings << QString::fromStdString(w);
      for (int s = 0; s < kStageCount; ++s)
        for (vtkAlgorithm* alg : stage_algorithms(branch, stage_at(s))) {
          ok = ok && alg->GetAbortExecute() == 0;
          for (auto& w : attached_warnings(alg)) {
            if (folds_repaired && alg == branch.transfer.Get() && fold_warnings.contains(w)) continue;
            state->results[b].warnings << w;
            // Posted again only by a stage that ran again (an omega change
            // does not repost the transfer's warnings).
            if (state->seconds[b][s] >= 0 && !state->warnings[b][s].contains(w)) state->warnings[b][s] << w;
          }
        }
      BranchResults& r = state->results[b];
      r.aligned_s0 = copy_of(branch.align->GetOutputPort(0));
      r.aligned_s1 = copy_of(branch.align->GetOutputPort(1));
      r.cage = copy_of(branch.cage->GetOutputPort());
      r.deformed_cage = copy_of(branch.correct->GetOutputPort());  // the fit plus the user's correction
      r.t1 = copy_of(branch.transfer->GetOutputPort());
      r.t_op = copy_of(branch.detail->GetOutputPort());
      r.local_cages_rest = r.local_cages_deformed = nullptr;
      if (branch.transfer->GetLocalApplied() && branch.transfer->GetLocalCages().caged_parts > 0) {
        const LocalCages& lc = branch.transfer->GetLocalCages();
        r.local_cages_rest = boxes_polydata(lc.rest_cages);
        r.local_cages_deformed = boxes_polydata(lc.deformed_cages);
      }
      r.params = state->params[b];
      // What the branch's stages cost: this run's, or their last run's.
      std::vector<std::pair<std::string, double>> stage_seconds;
      r.seconds = 0;
      for (int s = 1; s < kStageCount; ++s) {
        const double sec = state->seconds[b][s] >= 0 ? state->seconds[b][s] : state->previous[b][s];
        if (sec < 0) continue;
        stage_seconds.emplace_back(stage_seconds_key(stage_at(s)), sec);
        r.seconds += sec;
      }
      if (ok && !state->cancel) {
        try {
          auto result = std::make_shared<PipelineResult>(cagex::vtk::collect_result(branch, state->reference.get()));
          result->stage_seconds = std::move(stage_seconds);
          try {
            r.metrics = std::make_shared<const nlohmann::json>(metrics_json(r.params, *result));
          } catch (const std::exception&) {
            r.metrics = nullptr;  // the Metrics dock shows none
          }
          r.result = std::move(result);
          if (b == 0) {  // what the cage editing's preview multiplies (preview_cage)
            r.target_coordinates = std::make_shared<const CageCoordinates>(
                cagex::vtk::coordinates_of(branch.coords_target->GetOutputDataObject(0), "T0"));
            r.rest_cage = std::make_shared<const Cage>(cagex::vtk::cage_from_polydata(
                vtkPolyData::SafeDownCast(branch.cage->GetOutputDataObject(0)), "cage"));
            r.fitted_cage = cagex::vtk::points_of(vtkPolyData::SafeDownCast(branch.fit->GetOutputDataObject(0)));
            r.local_cages = branch.transfer->GetLocalApplied()
                                ? std::make_shared<const LocalCages>(branch.transfer->GetLocalCages())
                                : nullptr;
          }
        } catch (const std::exception&) {
          ok = false;  // the filters reported why
        }
      }
      r.frames = std::move(frames);
      r.run_seconds = std::chrono::duration<double>(Clock::now() - start).count();
      r.label = labels[b];
      state->branch_ok[b] = ok && !state->cancel && r.t_op;
    }
  });
  connect(worker_, &QThread::finished, this, &PipelineController::on_worker_done, Qt::QueuedConnection);
  emit run_started();
  emit progress(0.0, "running");
  worker_->start();
  return true;
}

void PipelineController::cancel() {
  if (!worker_) return;
  cancel_requested_ = true;
  book_->cancel = true;
  if (run_) run_->cancel = true;
  // The running filter polls its abort flag (vtkAlgorithm::AbortExecute);
  // the others are left alone: setting the flag modifies a filter, and VTK
  // would execute again the finished ones whose outputs are kept (issue 18).
  // A filter that starts after this gets the flag at its first progress
  // report (StageObserver); the frame loop stops.
  for (auto& branch : pipeline_->branches)
    for (int s = 0; s < kStageCount; ++s)
      for (vtkAlgorithm* alg : stage_algorithms(branch, stage_at(s)))
        if (book_->observers[alg]->running) alg->SetAbortExecute(1);
  log(1, "cancelling the run");
}

void PipelineController::on_worker_done() {
  // Let the queued observer events of the worker arrive first.
  QCoreApplication::sendPostedEvents(this);
  worker_->wait();
  delete worker_;
  worker_ = nullptr;
  std::shared_ptr<RunState> state = std::move(run_);
  RunBook& book = *book_;
  const int branches = state->compare ? 2 : 1;
  bool ok = !cancel_requested_;
  for (int b = 0; b < branches; ++b) ok = ok && state->branch_ok[b];
  for (int s = 1; s < kStageCount; ++s) ok = ok && !book.failed[s];
  if (cancel_requested_) {
    // Issue 18: the filters that ended before the cancel keep their outputs
    // (up to date: the next run does not repeat them); the one that was
    // stopped is marked modified, so that it and what follows run again.
    bool inputs_consumed = true;
    for (int b = 0; b < 2; ++b)
      for (int s = 1; s < kStageCount; ++s)
        for (vtkAlgorithm* alg : stage_algorithms(pipeline_->branches[b], stage_at(s))) {
          alg->SetAbortExecute(0);
          if (b >= branches) continue;
          const StageObserver& obs = *book.observers[alg];
          // The interpolation runs once per frame and its frames are handed
          // over with a complete run only: after a cancel it runs again.
          const bool done = obs.completed && stage_at(s) != StageId::Interpolate;
          if (obs.started && done) book.run_mtime[alg] = alg->GetMTime();
          else if (obs.started) alg->Modified();
          if (stage_at(s) == StageId::Align) inputs_consumed = inputs_consumed && obs.completed;
        }
    // The alignment read the inputs as they are now.
    if (inputs_consumed)
      for (auto& producer : pipeline_->producers) book.run_mtime[producer] = producer->GetMTime();
    // The warnings of the stages that ran and stay up to date.
    for (int s = 1; s < kStageCount; ++s) {
      bool current = true;
      for (int b = 0; b < branches; ++b)
        for (vtkAlgorithm* alg : stage_algorithms(pipeline_->branches[b], stage_at(s))) {
          auto it = book.run_mtime.find(alg);
          current = current && it != book.run_mtime.end() && it->second == alg->GetMTime();
        }
      if (!current) continue;
      for (int b = 0; b < branches; ++b)
        for (const QString& w : state->warnings[b][s]) {
          log(1, QString("%1: %2").arg(where_of(b, stage_at(s)), w));
          book.warnings[s] << w;
          status_[s].message = w;
        }
    }
    log(1, "run cancelled: the last good results stay in place");
  } else {
    for (int b = 0; b < branches; ++b) {
      for (int s = 1; s < kStageCount; ++s) {
        if (book.failed[s]) continue;
        bool upstream_failed = false;
        for (int u = 1; u < s; ++u) upstream_failed |= book.failed[u];
        if (upstream_failed) continue;
        for (vtkAlgorithm* alg : stage_algorithms(pipeline_->branches[b], stage_at(s)))
          book.run_mtime[alg] = alg->GetMTime();
      }
    }
    bool any_failed = false;
    for (int s = 1; s < kStageCount; ++s) any_failed |= book.failed[s];
    if (!any_failed)
      for (auto& producer : pipeline_->producers) book.run_mtime[producer] = producer->GetMTime();
    // Warnings the filters attached to their outputs (points outside the
    // cage, a self-intersecting deformed cage, inverted faces), on their
    // node, named by branch and stage.
    for (int b = 0; b < branches; ++b)
      for (int s = 1; s < kStageCount; ++s)
        for (const QString& w : state->warnings[b][s]) {
          log(1, QString("%1: %2").arg(where_of(b, stage_at(s)), w));
          book.warnings[s] << w;
          status_[s].message = w;
        }
    for (int b = 0; b < branches; ++b) {
      if (!state->branch_ok[b]) continue;
      results_[b] = state->results[b];
      for (int s = 1; s < kStageCount; ++s)
        if (state->seconds[b][s] >= 0) book.branch_seconds[b][s] = state->seconds[b][s];
    }
    if (!ok) log(2, "run failed: the last good results stay in place");
  }
  for (int s = 1; s < kStageCount; ++s)
    if (book.executed[s]) status_[s].last_seconds = book.run_seconds[s];
  refresh_states();
  for (int s = 0; s < kStageCount; ++s) emit status_changed(stage_at(s));
  if (ok) {
    double total = 0;
    for (int s = 1; s < kStageCount; ++s) total += book.executed[s] ? book.run_seconds[s] : 0;
    log(0, QString("run finished in %1 s").arg(total, 0, 'f', 3));
    emit results_changed();
  }
  emit progress(1.0, ok ? "done" : "stopped");
  emit run_finished(ok);
}

bool PipelineController::can_edit_cage() const {
  const BranchResults& r = results_[0];
  return r.target_coordinates && r.rest_cage && r.t1 && r.deformed_cage &&
         r.fitted_cage.rows() == r.rest_cage->num_vertices() &&
         r.target_coordinates->phi.rows() == r.t1->GetNumberOfPoints() &&
         r.deformed_cage->GetNumberOfPoints() == r.fitted_cage.rows();
}

namespace {
// Overwrites the points of a shown copy (same count), so that the mappers
// showing it redraw without a new actor.
void write_points(vtkPolyData* pd, const Eigen::MatrixX3d& V) {
  vtkPoints* points = pd->GetPoints();
  for (Eigen::Index i = 0; i < V.rows(); ++i) points->SetPoint(i, V(i, 0), V(i, 1), V(i, 2));
  points->Modified();
  pd->Modified();
}
}  // namespace

bool PipelineController::preview_cage(const CageCorrection& correction) {
  if (!can_edit_cage()) return false;
  QElapsedTimer timer;
  timer.start();
  BranchResults& r = results_[0];
  Eigen::MatrixX3d V;
  try {
    V = cagex::corrected_cage(r.fitted_cage, correction);
  } catch (const cagex::Error& e) {
    log(2, QString::fromStdString(e.what()));
    return false;
  }
  // The transfer stage's product (paper Eq. 4) on the run's own coordinates,
  // blended with the run's local cages. The run that follows the edit fits
  // the local cages again on the corrected cage (it ranks the parts by the
  // global cage's residual), which can cage another set of parts.
  Eigen::MatrixX3d T1 = cagex::transfer(*r.target_coordinates, *r.rest_cage, V);
  if (r.local_cages) T1 = cagex::blend_local_cages(*r.local_cages, T1);
  write_points(r.deformed_cage, V);
  write_points(r.t1, T1);
  preview_seconds_ = timer.nsecsElapsed() * 1e-9;
  emit preview_changed();
  return true;
}

Eigen::MatrixX3d PipelineController::edited_cage() const {
  const BranchResults& r = results_[0];
  return r.deformed_cage ? cagex::vtk::points_of(r.deformed_cage) : Eigen::MatrixX3d(0, 3);
}

void PipelineController::drop_cage_correction(const QString& why) {
  if (params_[0].cage_correction.empty()) return;
  params_[0].cage_correction.clear();
  log(1, QString("cage edits reset: %1 (they were made on the old one)").arg(why));
  preview_cage({});
}

bool PipelineController::set_cage_correction(const CageCorrection& correction) {
  if (is_running()) {
    log(1, "cage edit: not applied, a run is going (cancel it first)");
    return false;
  }
  const BranchResults& r = results_[0];
  if (r.fitted_cage.rows() > 0) {
    try {
      (void)cagex::corrected_cage(r.fitted_cage, correction);
    } catch (const cagex::Error& e) {
      log(2, QString::fromStdString(e.what()));
      return false;
    }
  }
  params_[0].cage_correction = correction;
  cagex::vtk::apply_parameters(pipeline_->branches[0], params_[0]);
  for (int s = int(StageId::Transfer); s < kStageCount; ++s) book_->failed[s] = false;
  refresh_states();
  preview_cage(correction);
  return true;
}

bool PipelineController::wait_for_run(int msec) {
  if (!worker_) return true;
  QEventLoop loop;
  QTimer timer;
  timer.setSingleShot(true);
  connect(&timer, &QTimer::timeout, &loop, &QEventLoop::quit);
  connect(this, &PipelineController::run_finished, &loop, &QEventLoop::quit);
  timer.start(msec);
  loop.exec();
  return worker_ == nullptr;
}

}  // namespace cagex::ui
