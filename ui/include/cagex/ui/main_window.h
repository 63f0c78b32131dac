// The main window of cage-explorer: menus, toolbar, render views, the
// pipeline graph, per-stage property panels, timeline, log and status-bar
// progress. It wires parts together; the user actions are small Reaction
// objects (reactions.h) and the work is PipelineController's.
#pragma once

#include <QMainWindow>
#include <QStringList>

#include <array>
#include <vector>

#include "cagex/ui/colour_maps.h"
#include "cagex/ui/pipeline_controller.h"
#include "cagex/ui/view_area.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QDockWidget;
class QLabel;
class QMenu;
class QProgressBar;
class QStackedWidget;
class QToolButton;

namespace cagex::ui {

class HistogramView;
class LogPanel;
class StudyPanel;
class MetricsPanel;
class PipelineGraph;
class StagePanel;
class TimelineWidget;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  struct Options {
    bool open_example_on_first_start = true;
    bool auto_run = true;  // run after loading / opening a project
    // Size, place and docks from the last session (QSettings); scripted runs
    // (screenshots) keep the defaults, so that they look the same everywhere.
    bool restore_layout = true;
  };
  explicit MainWindow(const Options& options, QWidget* parent = nullptr);
  MainWindow() : MainWindow(Options{}) {}
  ~MainWindow() override;

  PipelineController* controller() const { return controller_; }
  ViewArea* views() const { return views_; }
  PipelineGraph* graph() const { return graph_; }
  LogPanel* log_panel() const { return log_; }
  StudyPanel* study_panel() const { return study_; }
  MetricsPanel* metrics_panel() const { return metrics_; }
  HistogramView* histogram() const { return histogram_; }
  // The Metrics dock's table as CSV (File > Export metrics, --export-metrics).
  bool export_metrics(const QString& path);
  TimelineWidget* timeline() const { return timeline_; }
  StagePanel* panel(StageId stage) const { return panels_[int(stage)]; }
  QProgressBar* progress_bar() const { return progress_; }
  // Pipeline, Properties, Log (and Metrics): each toggled from the View menu.
  const std::vector<QDockWidget*>& docks() const { return docks_; }

  // Folder of the bundled example models (resources/examples).
  static QString examples_dir();
  // Loads S0, S1, T0 and the reference of the bundled example; runs if asked.
  bool open_example(bool run);
  bool load_input(InputSlot slot, const QString& path);
  // Files dropped on the window, or given together: fill S0, S1, T0 in order.
  void load_files(const QStringList& paths);
  bool run();

  // Project files are opened, saved and exported by their reactions
  // (OpenProjectReaction::open, SaveProjectReaction::save,
  // ExportMeshesReaction::export_to); the window keeps the current path.
  QString project_path() const { return project_path_; }
  // The title too; remember: add it to Recent projects (not for a project
  // that did not load completely).
  void set_project_path(const QString& path, bool remember = true);
  QStringList recent_projects() const;
  const Options& options() const { return options_; }
  // The comparison boxes and the property panels from the controller's parameters.
  void sync_widgets();
  // The active view or the whole view area, magnified, to PNG.
  QImage screenshot(bool whole_area, int magnification, bool transparent);
  bool save_screenshot(const QString& path, bool whole_area = true, int magnification = 1,
                       bool transparent = false);
  // The whole window as on screen (widgets by Qt, the render views by
  // vtkWindowToImageFilter pasted in place), for documentation.
  QImage window_screenshot();
  bool save_window_screenshot(const QString& path);

  void set_colour_map(ColourMap map);
  ColourMap colour_map() const { return views_->colour_map(); }
  void set_range_preset(RangePreset preset);
  // The "fixed" preset with this range (the toolbar's min and max fields).
  void set_fixed_range(double minimum, double maximum);
  void set_range_locked(bool on);
  // The Metrics dock's histogram from the colour map shown.
  void update_histogram();
  void set_comparison(bool on);
  bool comparison() const { return controller_->comparison(); }
  void set_layout_mode(ViewLayout layout);
  void select_stage(StageId stage);
  // Help > About (a dialog with the version) and Help > Keyboard shortcuts
  // (every menu shortcut and the mouse in the views); both non-blocking.
  void show_about();
  void show_shortcuts();
  // Size, place and dock layout into QSettings (closing does it; the next
  // window restores them).
  void save_window_layout();

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  void build_menus();
  void build_docks();
  void lay_out_docks();
  void on_results();
  void add_recent(const QString& path);
  void update_title();

  Options options_;
  PipelineController* controller_ = nullptr;
  ViewArea* views_ = nullptr;
  PipelineGraph* graph_ = nullptr;
  LogPanel* log_ = nullptr;
  StudyPanel* study_ = nullptr;
  MetricsPanel* metrics_ = nullptr;
  HistogramView* histogram_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  QStackedWidget* panel_stack_ = nullptr;
  std::array<StagePanel*, kStageCount> panels_{};
  QProgressBar* progress_ = nullptr;
  QToolButton* cancel_ = nullptr;
  QLabel* status_text_ = nullptr;
  QComboBox* colour_box_ = nullptr;
  QComboBox* preset_box_ = nullptr;
  QDoubleSpinBox* range_min_ = nullptr;
  QDoubleSpinBox* range_max_ = nullptr;
  QCheckBox* range_lock_ = nullptr;
  QComboBox* compare_coords_box_ = nullptr;
  QComboBox* compare_cage_box_ = nullptr;
  QMenu* recent_menu_ = nullptr;
  QString project_path_;
  std::vector<QDockWidget*> docks_;
  bool shown_before_ = false;
  bool layout_restored_ = false;
};

}  // namespace cagex::ui
