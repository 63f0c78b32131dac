#include "cagex/ui/edit_history.h"

#include <QElapsedTimer>
#include <QUndoCommand>
#include <QUndoStack>

namespace cagex::ui {

namespace {

constexpr int kParameterCommandId = 1801;
constexpr qint64 kMergeMs = 1000;

// One parameter edit: old -> value of stage's key. push() calls redo() at
// once; the value is already set then (EditHistory::set_parameter set it to
// know that the controller takes it), so the first redo does nothing.
class ParameterCommand : public QUndoCommand {
 public:
  ParameterCommand(EditHistory* history, StageId stage, QString key, QVariant before, QVariant after)
      : history_(history), stage_(stage), key_(std::move(key)), before_(std::move(before)),
        after_(std::move(after)) {
    clock_.start();
    update_text();
  }
  int id() const override { return kParameterCommandId; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = static_cast<const ParameterCommand*>(other);
    if (o->key_ != key_ || o->stage_ != stage_ || clock_.elapsed() > kMergeMs) return false;
    after_ = o->after_;
    clock_.restart();
    update_text();
    setObsolete(after_ == before_);
    return true;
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
  void set(const QVariant& v) {
    history_->controller()->set_parameter(stage_, key_, v);
    emit history_->parameter_restored(stage_);
  }
  void update_text() { setText(QString("%1 = %2").arg(key_, after_.toString())); }

  EditHistory* history_;
  StageId stage_;
  QString key_;
  QVariant before_, after_;
  QElapsedTimer clock_;
  bool first_ = true;
};

class CageCommand : public QUndoCommand {
 public:
  CageCommand(EditHistory* history, CageCorrection before, CageCorrection after, const QString& text)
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
  if (!controller_->set_parameter(stage, key, value)) return false;
  const QVariant after = controller_->parameter(stage, key);
  if (after != before) stack_->push(new ParameterCommand(this, stage, key, before, after));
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
