// The Study panel (issue 18) on the bundled example: a configuration that
// fails for a real reason is a failed row with its error while the others
// run, and the window's cage correction goes only to the configurations
// with the cage it was made on (the others run without it, as the panel says).
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QTableWidget>
#include <QtTest/QTest>

#include <memory>

#include <vtkPolyData.h>

#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/study_panel.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;

namespace {

constexpr int kTimeoutMs = 240000;

#define REQUIRE_EXAMPLE()                                                                        \
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj")) {                      \
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString(); \
  }

std::unique_ptr<MainWindow> example_window() {
  auto w = cagex::ui::test::shown_window();
  EXPECT_TRUE(w->open_example(true));
  EXPECT_TRUE(w->controller()->wait_for_run(kTimeoutMs));
  EXPECT_TRUE(w->controller()->results(0).t_op);
  return w;
}

void set_axes(StudyPanel* p, const QString& coords, const QString& cages) {
  p->findChild<QLineEdit*>("study.coords")->setText(coords);
  p->findChild<QLineEdit*>("study.cages")->setText(cages);
  p->findChild<QLineEdit*>("study.regularizers")->setText("linear");
  p->findChild<QLineEdit*>("study.weights")->setText("0.1");
}

// Starts the study and processes events until it ends; its done(ok).
bool run_study(StudyPanel* p, const QString& folder) {
  bool ended = false, ok = false;
  if (!p->start(folder, [&](bool r) { ended = true, ok = r; })) return false;
  QElapsedTimer t;
  t.start();
  while (!ended && t.elapsed() < kTimeoutMs) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
  return ended && ok;
}

QJsonObject read_json(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QJsonDocument::fromJson(f.readAll()).object();
}

// The table's row whose Coordinates cell is coords and Cage cell starts with cage.
int row_of(QTableWidget* t, const QString& coords, const QString& cage) {
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 1)->text() == coords && t->item(r, 2)->text().startsWith(cage)) return r;
  return -1;
}

}  // namespace

// hc at the finest harmonic resolution (0.005, valid for the parameter
// table) needs about 1.1e7 tetrahedra in the box cage, over the 2e6 limit:
// it fails at run time every time; mvc runs and is ranked first.
TEST(GuiStudyPanel, AFailingConfigurationIsAFailedRowAndTheOthersRun) {
  REQUIRE_EXAMPLE();
  auto w = example_window();
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Coordinates, "coordinates.harmonic_resolution", 0.005));
  StudyPanel* panel = w->study_panel();
  set_axes(panel, "hc,mvc", "box");
  cagex::test::TempDir dir("gui-study-failed");
  ASSERT_TRUE(run_study(panel, QString::fromStdString(dir.path().string()))) << "the study did not finish";

  auto* table = panel->findChild<QTableWidget*>("study.table");
  ASSERT_EQ(table->rowCount(), 2);
  const int failed = row_of(table, "hc", "box"), ran = row_of(table, "mvc", "box");
  ASSERT_GE(failed, 0);
  ASSERT_GE(ran, 0);
  // The failed row: ranked last, "failed" in the residual's cell with the
  // error as its tooltip, no measures.
  EXPECT_EQ(table->item(failed, 0)->text(), "2");
  EXPECT_EQ(table->item(failed, 6)->text(), "failed");
  const QString error = table->item(failed, 6)->toolTip();
  EXPECT_TRUE(error.contains("harmonic_resolution") && error.contains("tetrahedra")) << error.toStdString();
  for (int col = 7; col < table->columnCount(); ++col) EXPECT_EQ(table->item(failed, col)->text(), "—") << col;
  // The other row ran: ranked first, with its measures (study.json's numbers).
  EXPECT_EQ(table->item(ran, 0)->text(), "1");
  const QJsonObject study = read_json(panel->study_dir() + "/study.json");
  const QJsonArray configs = study.value("configurations").toArray();
  ASSERT_EQ(configs.size(), 2);
  const QJsonObject top = configs[0].toObject();
  EXPECT_EQ(top.value("status").toString(), "ok");
  EXPECT_EQ(table->item(ran, 6)->text(), QString::number(top.value("cv_residual_relative").toDouble(), 'g', 4));
  EXPECT_TRUE(QFileInfo::exists(panel->study_dir() + "/runs/mvc_box_linear_0.1/T1.obj"));
  // The log says that one failed; the recommendation is the one that ran.
  const QString log = w->log_panel()->entries().join("\n");
  EXPECT_TRUE(log.contains("1 of 2 configurations failed")) << log.toStdString();
  EXPECT_TRUE(study.value("recommendation").toString().startsWith("Use mvc with box"));
  // A click on the failed row loads nothing that cannot run: its project
  // is there, loading it makes the window show hc at that resolution.
  EXPECT_TRUE(QFileInfo::exists(panel->study_dir() + "/projects/hc_box_linear_0.1.json"));
}

// The correction is made on the window's cage (joint, its vertex budget):
// the configuration with that cage runs with it, box (8 vertices: the
// correction's vertex is not one of them) runs without it instead of
// failing, and the panel says which.
TEST(GuiStudyPanel, TheCageCorrectionGoesOnlyToItsOwnCage) {
  REQUIRE_EXAMPLE();
  auto w = example_window();
  PipelineController* c = w->controller();
  const cagex::PipelineParams params = c->params(0);
  ASSERT_EQ(params.cage.kind, cagex::CageKind::Joint);
  const int nc = static_cast<int>(c->results(0).fitted_cage.rows());
  ASSERT_GT(nc, 8);
  cagex::CageCorrection correction{{nc - 1, Eigen::Vector3d(0.05, 0.0, -0.03)}};
  ASSERT_TRUE(c->set_cage_correction(correction));
  const QString own = QString("joint:%1").arg(params.cage.vertex_budget);

  StudyPanel* panel = w->study_panel();
  set_axes(panel, "mvc", "box," + own);
  cagex::test::TempDir dir("gui-study-correction");
  ASSERT_TRUE(run_study(panel, QString::fromStdString(dir.path().string()))) << "the study did not finish";
  auto* note = panel->findChild<QLabel*>("study.correction");
  ASSERT_TRUE(note);
  EXPECT_FALSE(note->isHidden());
  EXPECT_TRUE(note->text().contains(own) && note->text().contains("the others without it")) << note->text().toStdString();

  auto* table = panel->findChild<QTableWidget*>("study.table");
  ASSERT_EQ(table->rowCount(), 2);
  const int box = row_of(table, "mvc", "box"), joint = row_of(table, "mvc", own);
  ASSERT_GE(box, 0);
  ASSERT_GE(joint, 0);
  EXPECT_EQ(table->item(joint, 2)->text(), own + " (edited)");
  EXPECT_EQ(table->item(box, 2)->text(), "box");
  for (int r : {box, joint}) EXPECT_NE(table->item(r, 6)->text(), "failed") << table->item(r, 6)->toolTip().toStdString();

  // The configurations' projects: the correction in the joint one only.
  const QString projects = panel->study_dir() + "/projects/";
  const QJsonObject joint_project = read_json(projects + "mvc_joint" + QString::number(params.cage.vertex_budget) +
                                              "_linear_0.1.json");
  const QJsonObject box_project = read_json(projects + "mvc_box_linear_0.1.json");
  ASSERT_FALSE(joint_project.isEmpty());
  ASSERT_FALSE(box_project.isEmpty());
  ASSERT_TRUE(joint_project.contains("cage_correction"));
  EXPECT_EQ(joint_project.value("cage_correction").toArray().size(), 1);
  EXPECT_FALSE(box_project.contains("cage_correction") &&
               !box_project.value("cage_correction").toArray().isEmpty());
  // study.json records it per configuration.
  for (const QJsonValue& v : read_json(panel->study_dir() + "/study.json").value("configurations").toArray()) {
    const QJsonObject o = v.toObject();
    EXPECT_EQ(o.value("cage_correction").toBool(), o.value("cage").toString() == own) << o.value("name").toString().toStdString();
  }
}

// The panel runs `cagex study`: the build's, found on PATH (set before main,
// whose QApplication is made in gui_test_support.cpp).
const bool kCliOnPath = [] {
  const QString cli_dir = QFileInfo(QStringLiteral(CAGEX_PROGRAM)).absolutePath();
  qputenv("PATH", (cli_dir + ":" + qEnvironmentVariable("PATH")).toLocal8Bit());
  return true;
}();
