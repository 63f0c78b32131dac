#include "cagex/ui/edit_history.h"

#include <QElapsedTimer>
#include <QUndoCommand>
#include <QUndoStack>
#include <optional>

namespace cagex::ui {

namespace {

constexpr int kParameterCommandId = 1801;
constexpr qint64 kMergeMs = 1000;

// One parameter edit: old -> value of stage's key. push() calls redo() at
// once; the value is already set then (EditHistory::set_parameter set it to
// know that the controller takes it), so the first redo does nothing.
class ParameterCommand : public QUndoCommand {
 public:
  // cage_before: the cage correction before the edit, when the edit reset it
  // (a parameter that changes the cage); undo puts it back.
  ParameterCommand(EditHistory* history, StageId stage, QString key, QVariant before,
                   QVariant after, std::optional<CageCorrection> cage_before)
      : history_(history),
        stage_(stage),
        key_(std::move(key)),
        before_(std::move(before)),
        after_(std::move(after)),
        cage_before_(std::move(cage_before)) {
    clock_.start();
    update_text();
  }
  int id() const override { return kParameterCommandId; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const ParameterCommand*>(other);
    if (o->key_ != key_ || o->stage_ != stage_ || clock_.elapsed() > kMergeMs || o->cage_before_)
      return false;
    after_ = o->after_;
    clock_.restart();
    update_text();
    setObsolete(after_ == before_);
    return true;
  }
  void undo() override {
    set(before_);
    if (cage_before_) {
      history_->controller()->set_cage_correction(*cage_before_);
      emit history_->cage_edited();
    }
  }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    set(after_);  // resets the cage correction again where the edit did
  }

 private:
  void set(const QVariant& v) {
    history_->controller()->set_parameter(stage_, key_, v);
    emit history_->parameter_restored(stage_);
  }
  void update_text() { setText(QString("%1 = %2").arg(key_, after_.toString())); }

  EditHistory* history_;
  StageId stage_;
  QString key_;
  QVariant before_, after_;
  std::optional<CageCorrection> cage_before_;
  QElapsedTimer clock_;
  bool first_ = true;
};

class CageCommand : public QUndoCommand {
 public:
  CageCommand(EditHistory* history, CageCorrection before, CageCorrection after,
              const QString& text)
      : history_(history), before_(std::move(before)), after_(std::move(after)) {
    setText(text);
  }
  void undo() override { set(before_); }
  void redo() override {
    if (first_) {
      first_ = false;
      return;
    }
    set(after_);
  }

 private:
  void set(const CageCorrection& c) {
    history_->controller()->set_cage_correction(c);
    emit history_->cage_edited();
  }
  EditHistory* history_;
  CageCorrection before_, after_;
  bool first_ = true;
};

}  // namespace

EditHistory::EditHistory(PipelineController* controller, QObject* parent)
    : QObject(parent), controller_(controller), stack_(new QUndoStack(this)) {
  // A project replaces every parameter and the cage it was edited on: the
  // steps before it no longer apply.
  connect(controller_, &PipelineController::params_replaced, stack_, &QUndoStack::clear);
}

bool EditHistory::set_parameter(StageId stage, const QString& key, const QVariant& value) {
  const QVariant before = controller_->parameter(stage, key);
  const CageCorrection cage_before = controller_->cage_correction();
  if (!controller_->set_parameter(stage, key, value)) return false;
  const QVariant after = controller_->parameter(stage, key);
  std::optional<CageCorrection> reset;
  if (!(controller_->cage_correction() == cage_before)) reset = cage_before;
  if (after != before || reset)
    stack_->push(new ParameterCommand(this, stage, key, before, after, std::move(reset)));
  return true;
}

bool EditHistory::set_cage_correction(const CageCorrection& correction, const QString& text) {
  const CageCorrection before = controller_->cage_correction();
  if (!controller_->set_cage_correction(correction)) return false;
  if (!(correction == before)) stack_->push(new CageCommand(this, before, correction, text));
  emit cage_edited();
  return true;
}

bool EditHistory::undo() {
  if (controller_->is_running() || !stack_->canUndo()) return false;
  stack_->undo();
  return true;
}

bool EditHistory::redo() {
  if (controller_->is_running() || !stack_->canRedo()) return false;
  stack_->redo();
  return true;
}

}  // namespace cagex::ui
