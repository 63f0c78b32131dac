// Undo and redo of the user's edits (one QUndoStack, the Edit menu's Undo
// and Redo): every parameter edit in the property panels and every cage edit
// (a dragged vertex, a reset). Each step sets its value back through the
// controller, so an undone edit marks its stage out of date as the edit did;
// the panels show the restored value (parameter_restored).
#pragma once

#include <QObject>
#include <QString>
#include <QVariant>

#include "cagex/ui/pipeline_controller.h"

class QUndoStack;

namespace cagex::ui {

class EditHistory : public QObject {
  Q_OBJECT
 public:
  explicit EditHistory(PipelineController* controller, QObject* parent = nullptr);
  QUndoStack* stack() const { return stack_; }
  PipelineController* controller() const { return controller_; }

  // The controller's set_parameter; when it takes the value, one step (the
  // old value -> value). Edits of one key in a row, less than a second
  // apart (a typed number, a held spin-box arrow), make one step.
  bool set_parameter(StageId stage, const QString& key, const QVariant& value);
  // The controller's set_cage_correction, one step named text ("Move cage
  // vertex 12", "Reset cage edits").
  bool set_cage_correction(const CageCorrection& correction, const QString& text);
  // Undo and redo, refused (false) while a run is going: the controller
  // would refuse to set the value.
  bool undo();
  bool redo();

 signals:
  void parameter_restored(cagex::ui::StageId stage);  // undo or redo set a parameter of stage
  void cage_edited();  // the cage correction changed (an edit, its undo or redo)

 private:
  PipelineController* controller_;
  QUndoStack* stack_;
};

}  // namespace cagex::ui
