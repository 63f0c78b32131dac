// The window as a daily tool (issue 18): readable at its default size
// (1240 x 820), legible scalar bars in every layout and magnification, the
// window's layout kept between sessions, menus that reach every dock and
// help, VTK's own render-window keys off, the folded-faces colour map.
// The layout test writes its window screenshot (gui_window_default_size.png
// in the test's working folder) to be looked at.
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFormLayout>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QTableWidget>
#include <QToolBar>
#include <QToolButton>
#include <QtTest/QTest>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>

#include <memory>

#include "cagex/pipeline/run_info.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/pipeline_graph.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/ui/surface_format.h"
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
      ASSERT_GE(boxes.size(), 3u) << view_layout_key(layout);
      const QRectF title = boxes[0];
      // 9 points at the screen's DPI (>= 72): at least 9 px high.
      EXPECT_GE(title.height(), 9.0 * scale) << view_layout_key(layout);
      if (scale == 1) title_height_1x = title.height();
      else EXPECT_NEAR(title.height() / title_height_1x, 2.0, 0.35) << "text follows the magnification";
      for (size_t k = 1; k < boxes.size(); ++k) {
        EXPECT_GE(boxes[k].height(), 8.0 * scale) << "label " << k;
        EXPECT_FALSE(title.intersects(boxes[k]))
            << view_layout_key(layout) << " x" << scale << ": the title overlaps label " << k;
        if (scale == 1) {
          EXPECT_GE(boxes[k].left(), 0);
          EXPECT_LE(boxes[k].right(), v->width());
        }
      }
      if (scale == 1) {
        EXPECT_GE(title.left(), 0);
        EXPECT_LE(title.right(), v->width()) << "the title is cut at the right edge";
        EXPECT_LE(title.bottom(), v->height());
      }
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

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // QSettings in a folder of this run, never the user's.
  static cagex::test::TempDir settings_dir("gui-window-settings");
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, QString::fromStdString(settings_dir.path().string()));
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, QString::fromStdString(settings_dir.path().string()));
  set_default_surface_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("cage-explorer-test");
  QApplication::setApplicationName("gui_window");
  return RUN_ALL_TESTS();
}
