// The main window's Edit menu: undo and redo of every parameter and cage
// edit (EditHistory), and the cage editing in the T1 view (CageEditor).
#include <QAction>
#include <QFileDialog>
#include <QMenuBar>
#include <QTimer>
#include <QUndoStack>

#include "cagex/ui/cage_editor.h"
#include "cagex/ui/edit_history.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/ui/view_area.h"

namespace cagex::ui {

void MainWindow::build_edit_menu() {
  QMenu* edit = menuBar()->addMenu("&Edit");
  QUndoStack* stack = history_->stack();
  auto* undo = edit->addAction("&Undo");
  undo->setObjectName("edit.undo");
  undo->setShortcut(QKeySequence::Undo);
  auto* redo = edit->addAction("&Redo");
  redo->setObjectName("edit.redo");
  redo->setShortcuts(
      {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
  connect(undo, &QAction::triggered, history_, &EditHistory::undo);
  connect(redo, &QAction::triggered, history_, &EditHistory::redo);
  // Named after the step; off while a run is going (the controller takes no
  // value then).
  auto update = [this, stack, undo, redo] {
    const bool idle = !controller_->is_running();
    undo->setEnabled(idle && stack->canUndo());
    redo->setEnabled(idle && stack->canRedo());
    undo->setText(stack->canUndo() ? QString("&Undo %1").arg(stack->undoText()) : QString("&Undo"));
    redo->setText(stack->canRedo() ? QString("&Redo %1").arg(stack->redoText()) : QString("&Redo"));
  };
  connect(stack, &QUndoStack::indexChanged, this, update);
  connect(stack, &QUndoStack::cleanChanged, this, update);
  connect(controller_, &PipelineController::run_started, this, update);
  connect(controller_, &PipelineController::run_finished, this, update);
  update();
  edit->addSeparator();

  auto* cage = edit->addAction("Edit &cage vertices in the T1 view");
  cage->setObjectName("edit.cage");
  cage->setCheckable(true);
  cage->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  cage->setToolTip("Drag the deformed cage's vertices in the T1 view; T1 follows (Ctrl+K)");
  connect(cage, &QAction::toggled, this, [this](bool on) {
    if (on && !views_->is_visible_in_layout(ViewArea::Transfer))
      views_->set_active_view(ViewArea::Transfer);
    cage_editor_->set_enabled(on);
    if (on && !controller_->can_edit_cage())
      log_->append(1, "cage editing: run the pipeline first (F5)");
  });
  auto* reset = edit->addAction("Rese&t cage edits");
  reset->setObjectName("edit.reset_cage");
  connect(reset, &QAction::triggered, this, [this] {
    if (cage_editor_->reset()) return;
    if (controller_->is_running())
      log_->append(1, "cage editing: not reset, a run is going (cancel it first)");
    else
      log_->append(0, "cage editing: the cage is the fit's (nothing to reset)");
  });
  auto* save = edit->addAction("Sa&ve edited cage...");
  save->setObjectName("edit.save_cage");
  connect(save, &QAction::triggered, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, "Save the edited deformed cage", "cage_edited.obj",
                                     "Meshes (*.obj *.off *.ply *.stl)");
    if (path.isEmpty()) return;
    QString error;
    if (cage_editor_->save_edited_cage(path, &error))
      log_->append(0, QString("edited cage %1").arg(path));
    else
      log_->append(2, QString("%1: could not write the cage: %2").arg(path, error));
  });

  // After a cage edit (or its undo) the stages from the transfer on run
  // again in the background, when the window runs by itself.
  connect(history_, &EditHistory::cage_edited, this, [this] {
    if (options_.auto_run) QTimer::singleShot(0, this, [this] { run(); });
  });
  connect(history_, &EditHistory::parameter_restored, this,
          [this](StageId s) { panels_[int(s)]->update_widget_from_filter(); });
}

}  // namespace cagex::ui
