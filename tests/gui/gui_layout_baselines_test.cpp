// The window's layout at its default size (issue 18), compared with baseline
// screenshots: the whole window at 1240 x 820 on the bundled example, in the
// single, 2x2 and side-by-side layouts, halved (620 x 410) and compared with
// tests/gui/baselines/layout-*.png. The comparison survives font
// antialiasing and the changing run times in the texts: a pixel differs when
// a channel is off by more than kChannelTolerance (of 255) after the
// halving, and the test fails when more than kMaxDifferingFraction of the
// pixels differ. On a failure the actual image and a diff image (differing
// pixels red over a faded actual) are written to the test's working folder
// (build/tests/gui/layout-*-actual.png, -diff.png).
//
// Regenerate the baselines (after a deliberate change of the layout, looked
// at): CAGEX_UPDATE_BASELINES=1 ctest -R gui_layout_baselines (under a
// display, scripts/with-display.sh); the test then writes them into the
// source tree instead of comparing.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QImage>
#include <QtTest/QTest>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <vtkPolyData.h>

#include "cagex/ui/main_window.h"
#include "cagex/ui/view_area.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;

namespace {

constexpr int kChannelTolerance = 48;
constexpr double kMaxDifferingFraction = 0.01;

QString baseline_dir() {
  return QString::fromStdString((cagex::test::source_dir() / "tests" / "gui" / "baselines").string());
}

struct Comparison {
  double differing = 0;  // fraction of the pixels
  double mean = 0;       // mean absolute channel difference
  QImage diff;
};

Comparison compare(const QImage& actual, const QImage& baseline) {
  Comparison c;
  c.diff = QImage(actual.size(), QImage::Format_RGB32);
  long long bad = 0, sum = 0;
  for (int y = 0; y < actual.height(); ++y)
    for (int x = 0; x < actual.width(); ++x) {
      const QRgb a = actual.pixel(x, y), b = baseline.pixel(x, y);
      const int d = std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)),
                              std::abs(qBlue(a) - qBlue(b))});
      sum += std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) + std::abs(qBlue(a) - qBlue(b));
      const int grey = qGray(a) / 3;
      if (d > kChannelTolerance) {
        ++bad;
        c.diff.setPixel(x, y, qRgb(255, 0, 0));
      } else {
        c.diff.setPixel(x, y, qRgb(grey + d, grey + d, grey + d));
      }
    }
  const double n = double(actual.width()) * actual.height();
  c.differing = bad / n;
  c.mean = sum / (3 * n);
  return c;
}

}  // namespace

TEST(GuiLayoutBaselines, TheDefaultSizeLooksAsItsBaselines) {
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj"))
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString();
  auto w = cagex::ui::test::shown_window();
  ASSERT_EQ(w->size(), QSize(1240, 820));
  ASSERT_TRUE(w->open_example(true));
  ASSERT_TRUE(w->controller()->wait_for_run(120000));
  ASSERT_TRUE(w->controller()->results(0).t_op);
  w->set_colour_map(ColourMap::ErrorToReference);
  // What differs between checkouts stays out of the picture: the Inputs
  // panel and the log show the files' paths, so the properties show a
  // stage's parameters and the bottom docks the histogram.
  w->select_stage(StageId::Transfer);
  w->findChild<QDockWidget*>("dock.histogram")->raise();
  const bool update = qEnvironmentVariableIsSet("CAGEX_UPDATE_BASELINES");
  for (ViewLayout layout : {ViewLayout::Single, ViewLayout::Grid, ViewLayout::SideBySide}) {
    w->set_layout_mode(layout);
    if (layout == ViewLayout::Single) w->views()->set_active_view(ViewArea::Result);
    QApplication::processEvents();
    w->views()->reset_cameras();
    w->views()->refresh();
    QApplication::processEvents();
    const QImage full = w->window_screenshot();
    ASSERT_EQ(full.size(), QSize(1240, 820));
    const QImage actual = full.convertToFormat(QImage::Format_RGB32)
                              .scaled(full.size() / 2, Qt::IgnoreAspectRatio, Qt::SmoothTransformation);
    const QString name = QString("layout-%1").arg(view_layout_key(layout));
    const QString baseline_path = baseline_dir() + "/" + name + ".png";
    if (update) {
      ASSERT_TRUE(QDir().mkpath(baseline_dir()));
      ASSERT_TRUE(actual.save(baseline_path, "PNG", 9)) << baseline_path.toStdString();
      std::printf("baseline written: %s\n", baseline_path.toUtf8().constData());
      continue;
    }
    QImage baseline(baseline_path);
    ASSERT_FALSE(baseline.isNull()) << baseline_path.toStdString()
                                    << ": no baseline (CAGEX_UPDATE_BASELINES=1 writes it)";
    baseline = baseline.convertToFormat(QImage::Format_RGB32);
    ASSERT_EQ(baseline.size(), actual.size()) << name.toStdString();
    const Comparison c = compare(actual, baseline);
    std::printf("%s: %.3f %% of the pixels differ by more than %d, mean difference %.2f\n",
                name.toUtf8().constData(), 100 * c.differing, kChannelTolerance, c.mean);
    if (c.differing > kMaxDifferingFraction) {
      actual.save(name + "-actual.png");
      c.diff.save(name + "-diff.png");
      ADD_FAILURE() << name.toStdString() << ": " << 100 * c.differing << " % of the pixels differ from "
                    << baseline_path.toStdString() << " (at most " << 100 * kMaxDifferingFraction
                    << " %); see " << QDir::current().filePath(name + "-actual.png").toStdString() << " and "
                    << QDir::current().filePath(name + "-diff.png").toStdString();
    }
  }
}

