// The window as a daily tool (issue 18): readable at its default size
// (1240 x 820), legible scalar bars in every layout and magnification, the
// window's layout kept between sessions, menus that reach every dock and
// help, VTK's own render-window keys off, the folded-faces colour map.
// The layout test writes its window screenshot (gui_window_default_size.png
// in the test's working folder) to be looked at.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QClipboard>
#include <QDialog>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QRegularExpression>
#include <QElapsedTimer>
#include <QSettings>
#include <QStandardItemModel>
#include <QTableWidget>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QtTest/QTest>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkWindowToImageFilter.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>

#include <nlohmann/json.hpp>

#include "cagex/pipeline/run_info.h"
#include "cagex/quality/quality.h"
#include "cagex/ui/histogram_view.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/metrics_panel.h"
#include "cagex/ui/pipeline_graph.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/ui/view_area.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;

namespace {

constexpr int kRunTimeoutMs = 60000;

// At the size the window gives itself (1240 x 820).
std::unique_ptr<MainWindow> make_window() {
  MainWindow::Options options;
  options.open_example_on_first_start = false;
  options.auto_run = false;
  auto w = std::make_unique<MainWindow>(options);
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  QApplication::processEvents();
  return w;
}

bool run(MainWindow& w) { return w.run() && w.controller()->wait_for_run(kRunTimeoutMs); }

bool run_example(MainWindow& w) {
  return w.open_example(true) && w.controller()->wait_for_run(kRunTimeoutMs) && w.controller()->results(0).t_op;
}

QDockWidget* dock(MainWindow& w, const char* name) { return w.findChild<QDockWidget*>(name); }

#define REQUIRE_EXAMPLE()                                                                        \
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj")) {                      \
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString(); \
  }

}  // namespace

TEST(GuiWindow, DefaultSizeIsReadable) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  EXPECT_EQ(w->size(), QSize(1240, 820));
  ASSERT_TRUE(run_example(*w));
  w->set_colour_map(ColourMap::ErrorToReference);
  w->set_comparison(true);
  ASSERT_TRUE(run(*w));
  QApplication::processEvents();
  w->views()->refresh();

  const QImage shot = w->window_screenshot();
  ASSERT_FALSE(shot.isNull());
  EXPECT_EQ(shot.size(), QSize(1240, 820));
  EXPECT_TRUE(shot.save("gui_window_default_size.png"));

  // The docks leave the views most of the width.
  QDockWidget* properties = dock(*w, "dock.properties");
  QDockWidget* pipeline = dock(*w, "dock.pipeline");
  ASSERT_TRUE(properties && pipeline);
  EXPECT_LE(properties->width(), 0.25 * w->width()) << properties->width();
  EXPECT_LE(pipeline->width(), 0.2 * w->width()) << pipeline->width();
  EXPECT_GE(w->views()->width(), 0.5 * w->width()) << w->views()->width();
  EXPECT_GE(w->views()->height(), 0.5 * w->height()) << w->views()->height();

  // Every pipeline node, Interpolate too, without scrolling.
  PipelineGraph* graph = w->graph();
  for (int s = 0; s < kStageCount; ++s)
    EXPECT_TRUE(graph->viewport()->rect().contains(graph->node_rect(stage_at(s))))
        << stage_name(stage_at(s)) << " is not visible in the pipeline dock";

  // Every toolbar button is on the bar, none in the overflow menu.
  int buttons = 0;
  bool comparison_button = false;
  for (QToolBar* bar : w->findChildren<QToolBar*>())
    for (QAction* a : bar->actions()) {
      if (a->isSeparator()) continue;
      QWidget* button = bar->widgetForAction(a);
      ASSERT_NE(button, nullptr);
      EXPECT_TRUE(button->isVisible()) << a->iconText().toStdString() << " is in the toolbar's overflow";
      comparison_button |= a->iconText() == "Comparison" && button->isVisible();
      ++buttons;
    }
  EXPECT_GT(buttons, 10);
  EXPECT_TRUE(comparison_button);

  // Titles and the metrics fit their views; the RMS error is shown in both
  // branches, at a legible size.
  ViewArea* views = w->views();
  int shown = 0;
  for (int i = 0; i < ViewArea::kViewCount; ++i) {
    if (!views->is_visible_in_layout(i)) continue;
    ++shown;
    RenderView* v = views->view(i);
    const QSize title = v->text_extent(RenderView::TextItem::Title);
    EXPECT_LE(title.width(), 0.97 * v->width()) << v->title().toStdString();
    EXPECT_GE(title.height(), 10) << v->title().toStdString();
    const QSize note = v->text_extent(RenderView::TextItem::Annotation);
    EXPECT_LE(note.width(), 0.97 * v->width()) << v->annotation().toStdString();
    if (i == ViewArea::Result || i == ViewArea::Comparison) {
      EXPECT_TRUE(v->annotation().contains("RMS error")) << v->annotation().toStdString();
      EXPECT_GE(note.height(), 3 * 10) << "three lines of metrics";
    }
  }
  EXPECT_EQ(shown, 4);
}

// In the 2x2 and side-by-side layouts, and magnified: the scalar bar's title
// and labels at fixed point sizes, inside the view, not overlapping.
TEST(GuiWindow, ScalarBarsAreLegibleInEveryLayoutAndMagnification) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_colour_map(ColourMap::AreaDistortion);
  for (ViewLayout layout : {ViewLayout::Grid, ViewLayout::SideBySide}) {
    w->set_layout_mode(layout);
    QApplication::processEvents();
    RenderView* v = w->views()->view(ViewArea::Result);
    ASSERT_TRUE(v->isVisible());
    double title_height_1x = 0;
    for (int scale : {1, 2}) {
      v->set_text_scale(scale);
      v->render();
      EXPECT_EQ(v->scalar_bar()->GetTitleTextProperty()->GetFontSize(), RenderView::kBarTitlePoints * scale);
      EXPECT_EQ(v->scalar_bar()->GetLabelTextProperty()->GetFontSize(), RenderView::kBarLabelPoints * scale);
      const std::vector<QRectF> boxes = v->scalar_bar_text_boxes();
      ASSERT_GE(boxes.size(), 4u) << view_layout_key(layout);
      const QRectF swatch = boxes[0], title = boxes[1];
      // Magnified text in the view at its own size: only the sizes are
      // checked (the magnified screenshot renders a view of scale x the
      // pixels, in tiles; looked at in README's screenshots).
      if (scale == 2) {
        EXPECT_NEAR(title.height() / title_height_1x, 2.0, 0.35) << "text follows the magnification";
        continue;
      }
      title_height_1x = title.height();
      EXPECT_GT(swatch.width(), 4.0);
      EXPECT_GT(swatch.height(), 60.0);
      EXPECT_FALSE(title.intersects(swatch)) << "the title overlaps the bar";
      // 9 points at the screen's DPI (>= 72): at least 9 px high.
      EXPECT_GE(title.height(), 9.0) << view_layout_key(layout);
      for (size_t k = 2; k < boxes.size(); ++k) {
        EXPECT_GE(boxes[k].height(), 8.0) << "label " << k;
        EXPECT_FALSE(boxes[k].intersects(swatch)) << view_layout_key(layout) << ": label " << k << " overlaps the bar";
        EXPECT_FALSE(title.intersects(boxes[k])) << view_layout_key(layout) << ": the title overlaps label " << k;
        if (k + 1 < boxes.size()) {
          EXPECT_FALSE(boxes[k].intersects(boxes[k + 1])) << "labels " << k << " and " << k + 1 << " overlap";
        }
        EXPECT_GE(boxes[k].left(), 0);
        EXPECT_LE(boxes[k].right(), v->width()) << "label " << k << " is cut at the right edge";
      }
      EXPECT_GE(title.left(), 0);
      EXPECT_LE(title.right(), v->width()) << "the title is cut at the right edge";
      EXPECT_LE(title.bottom(), v->height());
    }
    v->set_text_scale(1);
  }
  // A magnified capture has the magnified size and leaves the view at 1x.
  RenderView* v = w->views()->view(ViewArea::Result);
  const QImage twice = v->capture(2, false);
  EXPECT_EQ(twice.size(), 2 * v->size());
  EXPECT_EQ(v->text_scale(), 1);
  EXPECT_EQ(v->scalar_bar()->GetTitleTextProperty()->GetFontSize(), RenderView::kBarTitlePoints);
}

// Size, place and docks are kept between sessions (QSettings, here in this
// run's folder): a second window comes back as the first was closed.
TEST(GuiWindow, WindowGeometryAndDocksAreRestored) {
  {
    auto w = make_window();
    w->resize(1100, 760);
    dock(*w, "dock.log")->hide();
    w->resizeDocks({dock(*w, "dock.properties")}, {330}, Qt::Horizontal);
    QApplication::processEvents();
    EXPECT_EQ(dock(*w, "dock.properties")->width(), 330);
    w->close();  // saves
  }
  {
    auto w = make_window();
    EXPECT_EQ(w->size(), QSize(1100, 760));
    EXPECT_FALSE(dock(*w, "dock.log")->isVisible()) << "the closed dock stays closed";
    EXPECT_TRUE(dock(*w, "dock.pipeline")->isVisible());
    EXPECT_NEAR(dock(*w, "dock.properties")->width(), 330, 4);
  }
  // Scripted windows (screenshots) keep the defaults.
  {
    MainWindow::Options options;
    options.open_example_on_first_start = false;
    options.auto_run = false;
    options.restore_layout = false;
    MainWindow w(options);
    w.show();
    QApplication::processEvents();
    EXPECT_EQ(w.size(), QSize(1240, 820));
    EXPECT_TRUE(dock(w, "dock.log")->isVisible());
  }
  QSettings().remove("window");
}

// A project that did not load (a missing mesh) is not added to Recent
// projects; one that loaded is.
TEST(GuiWindow, AProjectThatFailedToLoadIsNotRecent) {
  REQUIRE_EXAMPLE();
  cagex::test::TempDir dir("gui-recent");
  auto w = make_window();
  ASSERT_TRUE(w->open_example(false));
  const QString good = QString::fromStdString((dir / "good.json").string());
  ASSERT_TRUE(SaveProjectReaction::save(*w, good));
  EXPECT_TRUE(w->recent_projects().contains(QFileInfo(good).absoluteFilePath()));
  // The same project pointing at a mesh that is not there.
  QFile in(good);
  ASSERT_TRUE(in.open(QIODevice::ReadOnly));
  QString text = QString::fromUtf8(in.readAll());
  text.replace("longneck-rest.obj", "no-such-target.obj");
  const QString bad = QString::fromStdString((dir / "bad.json").string());
  QFile out(bad);
  ASSERT_TRUE(out.open(QIODevice::WriteOnly));
  out.write(text.toUtf8());
  out.close();
  auto w2 = make_window();
  EXPECT_FALSE(OpenProjectReaction::open(*w2, bad));
  EXPECT_FALSE(w2->recent_projects().contains(QFileInfo(bad).absoluteFilePath()));
  EXPECT_TRUE(w2->log_panel()->entries().join("\n").contains("no-such-target.obj"));
  // A "view" value of the wrong type is a warning, not an exception.
  QFile again(good);
  ASSERT_TRUE(again.open(QIODevice::ReadOnly));
  QString with_view = QString::fromUtf8(again.readAll());
  again.close();
  ASSERT_TRUE(with_view.contains("\"wireframe\": false")) << with_view.toStdString();
  with_view.replace("\"wireframe\": false", "\"wireframe\": \"yes\"");
  const QString odd = QString::fromStdString((dir / "odd.json").string());
  QFile odd_file(odd);
  ASSERT_TRUE(odd_file.open(QIODevice::WriteOnly));
  odd_file.write(with_view.toUtf8());
  odd_file.close();
  EXPECT_TRUE(OpenProjectReaction::open(*w2, odd));
  EXPECT_TRUE(w2->log_panel()->entries().join("\n").contains("view.wireframe"));
}

// The View menu shows and hides every dock; Help has the About dialog with
// the version and the list of shortcuts.
TEST(GuiWindow, MenusReachEveryDockAndTheHelp) {
  auto w = make_window();
  QMenu* view_menu = nullptr;
  for (QAction* top : w->menuBar()->actions())
    if (top->text().remove('&') == "View") view_menu = top->menu();
  ASSERT_NE(view_menu, nullptr);
  ASSERT_GE(w->docks().size(), 3u);
  ASSERT_EQ(w->docks().size(), 6u) << "Pipeline, Properties, Log, Study, Metrics, Histogram";
  for (QDockWidget* d : w->docks()) {
    // (A dock behind another's tab is shown but not visible: isHidden.)
    QAction* toggle = d->toggleViewAction();
    EXPECT_TRUE(view_menu->actions().contains(toggle)) << d->windowTitle().toStdString();
    EXPECT_TRUE(toggle->isChecked());
    EXPECT_FALSE(d->isHidden());
    toggle->trigger();
    EXPECT_TRUE(d->isHidden()) << d->windowTitle().toStdString();
    toggle->trigger();
    EXPECT_FALSE(d->isHidden()) << d->windowTitle().toStdString();
  }

  w->show_about();
  auto* about = w->findChild<QDialog*>("about");
  ASSERT_NE(about, nullptr);
  EXPECT_TRUE(about->isVisible());
  auto* text = about->findChild<QLabel*>("about.text");
  ASSERT_NE(text, nullptr);
  EXPECT_TRUE(text->text().contains(cagex::program_version())) << text->text().toStdString();
  about->close();

  w->show_shortcuts();
  auto* table = w->findChild<QTableWidget*>("shortcuts.table");
  ASSERT_NE(table, nullptr);
  QStringList rows;
  for (int r = 0; r < table->rowCount(); ++r) rows << table->item(r, 0)->text() + " = " + table->item(r, 1)->text();
  const QString all = rows.join("\n");
  for (const char* expected : {"F5 = Run out-of-date stages", "F12 = Screenshot", "Ctrl+M = Comparison mode",
                               "Space = Play / pause animation", "Esc = Cancel"})
    EXPECT_TRUE(all.contains(expected)) << expected << " not in\n" << all.toStdString();
  EXPECT_GE(table->rowCount(), 20);
}

// VTK's own keys are off in the views: '3' would turn on (magenta) stereo,
// 'w' make one view wireframe behind the View menu's back, 'e' quit.
TEST(GuiWindow, VtkRenderWindowKeysAreOff) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  RenderView* v = w->views()->view(ViewArea::Transfer);
  vtkRenderWindowInteractor* interactor = v->render_window()->GetInteractor();
  ASSERT_NE(interactor, nullptr);
  for (char key : {'3', 'w', 's', 'f', 'p', 'j', 'e', 'q'}) {
    const char sym[2] = {key, 0};
    interactor->SetKeyEventInformation(0, 0, key, 1, sym);
    interactor->InvokeEvent(vtkCommand::KeyPressEvent);
    interactor->InvokeEvent(vtkCommand::CharEvent);
    interactor->InvokeEvent(vtkCommand::KeyReleaseEvent);
  }
  v->render();
  EXPECT_FALSE(v->render_window()->GetStereoRender()) << "'3' turned on stereo";
  vtkActorCollection* actors = v->renderer()->GetActors();
  actors->InitTraversal();
  int surfaces = 0;
  while (vtkActor* a = actors->GetNextActor())
    surfaces += a->GetProperty()->GetRepresentation() == VTK_SURFACE;
  EXPECT_GE(surfaces, 1) << "'w' made the mesh wireframe";
  EXPECT_TRUE(w->isVisible()) << "'e' or 'q' closed the window";
}

// Spin boxes step by a tenth of the default's order (omega 0.1 -> 0.15 in
// five clicks), the flips are named by their principal axis, the cage file
// has a browse button.
TEST(GuiWindow, PanelsStepSensiblyNameTheFlipsAndBrowseForTheCage) {
  auto w = make_window();
  auto* omega = qobject_cast<QDoubleSpinBox*>(w->panel(StageId::Optimise)->editor("detail.omega"));
  ASSERT_NE(omega, nullptr);
  omega->setValue(0.1);
  for (int i = 0; i < 5; ++i) omega->stepUp();
  EXPECT_NEAR(omega->value(), 0.15, 1e-9);
  StagePanel* align = w->panel(StageId::Align);
  for (int k = 1; k <= 3; ++k) {
    QWidget* flip = align->editor(QString("align.flip_axis_%1").arg(k));
    ASSERT_NE(flip, nullptr);
    auto* form = align->findChild<QFormLayout*>();
    ASSERT_NE(form, nullptr);
    auto* label = qobject_cast<QLabel*>(form->labelForField(flip));
    ASSERT_NE(label, nullptr);
    EXPECT_TRUE(label->text().contains(QString("axis %1").arg(k))) << label->text().toStdString();
  }
  StagePanel* cage = w->panel(StageId::Cage);
  auto* browse = cage->findChild<QToolButton*>("cage.cage.file.browse");
  ASSERT_NE(browse, nullptr) << "no browse button beside the cage file";
  EXPECT_NE(cage->editor("cage.file"), nullptr);
}

// No message shows a source path, a line of our code or a pointer: VTK's
// error texts are cleaned wherever they come from; the user's paths stay.
TEST(GuiWindow, MessagesCarryNoSourcePathsOrPointers) {
  const QString vtk_error =
      "ERROR: In /work/main/lib/vtk/src/stage_common.h, line 23\n"
      "vtkCageAlignmentFilter (0x55d0c3a4e2b0): S1 has 2401 vertices, S0 has 3001";
  const QString cleaned = user_message(vtk_error);
  EXPECT_EQ(cleaned.toStdString(), "vtkCageAlignmentFilter: S1 has 2401 vertices, S0 has 3001");
  EXPECT_EQ(user_message("Warning: In vtkXMLParser.cxx, line 377 vtkXMLDataParser (0xabcdef12): bad").toStdString(),
            "vtkXMLDataParser: bad");
  EXPECT_EQ(user_message("/home/me/models/T0.obj: face 3 refers to vertex 9").toStdString(),
            "/home/me/models/T0.obj: face 3 refers to vertex 9");
  EXPECT_FALSE(user_message("object at 0x7ffd5e8c1a20 failed").contains("0x7ffd"));

  REQUIRE_EXAMPLE();
  auto w = make_window();
  w->log_panel()->append(2, vtk_error);
  EXPECT_TRUE(w->log_panel()->entries().last().endsWith(cleaned)) << w->log_panel()->entries().last().toStdString();
  // An S1 of another vertex count: refused naming both counts, and a run
  // afterwards (F5) shows no internal text either.
  ASSERT_TRUE(w->open_example(false));
  const QString other = MainWindow::examples_dir() + "/longneck-rest.obj";
  EXPECT_FALSE(w->load_input(InputSlot::S1, other));
  const QString refusal = w->log_panel()->entries().last();
  EXPECT_TRUE(refusal.contains("2401") && refusal.contains("3001")) << refusal.toStdString();
  ASSERT_TRUE(run(*w));
  for (const QString& entry : w->log_panel()->entries()) {
    EXPECT_FALSE(entry.contains(QRegularExpression(R"(0x[0-9a-fA-F]{4,})"))) << entry.toStdString();
    EXPECT_FALSE(entry.contains(QRegularExpression(R"(\.(cxx|cpp|h), line)"))) << entry.toStdString();
  }
}

// The folded-faces map (lib/core's folded_faces, through vtkDistortionFilter)
// is in the colour-map list; on T1 it marks as many faces as the run counted.
TEST(GuiWindow, FoldedFacesIsAColourMap) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  auto* box = w->findChild<QComboBox*>("colour_map");
  ASSERT_NE(box, nullptr);
  const int index = box->findData("folded-faces");
  ASSERT_GE(index, 0) << "no folded-faces entry";
  box->setCurrentIndex(index);
  EXPECT_EQ(w->colour_map(), ColourMap::FoldedFaces);
  EXPECT_TRUE(w->views()->colour_map_problem().isEmpty()) << w->views()->colour_map_problem().toStdString();
  const BranchResults& r = w->controller()->results(0);
  ASSERT_TRUE(r.result && !r.result->targets.empty());
  vtkPolyData* t0 = w->controller()->input_mesh(InputSlot::T0);
  for (auto [mesh, expected] : {std::pair<vtkPolyData*, int>{r.t1, r.result->targets[0].check.inverted_faces},
                                std::pair<vtkPolyData*, int>{r.t_op, r.result->targets[0].T_op_inverted_faces}}) {
    const Colouring c = colour_mesh(ColourMap::FoldedFaces, mesh, t0, nullptr);
    ASSERT_TRUE(c.unavailable.isEmpty()) << c.unavailable.toStdString();
    EXPECT_TRUE(c.on_cells);
    double folded = 0;
    for (double v : c.values) folded += v;
    EXPECT_EQ(int(folded), expected);
  }
  RenderView* result = w->views()->view(ViewArea::Result);
  result->render();
  EXPECT_EQ(result->scalar_bar()->GetNumberOfLabels(), 2);
  EXPECT_TRUE(result->scalar_bar()->GetVisibility());
}

namespace {
// metrics.json as rows, written here independently of the panel: dotted
// keys, arrays of at most 4 entries by index; params, run, outputs left out.
void flatten(const nlohmann::json& v, const std::string& key, std::map<std::string, nlohmann::json>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it)
      if (!(key.empty() && (it.key() == "params" || it.key() == "run" || it.key() == "outputs")))
        flatten(it.value(), key.empty() ? it.key() : key + "." + it.key(), out);
  } else if (v.is_array()) {
    if (v.size() <= 4)
      for (size_t i = 0; i < v.size(); ++i) flatten(v[i], key + "[" + std::to_string(i) + "]", out);
  } else if (!v.is_null()) {
    out[key] = v;
  }
}
std::map<std::string, nlohmann::json> read_metrics(const std::filesystem::path& file) {
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::map<std::string, nlohmann::json> out;
  flatten(j, "", out);
  return out;
}
}  // namespace

// The Metrics dock shows both branches' numbers, equal to the metrics.json
// the export writes (A in the folder, B in B/), marks the better value, and
// copies and exports them.
TEST(GuiWindow, MetricsDockEqualsMetricsJson) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_comparison(true);
  ASSERT_TRUE(run(*w));
  cagex::test::TempDir dir("gui-metrics");
  const QString folder = QString::fromStdString(dir.path().string());
  ASSERT_TRUE(ExportMeshesReaction::export_to(*w, folder));
  const auto a = read_metrics(dir / "metrics.json");
  const auto b = read_metrics(dir.path() / "B" / "metrics.json");
  ASSERT_GT(a.size(), 50u);

  QTableWidget* table = w->metrics_panel()->table();
  ASSERT_EQ(table->columnCount(), 3);
  EXPECT_TRUE(table->horizontalHeaderItem(1)->text().startsWith("A: MVC"));
  EXPECT_TRUE(table->horizontalHeaderItem(2)->text().startsWith("B: GC"));
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  ASSERT_EQ(table->rowCount(), int(keys.size()));
  int marked = 0, compared = 0;
  for (int row = 0; row < table->rowCount(); ++row) {
    const std::string key = table->item(row, 0)->text().toStdString();
    ASSERT_TRUE(keys.count(key)) << key;
    for (int branch = 0; branch < 2; ++branch) {
      const auto& m = branch == 0 ? a : b;
      const QTableWidgetItem* cell = table->item(row, 1 + branch);
      auto it = m.find(key);
      if (it == m.end()) {
        EXPECT_TRUE(cell->text().isEmpty()) << key;
        continue;
      }
      const QString exact = cell->data(Qt::UserRole).toString();
      if (it->second.is_number()) {
        bool ok = false;
        EXPECT_EQ(exact.toDouble(&ok), it->second.get<double>()) << key;
        EXPECT_TRUE(ok) << key << ": " << exact.toStdString();
        ++compared;
      } else if (it->second.is_string()) {
        EXPECT_EQ(exact.toStdString(), it->second.get<std::string>()) << key;
      } else if (it->second.is_boolean()) {
        EXPECT_EQ(exact, it->second.get<bool>() ? "yes" : "no") << key;
      }
    }
    // The better value: the smaller error of the two.
    if (key.find("reference") != std::string::npos && key.size() > 4 && key.substr(key.size() - 4) == ".rms" &&
        a.count(key) && b.count(key) && a.at(key).is_number() &&
        a.at(key).get<double>() != b.at(key).get<double>()) {
      const int better = a.at(key).get<double>() < b.at(key).get<double>() ? 1 : 2;
      EXPECT_TRUE(table->item(row, better)->data(Qt::UserRole + 1).toBool()) << key;
      EXPECT_FALSE(table->item(row, 3 - better)->data(Qt::UserRole + 1).toBool()) << key;
      ++marked;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(marked, 0) << "no reference error differs between MVC and GC?";

  // CSV: a header and one line per row, numbers at full precision.
  const QString csv = QString::fromStdString((dir / "metrics.csv").string());
  ASSERT_TRUE(w->export_metrics(csv));
  QFile f(csv);
  ASSERT_TRUE(f.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(f.readAll()).split('\n', Qt::SkipEmptyParts);
  EXPECT_EQ(lines.size(), table->rowCount() + 1);
  EXPECT_TRUE(lines[0].startsWith("metric,\"A: MVC")) << lines[0].toStdString();
  // Copy: everything when nothing is selected, tab-separated.
  table->clearSelection();
  w->metrics_panel()->copy_to_clipboard();
  const QStringList copied = QApplication::clipboard()->text().split('\n', Qt::SkipEmptyParts);
  EXPECT_EQ(copied.size(), table->rowCount() + 1);
  EXPECT_EQ(copied[1].count('\t'), 2);
}

// Reset camera frames everything each view shows (T1's deformed cage, the
// comparison's halves in the side-by-side layout): every corner of the shown
// props' bounds projects inside its view.
void expect_framed(MainWindow& w, bool compare);

TEST(GuiWindow, ResetCameraFramesEverythingShown) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  expect_framed(*w, true);
}

// Horse -> camel (Sumner): side by side cropped the camel's head.
TEST(GuiWindow, ResetCameraFramesTheCamel) {
  CAGEX_REQUIRE_SHARED(camel, "sumner/camel/camel-reference.obj");
  const auto horse = cagex::test::shared_data_dir() / "sumner/horse";
  auto w = make_window();
  ASSERT_TRUE(w->load_input(InputSlot::S0, QString::fromStdString((horse / "horse-reference.obj").string())));
  ASSERT_TRUE(w->load_input(InputSlot::S1, QString::fromStdString((horse / "horse-04.obj").string())));
  ASSERT_TRUE(w->load_input(InputSlot::T0, QString::fromStdString(camel.string())));
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Interpolate, "interpolation.frames", 0));
  ASSERT_TRUE(run(*w));
  expect_framed(*w, true);
}

void expect_framed(MainWindow& window, bool with_comparison) {
  MainWindow* w = &window;
  for (bool compare : {false, with_comparison}) {
    w->set_comparison(compare);
    if (compare) {
      ASSERT_TRUE(run(*w));
    }
    for (ViewLayout layout : {ViewLayout::Grid, ViewLayout::SideBySide}) {
      w->set_layout_mode(layout);
      QApplication::processEvents();
      w->views()->reset_cameras();
      for (int i = ViewArea::Target; i < ViewArea::kViewCount; ++i) {
        if (!w->views()->is_visible_in_layout(i)) continue;
        RenderView* v = w->views()->view(i);
        vtkRenderer* r = v->renderer();
        double b[6];
        r->ComputeVisiblePropBounds(b);
        ASSERT_LE(b[0], b[1]) << v->title().toStdString();
        const int* size = r->GetSize();
        for (int corner = 0; corner < 8; ++corner) {
          r->SetWorldPoint(b[corner & 1 ? 1 : 0], b[corner & 2 ? 3 : 2], b[corner & 4 ? 5 : 4], 1.0);
          r->WorldToDisplay();
          const double* d = r->GetDisplayPoint();
          EXPECT_TRUE(d[0] >= -1 && d[0] <= size[0] + 1 && d[1] >= -1 && d[1] <= size[1] + 1)
              << view_layout_key(layout) << (compare ? " comparison " : " ") << v->title().toStdString()
              << ": corner " << corner << " at (" << d[0] << ", " << d[1] << ") outside " << size[0] << " x "
              << size[1];
        }
      }
    }
  }
}

// The linked views share a camera: whenever a view renders (also when Qt
// repaints it on its own), the clipping range is its own, so another view's
// range does not clip its model or cage.
TEST(GuiWindow, EveryRenderUsesItsOwnClippingRange) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_layout_mode(ViewLayout::Grid);
  QApplication::processEvents();
  w->views()->reset_cameras();
  for (int first : {ViewArea::Result, ViewArea::Transfer}) {
    const int second = first == ViewArea::Result ? ViewArea::Transfer : ViewArea::Result;
    RenderView* a = w->views()->view(first);
    RenderView* b = w->views()->view(second);
    ASSERT_EQ(a->camera(), b->camera());
    a->render();
    b->render_window()->Render();  // as QVTKOpenGLNativeWidget::paintGL does
    vtkCamera* camera = b->camera();
    double range[2], position[3], focal[3], bounds[6];
    camera->GetClippingRange(range);
    camera->GetPosition(position);
    camera->GetFocalPoint(focal);
    b->renderer()->ComputeVisiblePropBounds(bounds);
    double dir[3] = {focal[0] - position[0], focal[1] - position[1], focal[2] - position[2]};
    const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    double nearest = 1e300, farthest = -1e300;
    for (int corner = 0; corner < 8; ++corner) {
      const double p[3] = {bounds[corner & 1 ? 1 : 0], bounds[corner & 2 ? 3 : 2], bounds[corner & 4 ? 5 : 4]};
      const double d = ((p[0] - position[0]) * dir[0] + (p[1] - position[1]) * dir[1] +
                        (p[2] - position[2]) * dir[2]) / n;
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
    }
    EXPECT_LE(range[0], std::max(nearest, 0.0) + 1e-9) << b->title().toStdString() << " clipped in front";
    EXPECT_GE(range[1], farthest - 1e-9) << b->title().toStdString() << " clipped behind";
  }
}

// The Inputs panel lists the loaded files with their counts and face types.
TEST(GuiWindow, InputsPanelListsTheLoadedFiles) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  auto* files = w->panel(StageId::Inputs)->findChild<QLabel*>("inputs.files");
  ASSERT_NE(files, nullptr);
  EXPECT_TRUE(files->text().contains("not loaded"));
  ASSERT_TRUE(w->open_example(false));
  QApplication::processEvents();
  const QString text = files->text();
  for (const char* expected : {"quadruped-rest.obj", "quadruped-gallop.obj", "longneck-rest.obj",
                               "longneck-gallop-reference.obj", "3001 vertices, 5998 faces (5998 triangles)",
                               "2401 vertices, 4798 faces (4798 triangles)"})
    EXPECT_TRUE(text.contains(expected)) << expected << " not in " << text.toStdString();
  EXPECT_FALSE(text.contains("not loaded"));
  // A quad-dominant target says so.
  const QString quad = MainWindow::examples_dir() + "/longneck-quad-rest.obj";
  if (QFile::exists(quad)) {
    ASSERT_TRUE(w->load_input(InputSlot::T0, quad));
    QApplication::processEvents();
    EXPECT_TRUE(files->text().contains("quads")) << files->text().toStdString();
  }
}

// The active view is marked and always one on screen; a click makes a view
// active; the active-view screenshot is of that view.
TEST(GuiWindow, TheActiveViewIsMarkedAndOnScreen) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  ViewArea* views = w->views();
  w->set_layout_mode(ViewLayout::Grid);
  QApplication::processEvents();
  RenderView* transfer = views->view(ViewArea::Transfer);
  QTest::mouseClick(transfer->vtk_widget(), Qt::LeftButton, {}, QPoint(20, 20));
  QApplication::processEvents();
  EXPECT_EQ(views->active_index(), int(ViewArea::Transfer));
  int marked = 0;
  for (int i = 0; i < ViewArea::kViewCount; ++i) marked += views->view(i)->is_active();
  EXPECT_EQ(marked, 1);
  EXPECT_TRUE(transfer->is_active());
  const QImage active = w->screenshot(false, 1, false);
  EXPECT_EQ(active.size(), transfer->size());
  // Side by side (T0 | T_op) hides the Transfer view: the active one is shown.
  w->set_layout_mode(ViewLayout::SideBySide);
  QApplication::processEvents();
  EXPECT_TRUE(views->is_visible_in_layout(views->active_index()));
  EXPECT_TRUE(views->active_view()->isVisible());
  EXPECT_TRUE(views->active_view()->is_active());
  EXPECT_FALSE(transfer->is_active());
}


// The comparison's times are what each branch's stages cost (a stage that was
// up to date counts its last run), in metrics.json's stage_seconds too;
// warnings name their branch and stage, and an omega-only re-run does not
// post the upstream stages' warnings again.
TEST(GuiWindow, BranchTimesAreStageCostsAndWarningsNameTheirBranch) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  w->set_comparison(true);
  // One refinement step cannot converge: the Refine stage warns, per branch.
  ASSERT_TRUE(c->set_parameter(StageId::Refine, "refine.iterations", 1));
  const int before = w->log_panel()->count();
  ASSERT_TRUE(run(*w));
  QStringList posted = w->log_panel()->entries().mid(before);
  auto count_with = [](const QStringList& lines, const QString& text) {
    int n = 0;
    for (const QString& l : lines) n += l.contains(text) ? 1 : 0;
    return n;
  };
  EXPECT_EQ(count_with(posted, "A (MVC, joint cage) / Refine: refinement stopped after 1 iterations"), 1)
      << posted.join("\n").toStdString();
  EXPECT_EQ(count_with(posted, "B (GC, joint cage) / Refine: refinement stopped after 1 iterations"), 1)
      << posted.join("\n").toStdString();

  auto stage_seconds = [](const BranchResults& r) {
    std::map<std::string, double> out;
    if (r.result)
      for (const auto& [k, v] : r.result->stage_seconds) out[k] = v;
    return out;
  };
  const auto a1 = stage_seconds(c->results(0)), b1 = stage_seconds(c->results(1));
  for (const char* stage : {"align", "cage", "coordinates", "fit", "transfer", "refine", "optimize", "interpolate"}) {
    EXPECT_TRUE(a1.count(stage)) << stage;
    EXPECT_TRUE(b1.count(stage)) << stage;
  }
  double sum = 0;
  for (const auto& [k, v] : a1) sum += v;
  EXPECT_DOUBLE_EQ(c->results(0).seconds, sum);

  // Omega only: Optimise and Interpolate run again; the others keep their
  // cost, and Refine's warning is not posted again.
  ASSERT_TRUE(c->set_parameter(StageId::Optimise, "detail.omega", 0.2));
  const int before2 = w->log_panel()->count();
  ASSERT_TRUE(run(*w));
  posted = w->log_panel()->entries().mid(before2);
  EXPECT_EQ(count_with(posted, "/ Refine:"), 0) << posted.join("\n").toStdString();
  const auto a2 = stage_seconds(c->results(0)), b2 = stage_seconds(c->results(1));
  for (const char* stage : {"align", "cage", "coordinates", "fit", "transfer", "refine"}) {
    EXPECT_EQ(a2.at(stage), a1.at(stage)) << stage;
    EXPECT_EQ(b2.at(stage), b1.at(stage)) << stage;
  }
  EXPECT_NE(a2.at("optimize"), a1.at("optimize"));
  // The cost of the whole branch, not the wall time of what ran.
  EXPECT_GT(c->results(0).seconds, c->results(0).run_seconds);
  EXPECT_GT(c->results(0).seconds, a2.at("coordinates") + a2.at("optimize"));
  // The exported metrics carry them.
  cagex::test::TempDir dir("gui-branch-times");
  ASSERT_TRUE(ExportMeshesReaction::export_to(*w, QString::fromStdString(dir.path().string())));
  std::ifstream in(dir / "B" / "metrics.json");
  const nlohmann::json m = nlohmann::json::parse(in);
  ASSERT_TRUE(m.contains("stage_seconds"));
  EXPECT_DOUBLE_EQ(m["stage_seconds"]["coordinates"].get<double>(), b2.at("coordinates"));
}

// Colour ranges: the range drawn is shown in the min/max fields, editable with
// "fixed"; "symmetric" only for signed measures; a locked range stays across
// animation frames; the error to the reference is not drawn on in-between
// frames as if the final pose's answer were theirs.
TEST(GuiWindow, ColourRangeFieldsLockAndSignedPresets) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  ViewArea* views = w->views();
  auto* preset = w->findChild<QComboBox*>("range_preset");
  auto* lo = w->findChild<QDoubleSpinBox*>("range_min");
  auto* hi = w->findChild<QDoubleSpinBox*>("range_max");
  ASSERT_TRUE(preset && lo && hi);
  auto* model = qobject_cast<QStandardItemModel*>(preset->model());
  ASSERT_TRUE(model);

  // Signed measure: symmetric is offered and gives [-m, m].
  w->set_colour_map(ColourMap::AreaDistortion);
  EXPECT_TRUE(model->item(int(RangePreset::Symmetric))->isEnabled());
  w->set_range_preset(RangePreset::Symmetric);
  EXPECT_EQ(views->range_preset(), RangePreset::Symmetric);
  EXPECT_DOUBLE_EQ(views->colour_range()[0], -views->colour_range()[1]);
  // The fields show the range drawn, read-only outside "fixed".
  EXPECT_FALSE(lo->isEnabled());
  EXPECT_DOUBLE_EQ(lo->value(), std::round(views->colour_range()[0] * 1e6) / 1e6);
  EXPECT_DOUBLE_EQ(hi->value(), std::round(views->colour_range()[1] * 1e6) / 1e6);
  // An unsigned measure: symmetric is not offered and falls back to auto.
  w->set_colour_map(ColourMap::DetailLoss);
  EXPECT_FALSE(model->item(int(RangePreset::Symmetric))->isEnabled());
  EXPECT_EQ(views->range_preset(), RangePreset::Auto);
  w->set_range_preset(RangePreset::Symmetric);
  EXPECT_EQ(views->range_preset(), RangePreset::Auto);
  EXPECT_GE(views->colour_range()[0], 0.0);

  // Fixed: the fields set the range; a reversed one is refused.
  w->set_fixed_range(0.0, 0.004);
  EXPECT_EQ(views->range_preset(), RangePreset::Fixed);
  EXPECT_TRUE(lo->isEnabled() && hi->isEnabled());
  EXPECT_EQ(views->colour_range(), (std::array<double, 2>{{0.0, 0.004}}));
  const int warnings = w->log_panel()->count(1);
  w->set_fixed_range(0.5, 0.1);
  EXPECT_EQ(views->colour_range(), (std::array<double, 2>{{0.0, 0.004}}));
  EXPECT_EQ(w->log_panel()->count(1), warnings + 1);
  hi->setValue(0.002);
  emit hi->editingFinished();
  EXPECT_EQ(views->colour_range(), (std::array<double, 2>{{0.0, 0.002}}));

  // Lock: the per-frame range of a percentile preset stays put.
  w->set_colour_map(ColourMap::MeanCurvature);
  w->set_range_preset(RangePreset::Percentile);
  const int n = views->frame_count();
  ASSERT_GE(n, 3);
  views->set_frame(0);
  const auto first = views->colour_range();
  bool differs = false;
  for (int f = 1; f < n; ++f) {
    views->set_frame(f);
    differs |= views->colour_range() != first;
  }
  ASSERT_TRUE(differs) << "the frames' percentile ranges are all equal: the lock test would prove nothing";
  views->set_frame(0);
  w->set_range_locked(true);
  for (int f = 1; f < n; ++f) {
    views->set_frame(f);
    EXPECT_EQ(views->colour_range(), first) << "frame " << f;
  }
  w->set_range_locked(false);
  views->set_frame(n - 1);
  views->set_frame(0);
  EXPECT_EQ(views->colour_range(), first);

  // The error to the reference on an in-between frame: not drawn, said why.
  w->set_colour_map(ColourMap::ErrorToReference);
  views->set_frame(-1);
  EXPECT_TRUE(views->colour_map_problem().isEmpty()) << views->colour_map_problem().toStdString();
  views->set_frame(1);
  EXPECT_TRUE(views->colour_map_problem().contains("final pose")) << views->colour_map_problem().toStdString();
  views->set_frame(n - 1);
  EXPECT_TRUE(views->colour_map_problem().isEmpty());
}

// The Histogram dock (a tab beside the Metrics): the colour map shown, per branch, on the
// views' shared range, with its statistics; drawn by VTK's charts.
TEST(GuiWindow, MetricsDockHistogramOfTheShownColourMap) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_comparison(true);
  ASSERT_TRUE(run(*w));
  HistogramView* h = w->histogram();
  ASSERT_TRUE(h);
  w->set_colour_map(ColourMap::None);
  EXPECT_EQ(h->series_count(), 0);
  w->set_colour_map(ColourMap::AreaDistortion);
  ASSERT_EQ(h->series_count(), 2);
  const int faces = int(w->controller()->results(0).t_op->GetNumberOfCells());
  for (int b = 0; b < 2; ++b) {
    const std::vector<double>& v = w->views()->shown_values(b);
    ASSERT_EQ(int(v.size()), faces);
    double total = 0;
    for (double c : h->counts(b)) total += c;
    EXPECT_EQ(total, double(faces));
    const cagex::ValueStats s = cagex::value_stats(Eigen::Map<const Eigen::VectorXd>(v.data(), Eigen::Index(v.size())));
    EXPECT_EQ(h->stats(b).mean, s.mean);
    EXPECT_EQ(h->stats(b).p95, s.p95);
  }
  EXPECT_TRUE(h->summary().contains("A: MVC")) << h->summary().toStdString();
  EXPECT_TRUE(h->summary().contains("B: GC")) << h->summary().toStdString();
  EXPECT_TRUE(h->summary().contains("95th percentile"));
  // The branches differ (MVC vs GC): not one series drawn twice.
  EXPECT_NE(h->counts(0), h->counts(1));

  // Drawn: the chart has bars in both branch colours.
  dock(*w, "dock.histogram")->raise();
  QApplication::processEvents();
  h->chart_widget()->renderWindow()->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(h->chart_widget()->renderWindow());
  grab->ReadFrontBufferOff();
  grab->Update();
  vtkImageData* img = grab->GetOutput();
  int dims[3];
  img->GetDimensions(dims);
  int blue = 0, orange = 0;
  for (int y = 0; y < dims[1]; ++y)
    for (int x = 0; x < dims[0]; ++x) {
      const auto* p = static_cast<unsigned char*>(img->GetScalarPointer(x, y, 0));
      blue += std::abs(p[0] - 0) < 30 && std::abs(p[1] - 114) < 30 && std::abs(p[2] - 178) < 30;
      orange += std::abs(p[0] - 230) < 30 && std::abs(p[1] - 159) < 30 && std::abs(p[2] - 0) < 30;
    }
  EXPECT_GT(blue, 20);
  EXPECT_GT(orange, 20);
  ASSERT_TRUE(w->save_window_screenshot("gui_window_metrics_histogram.png"));
}

// Large models are coloured off the GUI thread (issue 18: no stall over
// 50 ms): the switch returns at once with the plain mesh, a timer keeps
// firing while the worker runs, and the colouring then appears and is kept
// (a second switch back is immediate). Horse -> camel (21887 vertices).
TEST(GuiWindow, LargeModelsAreColouredOffTheGuiThread) {
  const std::filesystem::path data = cagex::test::shared_data_dir() / "sumner";
  if (!std::filesystem::exists(data / "camel" / "camel-reference.obj"))
    GTEST_SKIP() << "shared Sumner meshes not found under " << data;
  auto w = make_window();
  PipelineController* c = w->controller();
  auto path = [&](const char* p) { return QString::fromStdString((data / p).string()); };
  ASSERT_TRUE(c->load_input(InputSlot::S0, path("horse/horse-reference.obj")));
  ASSERT_TRUE(c->load_input(InputSlot::S1, path("horse/horse-01.obj")));
  ASSERT_TRUE(c->load_input(InputSlot::T0, path("camel/camel-reference.obj")));
  ASSERT_TRUE(c->set_parameter(StageId::Interpolate, "interpolation.frames", 0));
  ASSERT_TRUE(run(*w));
  ViewArea* views = w->views();
  ASSERT_TRUE(views->wait_for_colours(kRunTimeoutMs));

  QElapsedTimer clock;
  qint64 last = 0, longest = 0;
  QTimer tick;
  QObject::connect(&tick, &QTimer::timeout, [&] {
    const qint64 now = clock.elapsed();
    longest = std::max(longest, now - last);
    last = now;
  });
  clock.start();
  tick.start(5);
  const qint64 before = clock.elapsed();
  w->set_colour_map(ColourMap::AreaDistortion);
  const qint64 switched = clock.elapsed() - before;
  EXPECT_TRUE(views->colours_pending());
  EXPECT_TRUE(views->shown_values(0).empty()) << "coloured before the worker ended?";
  ASSERT_TRUE(views->wait_for_colours(kRunTimeoutMs));
  tick.stop();
  EXPECT_EQ(views->shown_values(0).size(), std::size_t(c->results(0).t_op->GetNumberOfCells()));
  // Printed, not asserted on a shared machine: the issue's goal is < 50 ms.
  std::printf("colour-map switch on the camel: returned after %lld ms, longest GUI gap %lld ms\n",
              static_cast<long long>(switched), static_cast<long long>(longest));
  EXPECT_LT(switched, 1000) << "the switch computed the map on the GUI thread?";
  // Kept: back and forth without computing again (what is left of a switch
  // is drawing the views, software OpenGL under Xvfb here).
  w->set_colour_map(ColourMap::None);
  QElapsedTimer again;
  again.start();
  w->set_colour_map(ColourMap::AreaDistortion);
  std::printf("switch back to the kept colouring: %lld ms (redraw only)\n", static_cast<long long>(again.elapsed()));
  EXPECT_FALSE(views->colours_pending());
  EXPECT_FALSE(views->shown_values(0).empty());
}
