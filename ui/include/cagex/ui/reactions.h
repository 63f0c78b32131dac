// One small object per user action (ParaView's pqReaction): it owns what the
// action does (on_triggered) and when it is possible (update_enable_state),
// so that MainWindow only creates them.
#pragma once

#include <QObject>
#include <QString>

#include <functional>

#include "cagex/ui/pipeline_controller.h"
#include "cagex/ui/view_area.h"

class QAction;

namespace cagex::ui {

class MainWindow;

// The cagex command-line program: beside the window's program (build:
// app/cagex next to app/cage-explorer/; installed: bin/), else on PATH;
// empty when there is none. The report and the study run it as a child process.
QString cagex_program();

class Reaction : public QObject {
  Q_OBJECT
 public:
  Reaction(QAction* action, MainWindow* window);
  QAction* action() const { return action_; }

 protected:
  virtual void on_triggered() = 0;
  virtual void update_enable_state();  // default: disabled while a run is going
  MainWindow* window_;
  QAction* action_;
};

class OpenInputReaction : public Reaction {
 public:
  OpenInputReaction(QAction* a, MainWindow* w, InputSlot slot) : Reaction(a, w), slot_(slot) {}
 protected:
  void on_triggered() override;
 private:
  InputSlot slot_;
};

class OpenProjectReaction : public Reaction {
 public:
  using Reaction::Reaction;
  // Opens a project file (lib/core project.h, the command line's; plus the
  // "view" object only the window reads): loads its inputs, sets the
  // parameters and the view, runs if the window auto-runs. Errors go to the log.
  static bool open(MainWindow& window, const QString& path);
 protected:
  void on_triggered() override;
};

class SaveProjectReaction : public Reaction {
 public:
  SaveProjectReaction(QAction* a, MainWindow* w, bool save_as) : Reaction(a, w), save_as_(save_as) {}
  // Writes the project atomically: the parameters (paths relative to it) and the view.
  static bool save(MainWindow& window, const QString& path);
 protected:
  void on_triggered() override;
 private:
  bool save_as_;
};

class OpenExampleReaction : public Reaction {
 public:
  using Reaction::Reaction;
 protected:
  void on_triggered() override;
};

class ExportMeshesReaction : public Reaction {
 public:
  using Reaction::Reaction;
  // The files `cagex run` writes for the same project (write_pipeline_outputs);
  // in comparison mode branch B's go into folder/B.
  static bool export_to(MainWindow& window, const QString& folder);
 protected:
  void on_triggered() override;
  void update_enable_state() override;
};

// File > Export animation...: the dialog (animation_export.h), then the
// export in the background; disabled, with the reason as its tooltip, when
// there is no animation to export.
class ExportAnimationReaction : public Reaction {
 public:
  using Reaction::Reaction;
 protected:
  void on_triggered() override;
  void update_enable_state() override;
};

// File > Report...: the document `cagex report` writes (HTML and PDF), of the
// current results: they are exported (ExportMeshesReaction::export_to) into
// "<stem>_run/" beside the HTML (branch B into its B/), and `cagex report`
// runs on them in the background (a child process: the same report code as
// the command line, its pictures rendered away from the window's views),
// its progress in the status bar. done(ok) is called when it has ended.
class ReportReaction : public Reaction {
 public:
  using Reaction::Reaction;
  static bool start(MainWindow& window, const QString& html, std::function<void(bool)> done = {});
  static bool running();
 protected:
  void on_triggered() override;
  void update_enable_state() override;
};

class ScreenshotReaction : public Reaction {
 public:
  using Reaction::Reaction;
 protected:
  void on_triggered() override;
  void update_enable_state() override {}
};

class RunReaction : public Reaction {
 public:
  using Reaction::Reaction;
 protected:
  void on_triggered() override;
  void update_enable_state() override;
};

class CancelReaction : public Reaction {
 public:
  using Reaction::Reaction;
 protected:
  void on_triggered() override;
  void update_enable_state() override;
};

// A checkable view setting (show cage, wireframe, edges, scalar bar, linked
// cameras, comparison) or a plain view command (reset camera, a layout).
class ViewReaction : public Reaction {
 public:
  ViewReaction(QAction* a, MainWindow* w, std::function<void(bool)> apply, bool always_enabled = true)
      : Reaction(a, w), apply_(std::move(apply)), always_(always_enabled) {}
 protected:
  void on_triggered() override;
  void update_enable_state() override;
 private:
  std::function<void(bool)> apply_;
  bool always_;
};

}  // namespace cagex::ui
