#include "cagex/ui/study_panel.h"
#include "cagex/ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QStandardItemModel>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMimeData>
#include <QPainter>
#include <QProgressBar>
#include <QSaveFile>
#include <QScrollArea>
#include <QSettings>
#include <QShowEvent>
#include <QStackedWidget>
#include <QStatusBar>
#include <QTimer>
#include <QTableWidget>
#include <QHeaderView>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include <vtkPolyData.h>
#include <vtkVersion.h>

#include "cagex/pipeline/project.h"
#include "cagex/ui/histogram_view.h"
#include "cagex/pipeline/run_info.h"
#include "cagex/ui/cage_editor.h"
#include "cagex/ui/edit_history.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/metrics_panel.h"
#include "cagex/ui/pipeline_graph.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/ui/timeline_widget.h"

namespace cagex::ui {

MainWindow::MainWindow(const Options& options, QWidget* parent)
    : QMainWindow(parent), options_(options) {
  setObjectName("cage-explorer");
  controller_ = new PipelineController(this);
  history_ = new EditHistory(controller_, this);
  auto* central = new QWidget(this);
  auto* column = new QVBoxLayout(central);
  column->setContentsMargins(2, 2, 2, 2);
  views_ = new ViewArea(controller_, central);
  timeline_ = new TimelineWidget(central);
  column->addWidget(views_, 1);
  column->addWidget(timeline_);
  setCentralWidget(central);
  cage_editor_ = new CageEditor(controller_, history_, views_->view(ViewArea::Transfer), this);
  build_docks();
  build_menus();

  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  progress_->setMaximumWidth(220);
  progress_->hide();
  cancel_ = new QToolButton(this);
  cancel_->setText("Cancel");
  cancel_->setToolTip("Stop the run; the last good results stay (Esc)");
  cancel_->hide();
  status_text_ = new QLabel(this);
  statusBar()->addWidget(status_text_, 1);
  statusBar()->addPermanentWidget(progress_);
  statusBar()->addPermanentWidget(cancel_);
  connect(cancel_, &QToolButton::clicked, controller_, &PipelineController::cancel);

  connect(controller_, &PipelineController::log_message, log_, &LogPanel::append);
  connect(controller_, &PipelineController::log_message, this, [this](int severity, const QString& text) {
    if (severity > 0) statusBar()->showMessage(user_message(text), 8000);
  });
  connect(controller_, &PipelineController::run_started, this, [this] {
    progress_->setValue(0);
    progress_->show();
    cancel_->show();
  });
  connect(controller_, &PipelineController::progress, this, [this](double f, const QString& text) {
    progress_->setValue(int(100 * f));
    status_text_->setText(text);
  });
  connect(controller_, &PipelineController::run_finished, this, [this](bool) {
    progress_->hide();
    cancel_->hide();
  });
  connect(controller_, &PipelineController::results_changed, this, &MainWindow::on_results);
  connect(controller_, &PipelineController::inputs_changed, this, [this] {
    views_->request_refresh();
    update_title();
  });
  connect(timeline_, &TimelineWidget::frame_changed, views_, &ViewArea::set_frame);
  connect(graph_, &PipelineGraph::stage_selected, this, [this](StageId s) {
    panel_stack_->setCurrentIndex(int(s));
    views_->show_stage(s);
  });
  setAcceptDrops(true);
  resize(1240, 820);
  update_title();

  // The window's size, place and docks as the last session left them.
  QSettings settings;
  if (options_.restore_layout && settings.contains("window/geometry"))
    restoreGeometry(settings.value("window/geometry").toByteArray());
  if (options_.restore_layout && settings.contains("window/state")) {
    restoreState(settings.value("window/state").toByteArray());
    layout_restored_ = true;
  }
  if (options_.open_example_on_first_start && !settings.value("started_before", false).toBool()) {
    settings.setValue("started_before", true);
    QTimer::singleShot(0, this, [this] { open_example(options_.auto_run); });
  }
}

MainWindow::~MainWindow() = default;

void MainWindow::lay_out_docks() {
  QDockWidget *graph_dock = docks_[0], *panel_dock = docks_[1], *log_dock = docks_[2];
  resizeDocks({graph_dock, panel_dock}, {graph_->sizeHint().width(), 270}, Qt::Horizontal);
  resizeDocks({log_dock}, {120}, Qt::Vertical);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  // The dock sizes hold once the window has its size (before, the main
  // window's layout spreads the docks by their size hints).
  if (!shown_before_) {
    shown_before_ = true;
    if (!layout_restored_) lay_out_docks();
  }
}

void MainWindow::build_docks() {
  graph_ = new PipelineGraph(controller_, this);
  auto* graph_dock = new QDockWidget("Pipeline", this);
  graph_dock->setObjectName("dock.pipeline");
  graph_dock->setWidget(graph_);
  addDockWidget(Qt::LeftDockWidgetArea, graph_dock);

  panel_stack_ = new QStackedWidget(this);
  for (int s = 0; s < kStageCount; ++s) {
    panels_[s] = new StagePanel(controller_, stage_at(s), panel_stack_);
    panels_[s]->set_history(history_);
    panel_stack_->addWidget(panels_[s]);
    connect(panels_[s], &StagePanel::apply_requested, this, &MainWindow::run);
  }
  auto* panel_dock = new QDockWidget("Properties", this);
  panel_dock->setObjectName("dock.properties");
  panel_dock->setWidget(panel_stack_);
  addDockWidget(Qt::RightDockWidgetArea, panel_dock);

  log_ = new LogPanel(this);
  auto* log_dock = new QDockWidget("Log", this);
  log_dock->setObjectName("dock.log");
  log_dock->setWidget(log_);
  addDockWidget(Qt::BottomDockWidgetArea, log_dock);

  // cagex study on the current project (issue 13), beside the log.
  study_ = new StudyPanel(this);
  auto* study_dock = new QDockWidget("Study", this);
  study_dock->setObjectName("dock.study");
  // In a scroll area: the panel's own minimum height made the bottom docks
  // take half the default window.
  auto* study_scroll = new QScrollArea(this);
  study_scroll->setWidgetResizable(true);
  study_scroll->setFrameShape(QFrame::NoFrame);
  study_scroll->setWidget(study_);
  study_dock->setWidget(study_scroll);
  addDockWidget(Qt::BottomDockWidgetArea, study_dock);
  tabifyDockWidget(log_dock, study_dock);
  log_dock->raise();

  // Laid out for 1240 x 820 and up: the side docks take the full height (the
  // nine pipeline nodes fit without scrolling), the log sits under the views
  // only, and the properties take what their forms need, not 40 % of the width.
  setCorner(Qt::BottomLeftCorner, Qt::LeftDockWidgetArea);
  setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
  // The run's numbers, a tab beside the log.
  metrics_ = new MetricsPanel(controller_, this);
  auto* metrics_dock = new QDockWidget("Metrics", this);
  metrics_dock->setObjectName("dock.metrics");
  metrics_dock->setWidget(metrics_);
  addDockWidget(Qt::BottomDockWidgetArea, metrics_dock);
  tabifyDockWidget(log_dock, metrics_dock);
  // The histogram of the colour map shown, per branch, a tab beside the metrics.
  histogram_ = new HistogramView(this);
  auto* histogram_dock = new QDockWidget("Histogram", this);
  histogram_dock->setObjectName("dock.histogram");
  histogram_dock->setWidget(histogram_);
  addDockWidget(Qt::BottomDockWidgetArea, histogram_dock);
  tabifyDockWidget(log_dock, histogram_dock);
  log_dock->raise();

  docks_ = {graph_dock, panel_dock, log_dock, study_dock, metrics_dock, histogram_dock};
  lay_out_docks();
}

void MainWindow::build_menus() {
  QToolBar* tools = addToolBar("Main");
  tools->setToolButtonStyle(Qt::ToolButtonTextOnly);
  tools->setObjectName("toolbar.main");
  auto add = [this](QMenu* menu, const QString& text, const QKeySequence& keys = {}) {
    auto* a = new QAction(text, this);
    if (!keys.isEmpty()) a->setShortcut(keys);
    menu->addAction(a);
    return a;
  };

  QMenu* file = menuBar()->addMenu("&File");
  new OpenInputReaction(add(file, "Open source rest pose S0...", QKeySequence(Qt::CTRL | Qt::Key_1)), this, InputSlot::S0);
  new OpenInputReaction(add(file, "Open source deformed pose S1...", QKeySequence(Qt::CTRL | Qt::Key_2)), this, InputSlot::S1);
  new OpenInputReaction(add(file, "Open target T0...", QKeySequence(Qt::CTRL | Qt::Key_3)), this, InputSlot::T0);
  new OpenInputReaction(add(file, "Open reference answer for T0..."), this, InputSlot::Reference);
  file->addSeparator();
  QAction* open_project_action = add(file, "&Open project...", QKeySequence::Open);
  new OpenProjectReaction(open_project_action, this);
  recent_menu_ = file->addMenu("Recent projects");
  connect(recent_menu_, &QMenu::aboutToShow, this, [this] {
    recent_menu_->clear();
    for (const QString& path : recent_projects())
      recent_menu_->addAction(path, this, [this, path] { OpenProjectReaction::open(*this, path); });
    if (recent_menu_->isEmpty()) recent_menu_->addAction("(none)")->setEnabled(false);
  });
  QAction* save = add(file, "&Save project", QKeySequence::Save);
  new SaveProjectReaction(save, this, false);
  new SaveProjectReaction(add(file, "Save project &as...", QKeySequence::SaveAs), this, true);
  file->addSeparator();
  QAction* example = add(file, "Open the bundled &example", QKeySequence(Qt::CTRL | Qt::Key_E));
  new OpenExampleReaction(example, this);
  new ExportMeshesReaction(add(file, "E&xport result meshes...", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_E)), this);
  QAction* export_animation = add(file, "Export a&nimation...");
  export_animation->setObjectName("file.export_animation");
  new ExportAnimationReaction(export_animation, this);
  file->setToolTipsVisible(true);  // a disabled action says why
  connect(add(file, "Export &metrics (CSV)..."), &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export metrics", "metrics.csv", "CSV (*.csv)");
    if (!path.isEmpty()) export_metrics(path);
  });
  new ReportReaction(add(file, "&Report...", QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_R)), this);
  QAction* shot = add(file, "Screens&hot...", QKeySequence(Qt::Key_F12));
  new ScreenshotReaction(shot, this);
  file->addSeparator();
  QAction* quit = add(file, "&Quit", QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);

  build_edit_menu();

  QMenu* pipeline = menuBar()->addMenu("&Pipeline");
  QAction* run_action = add(pipeline, "&Run out-of-date stages", QKeySequence(Qt::Key_F5));
  new RunReaction(run_action, this);
  QAction* cancel_action = add(pipeline, "&Cancel", QKeySequence(Qt::Key_Escape));
  new CancelReaction(cancel_action, this);
  QAction* compare = add(pipeline, "Co&mparison mode (two branches)", QKeySequence(Qt::CTRL | Qt::Key_M));
  compare->setCheckable(true);
  new ViewReaction(compare, this, [this](bool on) { set_comparison(on); }, false);

  QMenu* view = menuBar()->addMenu("&View");
  auto toggle = [&](const QString& text, bool initial, std::function<void(bool)> f, const QKeySequence& k = {}) {
    QAction* a = add(view, text, k);
    a->setCheckable(true);
    a->setChecked(initial);
    new ViewReaction(a, this, std::move(f));
    return a;
  };
  QAction* single = add(view, "Single view", QKeySequence(Qt::ALT | Qt::Key_1));
  QAction* grid = add(view, "2 x 2 grid", QKeySequence(Qt::ALT | Qt::Key_2));
  QAction* side = add(view, "Side by side", QKeySequence(Qt::ALT | Qt::Key_3));
  new ViewReaction(single, this, [this](bool) { set_layout_mode(ViewLayout::Single); });
  new ViewReaction(grid, this, [this](bool) { set_layout_mode(ViewLayout::Grid); });
  new ViewReaction(side, this, [this](bool) { set_layout_mode(ViewLayout::SideBySide); });
  view->addSeparator();
  QAction* reset = add(view, "&Reset camera", QKeySequence(Qt::Key_R));
  new ViewReaction(reset, this, [this](bool) { views_->reset_cameras(); });
  toggle("Linked cameras", true, [this](bool on) { views_->set_linked_cameras(on); }, QKeySequence(Qt::Key_L));
  toggle("Show cage", true, [this](bool on) { views_->set_show_cage(on); }, QKeySequence(Qt::Key_C));
  toggle("Wireframe", false, [this](bool on) { views_->set_wireframe(on); }, QKeySequence(Qt::Key_W));
  toggle("Mesh edges", false, [this](bool on) { views_->set_edges(on); }, QKeySequence(Qt::Key_E));
  toggle("Scalar bar", true, [this](bool on) { views_->set_scalar_bar(on); }, QKeySequence(Qt::Key_B));
  QAction* play = add(view, "Play / pause animation", QKeySequence(Qt::Key_Space));
  new ViewReaction(play, this, [this](bool) { timeline_->set_playing(!timeline_->playing()); });

  view->addSeparator();
  // Every dock, shown or hidden from here (a closed dock comes back).
  for (QDockWidget* dock : docks_) view->addAction(dock->toggleViewAction());

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction(example);
  QAction* keys = help->addAction("&Keyboard shortcuts", this, &MainWindow::show_shortcuts);
  keys->setShortcut(QKeySequence(Qt::Key_F1));
  keys->setObjectName("help.shortcuts");
  help->addAction("&About Cage Explorer", this, &MainWindow::show_about)->setObjectName("help.about");

  // The toolbar's buttons have short names (the menus keep the long ones),
  // so that every one fits the default window width.
  example->setIconText("Example");
  open_project_action->setIconText("Open");
  save->setIconText("Save");
  run_action->setIconText("Run");
  cancel_action->setIconText("Cancel");
  single->setIconText("Single");
  grid->setIconText("2 x 2");
  side->setIconText("Side by side");
  reset->setIconText("Reset camera");
  compare->setIconText("Comparison");
  shot->setIconText("Screenshot");
  for (QAction* a : {example, open_project_action, save, run_action, cancel_action, single, grid, side, reset,
                     compare, shot})
    if (!a->shortcut().isEmpty())
      a->setToolTip(QString("%1 (%2)").arg(QString(a->text()).remove('&').remove("..."),
                                           a->shortcut().toString(QKeySequence::NativeText)));
  tools->addAction(example);
  tools->addAction(open_project_action);
  tools->addAction(save);
  tools->addSeparator();
  tools->addAction(run_action);
  tools->addAction(cancel_action);
  tools->addSeparator();
  tools->addAction(single);
  tools->addAction(grid);
  tools->addAction(side);
  tools->addAction(reset);
  tools->addAction(compare);
  // Colour maps and the comparison's branch B on a second row.
  addToolBarBreak();
  tools = addToolBar("Colour map");
  tools->setToolButtonStyle(Qt::ToolButtonTextOnly);
  tools->setObjectName("toolbar.colour");
  tools->addWidget(new QLabel(" Colour map ", this));
  colour_box_ = new QComboBox(this);
  colour_box_->setObjectName("colour_map");
  for (int i = 0; i < kColourMapCount; ++i) colour_box_->addItem(colour_map_title(ColourMap(i)), colour_map_key(ColourMap(i)));
  connect(colour_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { set_colour_map(ColourMap(i)); });
  tools->addWidget(colour_box_);
  preset_box_ = new QComboBox(this);
  preset_box_->setObjectName("range_preset");
  preset_box_->addItems({"auto", "symmetric", "percentile", "fixed"});
  preset_box_->setToolTip("Colour range, the same for every compared view");
  connect(preset_box_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int i) { set_range_preset(RangePreset(i)); });
  tools->addWidget(preset_box_);
  // The range drawn; editable with the "fixed" preset.
  auto range_field = [this](const char* name, const QString& tip) {
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(name);
    box->setDecimals(6);
    box->setRange(-1e12, 1e12);
    box->setStepType(QAbstractSpinBox::AdaptiveDecimalStepType);
    box->setKeyboardTracking(false);
    box->setEnabled(false);
    box->setMaximumWidth(90);
    // No colour map, no range: a dash rather than a made-up 0.
    box->setSpecialValueText("-");
    box->setValue(box->minimum());
    box->setToolTip(tip);
    connect(box, &QDoubleSpinBox::editingFinished, this, [this] {
      if (views_->range_preset() == RangePreset::Fixed) set_fixed_range(range_min_->value(), range_max_->value());
    });
    return box;
  };
  range_min_ = range_field("range_min", "Lowest value of the colour range (editable with the fixed preset)");
  range_max_ = range_field("range_max", "Highest value of the colour range (editable with the fixed preset)");
  tools->addWidget(range_min_);
  tools->addWidget(range_max_);
  range_lock_ = new QCheckBox("lock", this);
  range_lock_->setObjectName("range_lock");
  range_lock_->setToolTip("Keep the colour range across animation frames, branches and re-runs");
  connect(range_lock_, &QCheckBox::toggled, this, [this](bool on) { set_range_locked(on); });
  tools->addWidget(range_lock_);
  connect(views_, &ViewArea::colour_values_changed, this, &MainWindow::update_histogram);
  connect(views_, &ViewArea::colour_range_changed, this, [this](double lo, double hi) {
    const QSignalBlocker block_min(range_min_), block_max(range_max_);
    range_min_->setValue(lo);
    range_max_->setValue(hi);
  });
  tools->addWidget(new QLabel(" B: ", this));
  compare_coords_box_ = new QComboBox(this);
  compare_coords_box_->setObjectName("compare_coords");
  compare_coords_box_->addItems({"mvc", "gc", "hc"});
  compare_coords_box_->setCurrentText(controller_->comparison_setting("coords").toString());
  compare_coords_box_->setToolTip("Coordinates of the comparison branch B");
  connect(compare_coords_box_, &QComboBox::currentTextChanged, this, [this](const QString& kind) {
    if (controller_->set_comparison_setting("coords", kind) && comparison() && options_.auto_run) run();
  });
  tools->addWidget(compare_coords_box_);
  compare_cage_box_ = new QComboBox(this);
  compare_cage_box_->setObjectName("compare_cage");
  compare_cage_box_->addItems({"joint", "custom", "box", "icosahedron", "sphere42", "sphere162"});
  compare_cage_box_->setCurrentText(controller_->comparison_setting("cage").toString());
  compare_cage_box_->setToolTip("Cage of the comparison branch B");
  connect(compare_cage_box_, &QComboBox::currentTextChanged, this, [this](const QString& kind) {
    if (controller_->set_comparison_setting("cage", kind) && comparison() && options_.auto_run) run();
  });
  tools->addWidget(compare_cage_box_);
  tools->addAction(shot);
}

void MainWindow::show_about() {
  auto* dialog = findChild<QDialog*>("about");
  if (!dialog) {
    dialog = new QDialog(this);
    dialog->setObjectName("about");
    dialog->setWindowTitle("About Cage Explorer");
    auto* column = new QVBoxLayout(dialog);
    auto* text = new QLabel(
        QString("<h3>Cage Explorer %1</h3>"
                "<p>Pose transfer between heterogeneous models through cages: the deformation of a "
                "source (S0 to S1) carried to a target T0 by a cage fitted to both "
                "(Meng, Guo, Bonaventura, Sbert, Zhang).</p>"
                "<p>Qt %2, VTK %3.</p>")
            .arg(cagex::program_version(), qVersion(), vtkVersion::GetVTKVersion()),
        dialog);
    text->setObjectName("about.text");
    text->setWordWrap(true);
    text->setTextInteractionFlags(Qt::TextSelectableByMouse);
    column->addWidget(text);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    column->addWidget(buttons);
  }
  dialog->open();  // window-modal, and the event loop keeps running
}

void MainWindow::show_shortcuts() {
  auto* dialog = findChild<QDialog*>("shortcuts");
  if (!dialog) {
    dialog = new QDialog(this);
    dialog->setObjectName("shortcuts");
    dialog->setWindowTitle("Keyboard shortcuts");
    auto* column = new QVBoxLayout(dialog);
    auto* table = new QTableWidget(dialog);
    table->setObjectName("shortcuts.table");
    table->setColumnCount(2);
    table->setHorizontalHeaderLabels({"Keys", "Action"});
    table->verticalHeader()->hide();
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    // Every menu action with a shortcut, as the menus name it, then the
    // mouse in the views.
    std::vector<std::pair<QString, QString>> rows;
    std::function<void(QMenu*)> collect = [&](QMenu* menu) {
      for (QAction* a : menu->actions()) {
        if (a->menu()) collect(a->menu());
        else if (!a->shortcut().isEmpty())
          rows.emplace_back(a->shortcut().toString(QKeySequence::NativeText),
                            QString(a->text()).remove('&').remove("..."));
      }
    };
    for (QAction* top : menuBar()->actions())
      if (top->menu()) collect(top->menu());
    rows.emplace_back("Left drag", "Rotate the view (linked views follow)");
    rows.emplace_back("Middle drag, Shift + left drag", "Pan");
    rows.emplace_back("Wheel, right drag", "Zoom");
    rows.emplace_back("Left drag on a cage handle", "Move that cage vertex (Edit > Edit cage vertices); T1 follows");
    table->setRowCount(int(rows.size()));
    for (int r = 0; r < int(rows.size()); ++r) {
      table->setItem(r, 0, new QTableWidgetItem(rows[r].first));
      table->setItem(r, 1, new QTableWidgetItem(rows[r].second));
    }
    table->resizeColumnsToContents();
    table->horizontalHeader()->setStretchLastSection(true);
    column->addWidget(table);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Close, dialog);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::close);
    column->addWidget(buttons);
    dialog->resize(520, 560);
  }
  dialog->show();
  dialog->raise();
}

QString MainWindow::examples_dir() {
  const QString env = qEnvironmentVariable("CAGEX_EXAMPLES_DIR");
  if (!env.isEmpty()) return env;
  const QString beside = QCoreApplication::applicationDirPath() + "/../share/cage-explorer/examples";
  if (QFileInfo::exists(beside)) return QDir(beside).absolutePath();
  return QString(CAGEX_UI_SOURCE_DIR) + "/resources/examples";
}

bool MainWindow::open_example(bool run_after) {
  const QDir dir(examples_dir());
  const QString s0 = dir.filePath("quadruped-rest.obj"), s1 = dir.filePath("quadruped-gallop.obj"),
                t0 = dir.filePath("longneck-rest.obj"), ref = dir.filePath("longneck-gallop-reference.obj");
  bool ok = load_input(InputSlot::S0, s0) && load_input(InputSlot::S1, s1) && load_input(InputSlot::T0, t0);
  if (ok && QFileInfo::exists(ref)) load_input(InputSlot::Reference, ref);
  if (!ok) {
    log_->append(2, QString("the bundled example is not complete in %1").arg(dir.absolutePath()));
    return false;
  }
  project_path_.clear();
  update_title();
  if (run_after) run();
  return true;
}

bool MainWindow::load_input(InputSlot slot, const QString& path) {
  const bool ok = controller_->load_input(slot, path);
  views_->request_refresh();
  return ok;
}

void MainWindow::load_files(const QStringList& paths) {
  const std::array<InputSlot, 3> order{{InputSlot::S0, InputSlot::S1, InputSlot::T0}};
  int next = 0;
  while (next < 3 && controller_->input_mesh(order[next])) ++next;
  if (next == 3 || paths.size() >= 3) next = 0;
  for (const QString& path : paths) {
    if (next >= 3) {
      log_->append(1, QString("%1: not used (S0, S1 and T0 are set)").arg(path));
      continue;
    }
    if (load_input(order[next], path)) ++next;
  }
  if (options_.auto_run && controller_->inputs_complete()) run();
}

bool MainWindow::run() { return controller_->run(); }

void MainWindow::on_results() {
  const int frames = views_->frame_count();
  timeline_->set_frame_count(frames);
  views_->set_frame(frames - 1);  // refreshes the views (once: a second refresh drew them all again)
}


QStringList MainWindow::recent_projects() const {
  return QSettings().value("recent_projects").toStringList();
}

void MainWindow::add_recent(const QString& path) {
  QStringList list = recent_projects();
  list.removeAll(path);
  list.prepend(path);
  while (list.size() > 8) list.removeLast();
  QSettings().setValue("recent_projects", list);
}

void MainWindow::set_project_path(const QString& path, bool remember) {
  project_path_ = QFileInfo(path).absoluteFilePath();
  if (remember) add_recent(project_path_);
  update_title();
}

void MainWindow::sync_widgets() {
  compare_coords_box_->setCurrentText(controller_->comparison_setting("coords").toString());
  compare_cage_box_->setCurrentText(controller_->comparison_setting("cage").toString());
  for (StagePanel* p : panels_) p->update_widget_from_filter();
}

QImage MainWindow::screenshot(bool whole_area, int magnification, bool transparent) {
  return views_->capture(whole_area, magnification, transparent);
}

bool MainWindow::save_screenshot(const QString& path, bool whole_area, int magnification, bool transparent) {
  const QImage image = screenshot(whole_area, magnification, transparent);
  QSaveFile out(path);
  if (image.isNull() || !out.open(QIODevice::WriteOnly) || !image.save(&out, "PNG") || !out.commit()) {
    log_->append(2, QString("%1: could not write the screenshot").arg(path));
    return false;
  }
  log_->append(0, QString("screenshot %1 (%2 x %3)").arg(path).arg(image.width()).arg(image.height()));
  return true;
}

QImage MainWindow::window_screenshot() {
  QImage image = grab().toImage().convertToFormat(QImage::Format_RGBA8888);
  QPainter painter(&image);
  const QImage views = views_->capture(true, 1, false);
  painter.drawImage(views_->mapTo(this, QPoint(0, 0)) * (image.width() / std::max(1, width())), views);
  painter.end();
  return image;
}

bool MainWindow::save_window_screenshot(const QString& path) {
  const QImage image = window_screenshot();
  QSaveFile out(path);
  if (image.isNull() || !out.open(QIODevice::WriteOnly) || !image.save(&out, "PNG") || !out.commit()) {
    log_->append(2, QString("%1: could not write the screenshot").arg(path));
    return false;
  }
  log_->append(0, QString("window screenshot %1 (%2 x %3)").arg(path).arg(image.width()).arg(image.height()));
  return true;
}

void MainWindow::set_colour_map(ColourMap map) {
  if (colour_box_->currentIndex() != int(map)) {
    colour_box_->setCurrentIndex(int(map));  // comes back here through the signal
    return;
  }
  // "symmetric" is for signed measures only.
  const bool is_signed = colour_map_is_signed(map) || map == ColourMap::None;
  if (auto* model = qobject_cast<QStandardItemModel*>(preset_box_->model()))
    if (QStandardItem* item = model->item(int(RangePreset::Symmetric))) {
      item->setEnabled(is_signed);
      item->setToolTip(is_signed ? QString() : QString("%1 is not signed").arg(colour_map_title(map)));
    }
  if (!is_signed && views_->range_preset() == RangePreset::Symmetric) {
    const QSignalBlocker block(preset_box_);
    preset_box_->setCurrentIndex(int(RangePreset::Auto));
    views_->set_range_preset(RangePreset::Auto);
  }
  views_->set_colour_map(map);
  if (map == ColourMap::None) {
    const QSignalBlocker block_min(range_min_), block_max(range_max_);
    range_min_->setValue(range_min_->minimum());
    range_max_->setValue(range_max_->minimum());
  }
  if (!views_->colour_map_problem().isEmpty())
    log_->append(1, QString("%1: %2").arg(colour_map_title(map), views_->colour_map_problem()));
}

void MainWindow::set_range_preset(RangePreset preset) {
  if (preset_box_->currentIndex() != int(preset)) {
    preset_box_->setCurrentIndex(int(preset));
    return;
  }
  if (preset == RangePreset::Symmetric && !colour_map_is_signed(views_->colour_map()) &&
      views_->colour_map() != ColourMap::None) {
    log_->append(1, QString("colour range: symmetric is for signed measures, %1 is not")
                        .arg(colour_map_title(views_->colour_map())));
    set_range_preset(RangePreset::Auto);
    return;
  }
  range_min_->setEnabled(preset == RangePreset::Fixed);
  range_max_->setEnabled(preset == RangePreset::Fixed);
  // Fixed starts from the range shown.
  views_->set_range_preset(preset, views_->colour_range());
}

void MainWindow::update_histogram() {
  std::vector<HistogramView::Series> series;
  for (int b = 0; b < 2; ++b) {
    const std::vector<double>& v = views_->shown_values(b);
    if (v.empty()) continue;
    HistogramView::Series s;
    s.label = comparison() ? QString("%1: %2").arg(b == 0 ? "A" : "B", controller_->results(b).label)
                           : QString("result");
    s.values = Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size()));
    series.push_back(std::move(s));
  }
  const std::array<double, 2> r = views_->colour_range();
  histogram_->set_data(colour_map_title(views_->colour_map()), ScalarRange{r[0], r[1]}, series);
}

void MainWindow::set_fixed_range(double minimum, double maximum) {
  if (!(minimum < maximum) || !std::isfinite(minimum) || !std::isfinite(maximum)) {
    log_->append(1, QString("colour range: the minimum (%1) must be below the maximum (%2)").arg(minimum).arg(maximum));
    return;
  }
  if (preset_box_->currentIndex() != int(RangePreset::Fixed)) {
    const QSignalBlocker block(preset_box_);
    preset_box_->setCurrentIndex(int(RangePreset::Fixed));
  }
  range_min_->setEnabled(true);
  range_max_->setEnabled(true);
  views_->set_range_preset(RangePreset::Fixed, {{minimum, maximum}});
}

void MainWindow::set_range_locked(bool on) {
  if (range_lock_->isChecked() != on) {
    range_lock_->setChecked(on);  // comes back here through the signal
    return;
  }
  views_->set_range_locked(on);
}

bool MainWindow::export_metrics(const QString& path) {
  if (!controller_->results(0).result) {
    log_->append(1, "export metrics: run the pipeline first");
    return false;
  }
  metrics_->refresh();
  QString error;
  if (!metrics_->export_csv(path, &error)) {
    log_->append(2, QString("%1: could not write the metrics: %2").arg(path, error));
    return false;
  }
  log_->append(0, QString("metrics %1 (%2 rows)").arg(path).arg(metrics_->table()->rowCount()));
  return true;
}

void MainWindow::set_comparison(bool on) {
  controller_->set_comparison(on);
  views_->set_comparison(on);
  metrics_->refresh();
  if (on && options_.auto_run && controller_->inputs_complete()) run();
}

void MainWindow::set_layout_mode(ViewLayout layout) { views_->set_layout_mode(layout); }

void MainWindow::select_stage(StageId stage) { graph_->select(stage); }

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  std::sort(paths.begin(), paths.end());
  if (paths.size() == 1 && paths[0].endsWith(".json", Qt::CaseInsensitive)) OpenProjectReaction::open(*this, paths[0]);
  else load_files(paths);
  event->acceptProposedAction();
}

void MainWindow::save_window_layout() {
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (options_.restore_layout) save_window_layout();
  controller_->cancel();
  controller_->wait_for_run(10000);
  event->accept();
}

void MainWindow::update_title() {
  QString title = "Cage Explorer";
  if (!project_path_.isEmpty()) title += " - " + QFileInfo(project_path_).fileName();
  else if (!controller_->input_path(InputSlot::T0).isEmpty())
    title += " - " + QFileInfo(controller_->input_path(InputSlot::T0)).fileName();
  setWindowTitle(title);
}

}  // namespace cagex::ui
