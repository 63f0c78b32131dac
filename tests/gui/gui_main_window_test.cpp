// Drives the real MainWindow of cage-explorer on the bundled example: runs the
// pipeline to the end, switches colour maps and the comparison mode, scrubs
// the timeline, saves and reloads a project, takes screenshots through
// vtkWindowToImageFilter, re-runs after an omega change, loads a bad file.
#include <gtest/gtest.h>

#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QSpinBox>
#include <QFile>
#include <QStandardPaths>
#include <QTimer>
#include <QtTest/QTest>

#include <memory>
#include <set>

#include <vtkPolyData.h>

#include "cagex/pipeline/parameters.h"
#include "cagex/pipeline/project.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/pipeline_graph.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/ui/timeline_widget.h"
#include "cagex/ui/view_area.h"
#include "cagex/vtk/convert.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;

namespace {

constexpr int kRunTimeoutMs = 40000;

std::unique_ptr<MainWindow> make_window() {
  MainWindow::Options options;
  options.open_example_on_first_start = false;
  options.auto_run = false;
  auto w = std::make_unique<MainWindow>(options);
  w->resize(1200, 800);
  w->show();
  QApplication::processEvents();
  return w;
}

// Opens the bundled example and runs it to the end.
bool run_example(MainWindow& w) {
  if (!w.open_example(true)) return false;
  return w.controller()->wait_for_run(kRunTimeoutMs) && w.controller()->results(0).t_op;
}

// Distinct colours in a coarse sample: a blank image has one.
int distinct_colours(const QImage& image) {
  std::set<QRgb> colours;
  for (int y = 0; y < image.height(); y += 4)
    for (int x = 0; x < image.width(); x += 4) colours.insert(image.pixel(x, y));
  return int(colours.size());
}

double fraction_of_differing_pixels(const QImage& a, const QImage& b) {
  if (a.size() != b.size()) return 1.0;
  long differing = 0, total = 0;
  for (int y = 0; y < a.height(); y += 2)
    for (int x = 0; x < a.width(); x += 2, ++total) {
      const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
      differing += std::abs(qRed(p) - qRed(q)) + std::abs(qGreen(p) - qGreen(q)) +
                       std::abs(qBlue(p) - qBlue(q)) > 30;
    }
  return double(differing) / double(total);
}

#define REQUIRE_EXAMPLE()                                                                  \
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj")) {                \
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString(); \
  }

}  // namespace

TEST(GuiMainWindow, RunsTheBundledExampleToTheEnd) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w)) << w->log_panel()->entries().join("\n").toStdString();
  for (int s = 0; s < kStageCount; ++s) {
    const NodeState state = w->controller()->status(stage_at(s)).state;
    EXPECT_TRUE(state == NodeState::UpToDate || state == NodeState::Warning)
        << stage_name(stage_at(s)) << " is " << to_string(state);
    if (s > 0) {
      EXPECT_GE(w->controller()->status(stage_at(s)).last_seconds, 0.0);
    }
  }
  const BranchResults& r = w->controller()->results(0);
  ASSERT_TRUE(r.t1 && r.t_op && r.cage && r.deformed_cage);
  // T1 and T_op keep T0's vertices and faces.
  vtkPolyData* t0 = w->controller()->input_mesh(InputSlot::T0);
  EXPECT_EQ(r.t_op->GetNumberOfPoints(), t0->GetNumberOfPoints());
  EXPECT_EQ(r.t_op->GetNumberOfPolys(), t0->GetNumberOfPolys());
  // The frames between T0 and T_op and both ends.
  const int frames = w->controller()->parameter(StageId::Interpolate, "interpolation.frames").toInt() + 2;
  EXPECT_EQ(int(r.frames.size()), frames);
  EXPECT_EQ(w->timeline()->frame_count(), frames);
  // The graph shows the state and the time of each node.
  EXPECT_TRUE(w->graph()->node_text(StageId::Optimise).contains("up to date") ||
              w->graph()->node_text(StageId::Optimise).contains("warning"));
  EXPECT_EQ(w->log_panel()->count(2), 0) << w->log_panel()->entries().join("\n").toStdString();
}

TEST(GuiMainWindow, ScreenshotsAreNotBlankHaveTheSizeAndFollowTheColourMap) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_colour_map(ColourMap::None);
  const QImage plain = w->screenshot(true, 1, false);
  ASSERT_FALSE(plain.isNull());
  EXPECT_EQ(plain.size(), w->views()->size());
  EXPECT_GT(distinct_colours(plain), 50);

  w->set_colour_map(ColourMap::MeanCurvature);
  EXPECT_EQ(w->colour_map(), ColourMap::MeanCurvature);
  const QImage mean = w->screenshot(true, 1, false);
  EXPECT_GT(fraction_of_differing_pixels(plain, mean), 0.01);
  w->set_colour_map(ColourMap::ErrorToReference);
  const QImage error = w->screenshot(true, 1, false);
  EXPECT_GT(fraction_of_differing_pixels(mean, error), 0.01);
  for (RangePreset preset : {RangePreset::Symmetric, RangePreset::Percentile}) {
    w->set_range_preset(preset);
    const auto range = w->views()->colour_range();
    EXPECT_LT(range[0], range[1]);
    if (preset == RangePreset::Symmetric) {
      // The error is unsigned: symmetric falls back to auto (from 0).
      EXPECT_GE(range[0], 0.0);
    }
  }
  // A signed measure gets the symmetric range.
  w->set_colour_map(ColourMap::MeanCurvature);
  w->set_range_preset(RangePreset::Symmetric);
  EXPECT_DOUBLE_EQ(w->views()->colour_range()[0], -w->views()->colour_range()[1]);
  w->set_colour_map(ColourMap::ErrorToReference);

  // The active view alone, magnified 2x, with a transparent background.
  const RenderView* active = w->views()->active_view();
  const QImage twice = w->screenshot(false, 2, true);
  EXPECT_EQ(twice.width(), 2 * active->width());
  EXPECT_EQ(twice.height(), 2 * active->height());
  EXPECT_EQ(qAlpha(twice.pixel(1, twice.height() / 2)), 0) << "background should be transparent";

  cagex::test::TempDir dir("gui-shot");
  const QString path = QString::fromStdString((dir / "shot.png").string());
  ASSERT_TRUE(w->save_screenshot(path, true, 1, false));
  QImage reread(path);
  EXPECT_EQ(reread.size(), plain.size());
}

TEST(GuiMainWindow, ComparisonModeRunsTwoBranchesOnOneScale) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_colour_map(ColourMap::MeanCurvature);
  w->set_comparison(true);
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  const BranchResults& a = w->controller()->results(0);
  const BranchResults& b = w->controller()->results(1);
  ASSERT_TRUE(a.t_op && b.t_op);
  EXPECT_TRUE(a.label.startsWith("MVC")) << a.label.toStdString();
  EXPECT_TRUE(b.label.startsWith("GC")) << b.label.toStdString();
  ViewArea* views = w->views();
  EXPECT_TRUE(views->is_visible_in_layout(ViewArea::Result));
  EXPECT_TRUE(views->is_visible_in_layout(ViewArea::Comparison));
  EXPECT_EQ(views->view(ViewArea::Result)->camera(), views->view(ViewArea::Comparison)->camera());
  const QImage shot = w->screenshot(true, 1, false);
  EXPECT_GT(distinct_colours(shot), 50);
  // Branch B's cage from the toolbar, as a user would: only B changes.
  auto* cage_box = w->findChild<QComboBox*>("compare_cage");
  ASSERT_NE(cage_box, nullptr);
  cage_box->setCurrentText("box");
  EXPECT_EQ(w->controller()->comparison_setting("cage").toString(), "box");
  w->run();
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  EXPECT_TRUE(w->controller()->results(1).label.contains("box")) << w->controller()->results(1).label.toStdString();
  EXPECT_TRUE(w->controller()->results(0).label.contains("joint")) << w->controller()->results(0).label.toStdString();
  // Leaving the comparison keeps branch A's results.
  w->set_comparison(false);
  EXPECT_FALSE(views->is_visible_in_layout(ViewArea::Comparison));
  EXPECT_TRUE(w->controller()->results(0).t_op);
}

TEST(GuiMainWindow, TimelineScrubsTheFrames) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  TimelineWidget* timeline = w->timeline();
  ASSERT_GT(timeline->frame_count(), 1);
  timeline->set_frame(0);
  EXPECT_EQ(w->views()->frame(), 0);
  EXPECT_TRUE(w->views()->view(ViewArea::Result)->title().contains("frame 1 /"));
  timeline->set_frame(timeline->frame_count() - 1);
  EXPECT_EQ(w->views()->frame(), timeline->frame_count() - 1);
  timeline->set_fps(60);
  timeline->set_loop(true);
  timeline->set_playing(true);
  EXPECT_TRUE(timeline->playing());
  QTest::qWait(200);
  timeline->set_playing(false);
  EXPECT_FALSE(timeline->playing());
}

TEST(GuiMainWindow, ProjectSavesAndReloadsTheParameters) {
  REQUIRE_EXAMPLE();
  cagex::test::TempDir dir("gui-project");
  const QString path = QString::fromStdString((dir / "project.json").string());
  std::map<std::pair<int, QString>, QVariant> saved;
  {
    auto w = make_window();
    ASSERT_TRUE(w->open_example(false));
    PipelineController* c = w->controller();
    ASSERT_TRUE(c->set_parameter(StageId::Optimise, "detail.omega", 0.37));
    ASSERT_TRUE(c->set_parameter(StageId::Cage, "cage.kind", "box"));
    ASSERT_TRUE(c->set_parameter(StageId::Interpolate, "interpolation.frames", 7));
    ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.mode", "displacement"));
    ASSERT_TRUE(c->set_parameter(StageId::Align, "align.scale_to_target", true));
    // Values the core refuses are refused here too, with the reason logged.
    EXPECT_FALSE(c->set_parameter(StageId::Interpolate, "interpolation.frames", 2.5));
    EXPECT_FALSE(c->set_parameter(StageId::Optimise, "detail.omega", -1.0));
    EXPECT_TRUE(w->log_panel()->entries().last().contains("detail.omega"));
    w->set_colour_map(ColourMap::GaussianCurvature);
    w->set_layout_mode(ViewLayout::SideBySide);
    ASSERT_TRUE(SaveProjectReaction::save(*w, path));
    // The file is the command line's project format (`cagex run project.json`).
    const cagex::PipelineParams cli = cagex::read_project(dir / "project.json");
    EXPECT_EQ(cli.cage.kind, cagex::CageKind::Box);
    EXPECT_EQ(cli.fit.mode, cagex::FitMode::Displacement);
    EXPECT_DOUBLE_EQ(cli.detail.omega, 0.37);
    EXPECT_EQ(cli.interpolation.frames, 7) << "the window counts frames as the command line does";
    EXPECT_TRUE(cli.align.scale_to_target);
    ASSERT_EQ(cli.t0.size(), 1u);
    EXPECT_TRUE(std::filesystem::exists(cli.t0.front())) << cli.t0.front();
    for (int s = 0; s < kStageCount; ++s)
      for (const ParameterSpec& p : c->parameters(stage_at(s))) saved[{s, p.key}] = p.get();
    EXPECT_TRUE(w->recent_projects().contains(w->project_path()));
  }
  auto w = make_window();
  ASSERT_TRUE(OpenProjectReaction::open(*w, path)) << w->log_panel()->entries().join("\n").toStdString();
  for (const auto& [key, value] : saved)
    EXPECT_EQ(w->controller()->parameter(stage_at(key.first), key.second), value)
        << stage_name(stage_at(key.first)) << "." << key.second.toStdString();
  EXPECT_DOUBLE_EQ(w->controller()->parameter(StageId::Optimise, "detail.omega").toDouble(), 0.37);
  EXPECT_EQ(w->colour_map(), ColourMap::GaussianCurvature);
  EXPECT_EQ(w->views()->layout_mode(), ViewLayout::SideBySide);
  EXPECT_TRUE(w->controller()->inputs_complete());
  // The panel shows the filter's value.
  auto* omega = qobject_cast<QDoubleSpinBox*>(w->panel(StageId::Optimise)->editor("detail.omega"));
  ASSERT_NE(omega, nullptr);
  EXPECT_DOUBLE_EQ(omega->value(), 0.37);
}

TEST(GuiMainWindow, ChangingOmegaRerunsOnlyOptimiseAndInterpolate) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  std::array<int, kStageCount> before{};
  for (int s = 0; s < kStageCount; ++s) before[s] = c->status(stage_at(s)).executions;
  EXPECT_FALSE(c->run()) << "nothing is out of date";

  // Through the property panel, as a user would.
  auto* omega = qobject_cast<QDoubleSpinBox*>(w->panel(StageId::Optimise)->editor("detail.omega"));
  ASSERT_NE(omega, nullptr);
  omega->setValue(omega->value() * 2 + 0.05);
  EXPECT_EQ(c->status(StageId::Optimise).state, NodeState::OutOfDate);
  EXPECT_EQ(c->status(StageId::Interpolate).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Transfer).state, NodeState::OutOfDate);
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  for (int s = 0; s < kStageCount; ++s) {
    const StageId stage = stage_at(s);
    const int runs = c->status(stage).executions - before[s];
    if (stage == StageId::Optimise || stage == StageId::Interpolate)
      EXPECT_GT(runs, 0) << stage_name(stage);
    else
      EXPECT_EQ(runs, 0) << stage_name(stage) << " re-executed";
  }
}

// Local cages (issue 15) in the window: the Fit panel's option runs them and
// gives cagex run's result; T1's folds that the refinement repaired are not
// warned about (as cagex run does), those it did not repair would be. MVC
// with 4 parts / blend 0.03 and no fit margin (the defaults are 6 / 0.03 /
// 1, which fold none) folds 2 faces of the example's T1.
TEST(GuiMainWindow, LocalCagesRunAndRepairedFoldsAreNotWarnings) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  PipelineController* c = w->controller();
  ASSERT_TRUE(c->set_parameter(StageId::Coordinates, "coordinates.kind", "mvc"));
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_cages", false));
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_parts", 4));
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_blend", 0.03));
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_margin", 0.0));
  ASSERT_TRUE(run_example(*w));
  ASSERT_FALSE(c->results(0).result->targets.at(0).local);
  // Without local cages the Target and Transfer views draw the mesh and the cage.
  QApplication::processEvents();
  EXPECT_FALSE(c->results(0).local_cages_deformed);
  EXPECT_EQ(w->views()->view(ViewArea::Transfer)->actor_count(), 2);
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_cages", true));
  EXPECT_EQ(c->status(StageId::Transfer).state, NodeState::OutOfDate);
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  ASSERT_TRUE(c->results(0).result);
  const cagex::TargetResult& t = c->results(0).result->targets.at(0);
  ASSERT_TRUE(t.local);
  EXPECT_GT(t.local_cages.caged_parts, 0);
  // On the example, local cages fold 2 faces of T1 and the refinement repairs them.
  EXPECT_GT(t.check.inverted_faces, 0);
  EXPECT_EQ(t.refine.inverted_after, 0);
  // cagex run's result (stage_filters_test checks it bit for bit; here the error).
  ASSERT_TRUE(t.error_optimized.has_value());
  EXPECT_NEAR(t.error_optimized->rms, 0.0261, 0.0005);
  // The local boxes are drawn too: around T0 in the Target view, fitted to
  // S1 in the Transfer view (8 vertices a box, the run's own cages).
  QApplication::processEvents();
  const BranchResults& r = c->results(0);
  ASSERT_TRUE(r.local_cages_rest && r.local_cages_deformed);
  EXPECT_EQ(r.local_cages_deformed->GetNumberOfPoints(), 8 * t.local_cages.caged_parts);
  EXPECT_EQ(cagex::vtk::points_of(r.local_cages_deformed).topRows(8), t.local_cages.deformed_cages.at(0).V);
  EXPECT_EQ(w->views()->view(ViewArea::Transfer)->actor_count(), 3);
  EXPECT_EQ(w->views()->view(ViewArea::Target)->actor_count(), 3);
  for (const QString& e : w->log_panel()->entries())
    EXPECT_FALSE(e.contains("faces of T1 are inverted")) << e.toStdString();
  EXPECT_NE(c->status(StageId::Transfer).state, NodeState::Warning);
}

TEST(GuiMainWindow, ABadFileIsLoggedAndTheAppStaysUsable) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  cagex::test::TempDir dir("gui-bad");
  const QString bad = QString::fromStdString((dir / "broken.obj").string());
  {
    QFile f(bad);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("v 1 2\nthis is not a mesh\nf 1 2 9\n");
  }
  vtkPolyData* before = w->controller()->input_mesh(InputSlot::T0);
  const int errors = w->log_panel()->count(2);
  EXPECT_FALSE(w->load_input(InputSlot::T0, bad));
  EXPECT_FALSE(w->load_input(InputSlot::S1, QString::fromStdString((dir / "missing.obj").string())));
  EXPECT_EQ(w->log_panel()->count(2), errors + 2);
  EXPECT_TRUE(w->log_panel()->entries().last().contains("missing.obj"));
  EXPECT_EQ(w->controller()->input_mesh(InputSlot::T0), before) << "the previous model is kept";
  // Still usable: a parameter change runs through.
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Interpolate, "interpolation.frames", 5));
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  EXPECT_EQ(int(w->controller()->results(0).frames.size()), 5 + 2);
}

TEST(GuiMainWindow, CancelKeepsTheLastGoodResults) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  vtkPolyData* good = w->controller()->results(0).t_op;
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Cage, "cage.kind", "box"));
  ASSERT_TRUE(w->run());
  w->controller()->cancel();
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  EXPECT_FALSE(w->controller()->is_running());
  ASSERT_TRUE(w->controller()->results(0).t_op);
  // Either the run was cancelled in time (old results stay) or it had ended.
  if (w->controller()->status(StageId::Cage).state == NodeState::OutOfDate) {
    EXPECT_EQ(w->controller()->results(0).t_op.GetPointer(), good);
  }
  // And the next run completes.
  w->run();
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  EXPECT_FALSE(w->controller()->anything_out_of_date());
}


// The panels are made from lib/core's parameter table: every parameter shown
// starts at the core's default, with the core's range.
TEST(GuiMainWindow, PanelDefaultsAreTheCoreDefaults) {
  auto w = make_window();
  for (int s = 0; s < kStageCount; ++s)
    for (const ParameterSpec& spec : w->controller()->parameters(stage_at(s))) {
      const cagex::ParameterInfo& info = cagex::parameter_info(spec.key.toStdString());
      const nlohmann::json d = cagex::parameter_default(info);
      const QVariant v = spec.get();
      if (d.is_boolean()) {
        EXPECT_EQ(v.toBool(), d.get<bool>()) << info.key;
      } else if (d.is_number()) {
        EXPECT_EQ(v.toDouble(), d.get<double>()) << info.key;
      } else if (d.is_string()) {
        EXPECT_EQ(v.toString().toStdString(), d.get<std::string>()) << info.key;
      }
      EXPECT_EQ(spec.minimum, info.minimum) << info.key;
      EXPECT_EQ(spec.maximum, info.maximum) << info.key;
      QWidget* editor = w->panel(stage_at(s))->editor(spec.key);
      ASSERT_NE(editor, nullptr) << info.key;
      if (auto* box = qobject_cast<QDoubleSpinBox*>(editor)) {
        EXPECT_DOUBLE_EQ(box->value(), d.get<double>()) << info.key;
      }
      if (auto* box = qobject_cast<QSpinBox*>(editor)) {
        EXPECT_EQ(box->value(), d.get<int>()) << info.key;
      }
      if (auto* box = qobject_cast<QComboBox*>(editor)) {
        EXPECT_EQ(box->currentText().toStdString(), d.get<std::string>()) << info.key;
      }
    }
}

// An S1 with another vertex count than S0 is refused when it is loaded,
// naming both counts, and the message carries no source path or pointer.
TEST(GuiMainWindow, MismatchedS1IsRefusedWhenLoaded) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(w->open_example(false));
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  vtkPolyData* before = w->controller()->input_mesh(InputSlot::S1);
  const QString other = QString::fromStdString(
      (cagex::test::source_dir() / "resources/examples/longneck-rest.obj").string());
  EXPECT_FALSE(w->load_input(InputSlot::S1, other));
  EXPECT_EQ(w->controller()->input_mesh(InputSlot::S1), before);
  const QString last = w->log_panel()->entries().last();
  EXPECT_TRUE(last.contains("2401") && last.contains("3001")) << last.toStdString();
  EXPECT_FALSE(last.contains("0x")) << last.toStdString();
}

