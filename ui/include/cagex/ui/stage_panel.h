// Property panel of one stage, bound to that stage's filter(s) through the
// controller's ParameterSpecs: update_widget_from_filter() refreshes the
// widgets from the filter, editing writes through at once (cheap: it only
// marks the filter modified), Apply runs what is out of date.
#pragma once

#include <QWidget>

#include <map>

#include "cagex/ui/pipeline_controller.h"

class QCheckBox;
class QFormLayout;
class QLabel;

namespace cagex::ui {

class EditHistory;

class StagePanel : public QWidget {
  Q_OBJECT
 public:
  StagePanel(PipelineController* controller, StageId stage, QWidget* parent = nullptr);
  StageId stage() const { return stage_; }
  void update_widget_from_filter();
  // The editor of a parameter (QDoubleSpinBox, QSpinBox, QComboBox,
  // QCheckBox or QLineEdit), for tests.
  QWidget* editor(const QString& key) const;
  bool auto_apply() const;
  void set_auto_apply(bool on);
  // Edits go through the window's undo history (one step each) when set.
  void set_history(EditHistory* history) { history_ = history; }

 signals:
  void apply_requested();

 private:
  void edited(const QString& key, const QVariant& value);
  void update_status();
  void update_inputs();  // the Inputs panel: each loaded file, its counts and face types

  PipelineController* controller_;
  EditHistory* history_ = nullptr;
  StageId stage_;
  std::map<QString, QWidget*> editors_;
  QLabel* status_ = nullptr;
  QLabel* inputs_ = nullptr;
  QCheckBox* auto_apply_ = nullptr;
  bool updating_ = false;
};

}  // namespace cagex::ui
