#include "cagex/ui/reactions.h"

#include <QAction>
#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QSpinBox>
#include <QTimer>

#include <vtkPolyData.h>

#include "cagex/ui/main_window.h"

namespace cagex::ui {

Reaction::Reaction(QAction* action, MainWindow* window)
    : QObject(action), window_(window), action_(action) {
  connect(action, &QAction::triggered, this, [this] { on_triggered(); });
  PipelineController* c = window->controller();
  for (auto signal : {&PipelineController::run_started, &PipelineController::inputs_changed,
                      &PipelineController::results_changed})
    connect(c, signal, this, [this] { update_enable_state(); });
  connect(c, &PipelineController::run_finished, this, [this] { update_enable_state(); });
  connect(c, &PipelineController::status_changed, this, [this] { update_enable_state(); });
  QTimer::singleShot(0, this, [this] { update_enable_state(); });
}

void Reaction::update_enable_state() { action_->setEnabled(!window_->controller()->is_running()); }

static const char* kMeshFilter = "Meshes (*.obj *.off *.ply *.stl *.vtp);;All files (*)";

void OpenInputReaction::on_triggered() {
  const QString path = QFileDialog::getOpenFileName(
      window_, QString("Open %1").arg(input_name(slot_)), QString(), kMeshFilter);
  if (!path.isEmpty()) window_->load_input(slot_, path);
}

void OpenProjectReaction::on_triggered() {
  const QString path =
      QFileDialog::getOpenFileName(window_, "Open project", QString(), "Projects (*.json)");
  if (!path.isEmpty()) window_->open_project(path);
}

void SaveProjectReaction::on_triggered() {
  QString path = save_as_ ? QString() : window_->project_path();
  if (path.isEmpty())
    path = QFileDialog::getSaveFileName(window_, "Save project", QString(), "Projects (*.json)");
  if (!path.isEmpty()) window_->save_project(path);
}

void OpenExampleReaction::on_triggered() { window_->open_example(true); }

void ExportMeshesReaction::on_triggered() {
  const QString dir = QFileDialog::getExistingDirectory(window_, "Export result meshes into");
  if (!dir.isEmpty()) window_->export_results(dir);
}
void ExportMeshesReaction::update_enable_state() {
  action_->setEnabled(!window_->controller()->is_running() && window_->controller()->results(0).t_op);
}

void ScreenshotReaction::on_triggered() {
  QDialog dialog(window_);
  dialog.setWindowTitle("Screenshot");
  auto* form = new QFormLayout(&dialog);
  auto* magnification = new QSpinBox(&dialog);
  magnification->setRange(1, 8);
  auto* whole = new QCheckBox("All views of the layout", &dialog);
  whole->setChecked(true);
  auto* transparent = new QCheckBox("Transparent background", &dialog);
  form->addRow("Magnification", magnification);
  form->addRow(whole);
  form->addRow(transparent);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  const QString path = QFileDialog::getSaveFileName(window_, "Save screenshot", "cage-explorer.png",
                                                    "PNG images (*.png)");
  if (!path.isEmpty())
    window_->save_screenshot(path, whole->isChecked(), magnification->value(), transparent->isChecked());
}

void RunReaction::on_triggered() { window_->run(); }
void RunReaction::update_enable_state() {
  PipelineController* c = window_->controller();
  action_->setEnabled(!c->is_running() && c->inputs_complete());
}

void CancelReaction::on_triggered() { window_->controller()->cancel(); }
void CancelReaction::update_enable_state() { action_->setEnabled(window_->controller()->is_running()); }

void ViewReaction::on_triggered() { apply_(action_->isChecked()); }
void ViewReaction::update_enable_state() {
  action_->setEnabled(always_ || !window_->controller()->is_running());
}

}  // namespace cagex::ui
