#include "gui_test_support.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QFileInfo>
#include <QSettings>
#include <QStandardPaths>
#include <QtTest/QTest>

#include "cagex/ui/surface_format.h"
#include "test_support.h"

namespace cagex::ui::test {

std::unique_ptr<MainWindow> shown_window() {
  MainWindow::Options options;
  options.open_example_on_first_start = false;
  options.auto_run = false;
  options.restore_layout = false;
  auto w = std::make_unique<MainWindow>(options);
  w->show();
  EXPECT_TRUE(QTest::qWaitForWindowExposed(w.get()));
  return w;
}

}  // namespace cagex::ui::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  const QString program = QFileInfo(QString::fromLocal8Bit(argv[0])).fileName();
  static cagex::test::TempDir settings_dir((program + "-settings").toStdString());
  const QString settings = QString::fromStdString(settings_dir.path().string());
  QSettings::setPath(QSettings::NativeFormat, QSettings::UserScope, settings);
  QSettings::setPath(QSettings::IniFormat, QSettings::UserScope, settings);
  QStandardPaths::setTestModeEnabled(true);
  cagex::ui::set_default_surface_format();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("cage-explorer-test");
  QApplication::setApplicationName(program);
  return RUN_ALL_TESTS();
}
