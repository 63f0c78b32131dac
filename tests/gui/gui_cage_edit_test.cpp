// The cage in the user's hands (issue 18), on the real window and the bundled
// example: a dragged cage vertex moves T1 by the transfer's matrix product
// (T = A_t V + B_t N(V)) and undo restores T1 bit for bit; a drag through
// the handle widget's own mouse events; the edited project run by `cagex
// run` gives the window's T1; undo and redo of parameter edits through the
// Edit menu; a cancelled run keeps the stages upstream of the one it
// stopped. Writes gui_cage_edit_handles.png (the T1 view with the handles
// at the default window size) in the test's working folder, to be looked at.
#include <gtest/gtest.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkHandleRepresentation.h>
#include <vtkHandleWidget.h>
#include <vtkPolyData.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <QAction>
#include <QApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFile>
#include <QProcess>
#include <QSpinBox>
#include <QUndoStack>
#include <QtTest/QTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cagex/fit/transfer.h"
#include "cagex/mesh/mesh_io.h"
#include "cagex/pipeline/project.h"
#include "cagex/ui/cage_editor.h"
#include "cagex/ui/edit_history.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/stage_panel.h"
#include "cagex/vtk/convert.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;

namespace {

constexpr int kRunTimeoutMs = 90000;

std::unique_ptr<MainWindow> make_window() {
  auto w = cagex::ui::test::shown_window();
  QApplication::processEvents();
  return w;
}

bool run(MainWindow& w) { return w.run() && w.controller()->wait_for_run(kRunTimeoutMs); }

bool run_example(MainWindow& w) {
  return w.open_example(true) && w.controller()->wait_for_run(kRunTimeoutMs) &&
         w.controller()->results(0).t_op;
}

// MVC with the global cage alone: T1 = phi V, linear in the cage (the
// defaults' local cages are in WithLocalCagesThePreviewIsTheRunsBlend).
void paper_transfer(MainWindow& w) {
  PipelineController* c = w.controller();
  ASSERT_TRUE(c->set_parameter(StageId::Coordinates, "coordinates.kind", "mvc"));
  ASSERT_TRUE(c->set_parameter(StageId::Fit, "fit.local_cages", false));
}

Eigen::MatrixX3d t1_of(const MainWindow& w) {
  return cagex::vtk::points_of(w.controller()->results(0).t1);
}

double bbox_diagonal(const Eigen::MatrixX3d& V) {
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}

// The cage vertex that moves T1 the most (the largest column sum of |phi|).
int most_influential_vertex(const BranchResults& r) {
  Eigen::Index best = 0;
  r.target_coordinates->phi.cwiseAbs().colwise().sum().maxCoeff(&best);
  return int(best);
}

QAction* action(MainWindow& w, const char* name) { return w.findChild<QAction*>(name); }

#define REQUIRE_EXAMPLE()                                                                        \
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj")) {                      \
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString(); \
  }

}  // namespace

TEST(GuiCageEdit, DragMovesT1ByTheMatrixProductAndUndoRestoresIt) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  paper_transfer(*w);
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  ASSERT_TRUE(c->can_edit_cage());
  const BranchResults& r = c->results(0);
  const Eigen::MatrixX3d T1_run = t1_of(*w);
  const Eigen::MatrixX3d fitted = r.fitted_cage;
  ASSERT_EQ(fitted.rows(), r.rest_cage->num_vertices());

  // Edit > Edit cage vertices: one handle per cage vertex, at the vertex.
  QAction* edit = action(*w, "edit.cage");
  ASSERT_TRUE(edit);
  edit->setChecked(true);
  CageEditor* editor = w->cage_editor();
  ASSERT_EQ(editor->handle_count(), int(fitted.rows()));
  double p[3];
  editor->handle(3)->GetHandleRepresentation()->GetWorldPosition(p);
  EXPECT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(fitted.row(3)));

  // A drag of the vertex that matters most, in two moves.
  const int v = most_influential_vertex(r);
  const double diag = bbox_diagonal(T1_run);
  const Eigen::Vector3d d(0.04 * diag, 0.03 * diag, -0.02 * diag);
  editor->begin_drag(v);
  editor->drag_to(fitted.row(v).transpose() + 0.5 * d);
  editor->drag_to(fitted.row(v).transpose() + d);
  const Eigen::MatrixX3d T1_live = t1_of(*w);  // before the drag's end: the live preview
  editor->end_drag();
  // One matrix product per drag event (its speed on horse -> camel is in
  // BENCHMARKS.md, BM_CageEditPreview_*): printed, not asserted.
  std::printf("preview (corrected cage + transfer) of %ld points: %.3f ms\n", long(T1_live.rows()),
              1e3 * c->last_preview_seconds());

  // The correction: one vertex, its offset.
  ASSERT_EQ(c->cage_correction().size(), 1u);
  EXPECT_EQ(c->cage_correction()[0].vertex, v);
  EXPECT_LT((c->cage_correction()[0].offset - d).norm(), 1e-12 * diag);

  // T1 = A_t V' (mean value coordinates: no face term), V' the fit plus the
  // offset: the product computed here on its own agrees, and T1 moved.
  ASSERT_EQ(r.target_coordinates->kind, cagex::CoordinateKind::MeanValue);
  Eigen::MatrixX3d V = fitted;
  V.row(v) += (fitted.row(v) + d.transpose()) - fitted.row(v);
  const Eigen::MatrixX3d expected = r.target_coordinates->phi * V;
  const Eigen::MatrixX3d T1_edit = t1_of(*w);
  EXPECT_LT((T1_edit - expected).cwiseAbs().maxCoeff(), 1e-12 * diag);
  EXPECT_EQ(T1_edit, T1_live);
  // The change is phi(:, v) d^T exactly as the product says.
  const Eigen::MatrixX3d change = r.target_coordinates->phi.col(v) * d.transpose();
  EXPECT_LT((T1_edit - T1_run - change).cwiseAbs().maxCoeff(), 1e-9 * diag);
  EXPECT_GT((T1_edit - T1_run).rowwise().norm().maxCoeff(), 0.005 * diag);
  // The shown deformed cage moved with it.
  EXPECT_EQ(c->edited_cage(), cagex::corrected_cage(fitted, c->cage_correction()));

  // The transfer and what follows are out of date, the fit is not.
  EXPECT_EQ(c->status(StageId::Transfer).state, NodeState::OutOfDate);
  EXPECT_EQ(c->status(StageId::Optimise).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Fit).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Align).state, NodeState::OutOfDate);

  // Undo (Ctrl+Z) restores T1 bit for bit, redo brings the edit back.
  QAction* undo = action(*w, "edit.undo");
  QAction* redo = action(*w, "edit.redo");
  ASSERT_TRUE(undo && redo);
  EXPECT_EQ(undo->shortcut(), QKeySequence(QKeySequence::Undo));
  EXPECT_TRUE(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::Key_Y)));
  EXPECT_TRUE(redo->shortcuts().contains(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z)));
  EXPECT_TRUE(undo->isEnabled());
  EXPECT_TRUE(undo->text().contains("Move cage vertex"));
  undo->trigger();
  EXPECT_TRUE(c->cage_correction().empty());
  EXPECT_EQ(t1_of(*w), T1_run);
  EXPECT_EQ(c->edited_cage(), fitted);
  editor->handle(v)->GetHandleRepresentation()->GetWorldPosition(p);
  EXPECT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), Eigen::Vector3d(fitted.row(v)));
  redo->trigger();
  EXPECT_EQ(t1_of(*w), T1_edit);

  // Applying runs from the transfer on; the pipeline's T1 is the preview's,
  // and nothing upstream ran again.
  const int align_runs = c->status(StageId::Align).executions;
  const int fit_runs = c->status(StageId::Fit).executions;
  const int transfer_runs = c->status(StageId::Transfer).executions;
  ASSERT_TRUE(run(*w));
  EXPECT_EQ(c->status(StageId::Align).executions, align_runs);
  EXPECT_EQ(c->status(StageId::Fit).executions, fit_runs);
  EXPECT_GT(c->status(StageId::Transfer).executions, transfer_runs);
  EXPECT_EQ(t1_of(*w), T1_edit);
  ASSERT_TRUE(c->results(0).result);
  EXPECT_EQ(c->results(0).result->targets[0].T1.V, T1_edit);
  EXPECT_FALSE(c->anything_out_of_date());

  // Reset: back to the fit (one more undo step), the same T1 as the first run.
  EXPECT_TRUE(editor->reset());
  EXPECT_EQ(t1_of(*w), T1_run);
  EXPECT_TRUE(undo->text().contains("Reset cage edits"));
  undo->trigger();
  EXPECT_EQ(t1_of(*w), T1_edit);

  // The edited cage saved: the rest cage's triangles at the edited positions.
  cagex::test::TempDir tmp("gui-cage-edit");
  const QString cage_path = QString::fromStdString((tmp.path() / "edited_cage.obj").string());
  ASSERT_TRUE(editor->save_edited_cage(cage_path));
  const cagex::SurfaceMesh saved = cagex::read_mesh(cage_path.toStdString());
  EXPECT_EQ(saved.num_vertices(), int(fitted.rows()));
  EXPECT_EQ(saved.V, c->edited_cage());
}

// The defaults (local cages): the preview is the global cage's product
// blended with the run's local cages, T1 = blend(A_t V'), and the
// run after the drag gives the same T1 (its local cages are fitted again on
// the corrected cage; a small edit cages the same parts).
TEST(GuiCageEdit, WithLocalCagesThePreviewIsTheRunsBlend) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  const BranchResults& r = c->results(0);
  ASSERT_TRUE(r.local_cages);
  ASSERT_GT(r.local_cages->caged_parts, 0);
  const auto local = r.local_cages;
  const cagex::Cage rest = *r.rest_cage;
  const auto coords = r.target_coordinates;
  ASSERT_EQ(coords->kind, cagex::CoordinateKind::MeanValue);
  const Eigen::MatrixX3d T1_run = t1_of(*w);
  const Eigen::MatrixX3d fitted = r.fitted_cage;
  action(*w, "edit.cage")->setChecked(true);
  CageEditor* editor = w->cage_editor();
  const int v = most_influential_vertex(r);
  const double diag = bbox_diagonal(T1_run);
  const Eigen::Vector3d d(0.01 * diag, -0.005 * diag, 0.0);
  editor->begin_drag(v);
  editor->drag_to(fitted.row(v).transpose() + d);
  const Eigen::MatrixX3d live = t1_of(*w);
  editor->end_drag();
  Eigen::MatrixX3d V = fitted;
  V.row(v) += d.transpose();
  const Eigen::MatrixX3d expected = cagex::blend_local_cages(*local, cagex::transfer(*coords, rest, V));
  EXPECT_LT((live - expected).cwiseAbs().maxCoeff(), 1e-12 * diag);
  // Inside the local boxes the global cage's edit is (mostly) overridden.
  const Eigen::MatrixX3d global_only = cagex::transfer(*coords, rest, V);
  EXPECT_GT((live - global_only).cwiseAbs().maxCoeff(), 1e-3 * diag);
  ASSERT_TRUE(run(*w));
  const cagex::PipelineResult& after = *c->results(0).result;
  ASSERT_EQ(after.targets[0].local_cages.caged_parts, local->caged_parts);
  EXPECT_LT((t1_of(*w) - live).cwiseAbs().maxCoeff(), 1e-12 * diag);
}

TEST(GuiCageEdit, ADragDuringARunCancelsItAndIsAppliedAfter) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  action(*w, "edit.cage")->setChecked(true);
  CageEditor* editor = w->cage_editor();
  const Eigen::MatrixX3d fitted = c->results(0).fitted_cage;
  const int v = most_influential_vertex(c->results(0));
  const double diag = bbox_diagonal(t1_of(*w));
  // A first edit and its run (as the window's auto-run starts it).
  editor->begin_drag(v);
  editor->drag_to(fitted.row(v).transpose() + Eigen::Vector3d(0.02 * diag, 0, 0));
  editor->end_drag();
  ASSERT_EQ(c->cage_correction().size(), 1u);
  const int align_runs = c->status(StageId::Align).executions;
  ASSERT_TRUE(w->run());
  // The handles stay; a second drag while it runs cancels it.
  EXPECT_EQ(editor->handle_count(), int(fitted.rows()));
  const int u = (v + 1) % int(fitted.rows());
  ASSERT_TRUE(c->is_running());
  editor->begin_drag(u);
  editor->drag_to(fitted.row(u).transpose() + Eigen::Vector3d(0, 0.02 * diag, 0));
  const Eigen::MatrixX3d live = t1_of(*w);
  editor->end_drag();
  EXPECT_EQ(c->cage_correction().size(), 1u) << "not while the cancelled run is ending";
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  QApplication::processEvents();
  // Applied when the run stopped: both vertices, one undo step each.
  ASSERT_EQ(c->cage_correction().size(), 2u);
  EXPECT_EQ(c->cage_correction()[0].vertex, std::min(u, v));
  EXPECT_EQ(t1_of(*w), live);
  EXPECT_EQ(c->status(StageId::Transfer).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Fit).state, NodeState::OutOfDate);
  EXPECT_EQ(editor->handle_count(), int(fitted.rows()));
  ASSERT_TRUE(run(*w));
  EXPECT_EQ(c->status(StageId::Align).executions, align_runs);
  EXPECT_EQ(t1_of(*w), live);
  EXPECT_TRUE(w->history()->undo());
  EXPECT_EQ(c->cage_correction().size(), 1u);
}

TEST(GuiCageEdit, HandleWidgetDragThroughMouseEvents) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  w->set_layout_mode(ViewLayout::Single);
  w->views()->set_active_view(ViewArea::Transfer);
  action(*w, "edit.cage")->setChecked(true);
  QApplication::processEvents();
  RenderView* view = w->views()->view(ViewArea::Transfer);
  view->render();
  const int v = most_influential_vertex(c->results(0));
  const Eigen::MatrixX3d before = t1_of(*w);
  // The handle's place on screen, then press, move 25 px right, release.
  double world[4] = {c->results(0).fitted_cage(v, 0), c->results(0).fitted_cage(v, 1),
                     c->results(0).fitted_cage(v, 2), 1};
  vtkRenderer* ren = view->renderer();
  ren->SetWorldPoint(world);
  ren->WorldToDisplay();
  double display[3];
  ren->GetDisplayPoint(display);
  vtkRenderWindowInteractor* interactor = view->render_window()->GetInteractor();
  const int x = int(std::lround(display[0])), y = int(std::lround(display[1]));
  interactor->SetEventInformation(x, y);
  interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
  interactor->InvokeEvent(vtkCommand::LeftButtonPressEvent);
  EXPECT_EQ(w->cage_editor()->dragged_vertex(), v)
      << "the press at (" << x << ", " << y << ") picks the handle";
  for (int dx = 5; dx <= 25; dx += 5) {
    interactor->SetEventInformation(x + dx, y);
    interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
  }
  interactor->InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
  ASSERT_EQ(c->cage_correction().size(), 1u);
  EXPECT_EQ(c->cage_correction()[0].vertex, v);
  // It moved in the view plane: along the camera's right, not its depth.
  const Eigen::Vector3d offset = c->cage_correction()[0].offset;
  double dop[3];
  ren->GetActiveCamera()->GetDirectionOfProjection(dop);
  EXPECT_GT(offset.norm(), 0.0);
  EXPECT_LT(std::abs(offset.dot(Eigen::Vector3d(dop[0], dop[1], dop[2]))),
            1e-6 * offset.norm() + 1e-12);
  EXPECT_GT((t1_of(*w) - before).cwiseAbs().maxCoeff(), 0.0);
  w->history()->undo();
  EXPECT_EQ(t1_of(*w), before);
}

TEST(GuiCageEdit, EditedProjectThroughCagexRunGivesTheWindowsT1) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  const BranchResults& r = c->results(0);
  const int v = most_influential_vertex(r);
  const double diag = bbox_diagonal(t1_of(*w));
  CageEditor* editor = w->cage_editor();
  action(*w, "edit.cage")->setChecked(true);
  editor->begin_drag(v);
  editor->drag_to(r.fitted_cage.row(v).transpose() + Eigen::Vector3d(0, 0.05 * diag, 0));
  editor->end_drag();
  editor->begin_drag((v + 1) % int(r.fitted_cage.rows()));
  editor->drag_to(r.fitted_cage.row((v + 1) % r.fitted_cage.rows()).transpose() +
                  Eigen::Vector3d(-0.03 * diag, 0, 0));
  editor->end_drag();
  ASSERT_EQ(c->cage_correction().size(), 2u);
  ASSERT_TRUE(run(*w));
  const Eigen::MatrixX3d T1_window = t1_of(*w);

  cagex::test::TempDir tmp("gui-cage-edit-cli");
  const QString project = QString::fromStdString((tmp.path() / "edited.json").string());
  ASSERT_TRUE(SaveProjectReaction::save(*w, project));
  {
    std::ifstream in(project.toStdString());
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_TRUE(j.contains("cage_correction"));
    EXPECT_EQ(j["cage_correction"].size(), 2u);
  }
  // The window's export and `cagex run` of the saved project: the same files.
  const QString gui_out = QString::fromStdString((tmp.path() / "gui").string());
  ASSERT_TRUE(ExportMeshesReaction::export_to(*w, gui_out));
  const QString cli_out = QString::fromStdString((tmp.path() / "cli").string());
  QProcess cli;
  cli.start(CAGEX_CLI_PATH, {"run", project, "--out", cli_out, "--quiet"});
  ASSERT_TRUE(cli.waitForFinished(kRunTimeoutMs));
  ASSERT_EQ(cli.exitCode(), 0) << cli.readAllStandardError().toStdString();
  const cagex::SurfaceMesh T1_cli = cagex::read_mesh((tmp.path() / "cli" / "T1.obj").string());
  EXPECT_EQ(T1_cli.V, T1_window) << "OBJ keeps %.17g: the same doubles";
  for (const char* name : {"T1.obj", "T_op.obj", "cage_deformed.obj"}) {
    std::ifstream a((tmp.path() / "cli" / name).string(), std::ios::binary),
        b((tmp.path() / "gui" / name).string(), std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(a)), {}),
        sb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(sa.empty()) << name;
    EXPECT_TRUE(sa == sb) << name << " differs between cagex run and the window";
  }
  // And a project whose correction names a vertex the cage does not have is
  // refused by the run with the reason.
  {
    std::ifstream in(project.toStdString());
    nlohmann::json j = nlohmann::json::parse(in);
    j["cage_correction"][0]["vertex"] = 100000;
    std::ofstream out((tmp.path() / "bad.json").string());
    out << j.dump(1);
  }
  QProcess bad;
  bad.start(CAGEX_CLI_PATH,
            {"run", QString::fromStdString((tmp.path() / "bad.json").string()), "--out",
             QString::fromStdString((tmp.path() / "bad").string()), "--quiet"});
  ASSERT_TRUE(bad.waitForFinished(kRunTimeoutMs));
  EXPECT_NE(bad.exitCode(), 0);
  EXPECT_TRUE(QString(bad.readAllStandardError()).contains("vertex 100000"));
}

TEST(GuiCageEdit, ParameterEditsUndoAndRedo) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  EditHistory* history = w->history();
  const double omega0 = c->parameter(StageId::Optimise, "detail.omega").toDouble();
  auto* box = w->panel(StageId::Optimise)->findChild<QDoubleSpinBox*>("optimise.detail.omega");
  ASSERT_TRUE(box);
  const int steps = history->stack()->count();
  box->setValue(0.5);
  EXPECT_EQ(c->parameter(StageId::Optimise, "detail.omega").toDouble(), 0.5);
  EXPECT_EQ(c->status(StageId::Optimise).state, NodeState::OutOfDate);
  EXPECT_EQ(history->stack()->count(), steps + 1);
  // A second value at once (typing, a held arrow) is the same step.
  box->setValue(0.6);
  EXPECT_EQ(history->stack()->count(), steps + 1);
  // Another parameter is a step of its own.
  auto* frames =
      w->panel(StageId::Interpolate)->findChild<QSpinBox*>("interpolate.interpolation.frames");
  ASSERT_TRUE(frames);
  const int frames0 = frames->value();
  frames->setValue(frames0 + 3);
  EXPECT_EQ(history->stack()->count(), steps + 2);

  QAction* undo = action(*w, "edit.undo");
  QAction* redo = action(*w, "edit.redo");
  // The standard keys (Xvfb has no window manager to make the window active
  // for a synthesized key press: the actions are triggered as the keys would).
  EXPECT_EQ(undo->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_Z));
  EXPECT_EQ(redo->shortcuts(), QList<QKeySequence>({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z),
                                                    QKeySequence(Qt::CTRL | Qt::Key_Y)}));
  // Undo: the frame count comes back, panel and controller.
  undo->trigger();
  EXPECT_EQ(frames->value(), frames0);
  EXPECT_EQ(c->parameter(StageId::Interpolate, "interpolation.frames").toInt(), frames0);
  undo->trigger();
  EXPECT_EQ(c->parameter(StageId::Optimise, "detail.omega").toDouble(), omega0);
  EXPECT_EQ(box->value(), omega0);
  // Undone, the stage is out of date as after an edit (its filter changed twice).
  EXPECT_EQ(c->status(StageId::Optimise).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Fit).state, NodeState::OutOfDate);
  // Redo, twice.
  redo->trigger();
  EXPECT_EQ(box->value(), 0.6);
  EXPECT_EQ(c->parameter(StageId::Optimise, "detail.omega").toDouble(), 0.6);
  redo->trigger();
  EXPECT_EQ(frames->value(), frames0 + 3);
  EXPECT_FALSE(redo->isEnabled());

  // Not while a run is going: undo is off and refused.
  ASSERT_TRUE(w->run());
  EXPECT_FALSE(undo->isEnabled());
  EXPECT_FALSE(history->undo());
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  EXPECT_TRUE(undo->isEnabled());
  EXPECT_EQ(int(c->results(0).frames.size()), frames0 + 3 + 2);
  // A cage edit and a parameter edit share the one history.
  const Eigen::MatrixX3d T1 = t1_of(*w);
  CageEditor* editor = w->cage_editor();
  editor->begin_drag(0);
  editor->drag_to(c->results(0).fitted_cage.row(0).transpose() + Eigen::Vector3d(0.01, 0, 0));
  editor->end_drag();
  box->setValue(0.3);
  EXPECT_TRUE(history->undo());  // omega
  EXPECT_EQ(box->value(), 0.6);
  EXPECT_EQ(c->cage_correction().size(), 1u);
  EXPECT_TRUE(history->undo());  // the cage vertex
  EXPECT_TRUE(c->cage_correction().empty());
  EXPECT_EQ(t1_of(*w), T1);
  // A cage parameter makes another cage: the edits are reset with it (one
  // step), and come back with its undo.
  ASSERT_TRUE(history->redo());  // the cage vertex again
  ASSERT_EQ(c->cage_correction().size(), 1u);
  auto* budget = w->panel(StageId::Cage)->findChild<QSpinBox*>("cage.cage.vertices");
  ASSERT_TRUE(budget);
  const int budget0 = budget->value();
  budget->setValue(budget0 + 10);
  EXPECT_TRUE(c->cage_correction().empty());
  EXPECT_EQ(t1_of(*w), T1);  // the preview shows the fit again
  EXPECT_TRUE(history->undo());
  EXPECT_EQ(budget->value(), budget0);
  EXPECT_EQ(c->cage_correction().size(), 1u);
  // Opening a project (every parameter at once) starts a new history.
  c->set_params(c->params());
  EXPECT_EQ(history->stack()->count(), 0);
}

TEST(GuiCageEdit, CancelKeepsTheStagesUpstreamOfTheStoppedOne) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  PipelineController* c = w->controller();
  // A long interpolation (many geodesic frames) to cancel in the middle.
  ASSERT_TRUE(c->set_parameter(StageId::Optimise, "detail.omega", 0.3));
  ASSERT_TRUE(c->set_parameter(StageId::Interpolate, "interpolation.method", "geodesic"));
  ASSERT_TRUE(c->set_parameter(StageId::Interpolate, "interpolation.frames", 40));
  std::array<int, kStageCount> runs{};
  for (int s = 0; s < kStageCount; ++s) runs[s] = c->status(stage_at(s)).executions;
  bool cancelled = false;
  auto connection = QObject::connect(c, &PipelineController::status_changed, [&](StageId s) {
    if (s == StageId::Interpolate && c->status(s).state == NodeState::Running && !cancelled) {
      cancelled = true;
      c->cancel();
    }
  });
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  QObject::disconnect(connection);
  ASSERT_TRUE(cancelled);
  // Optimise ran before the cancel and stays done; nothing above it is out
  // of date; the interpolation that was stopped is.
  EXPECT_GT(c->status(StageId::Optimise).executions, runs[int(StageId::Optimise)]);
  for (StageId s : {StageId::Inputs, StageId::Align, StageId::Cage, StageId::Coordinates,
                    StageId::Fit, StageId::Transfer, StageId::Refine, StageId::Optimise})
    EXPECT_TRUE(c->status(s).state == NodeState::UpToDate ||
                c->status(s).state == NodeState::Warning)
        << stage_name(s) << ": " << to_string(c->status(s).state);
  EXPECT_EQ(c->status(StageId::Interpolate).state, NodeState::OutOfDate);
  for (int s = 0; s < kStageCount; ++s) runs[s] = c->status(stage_at(s)).executions;
  // The next run does the interpolation only.
  ASSERT_TRUE(run(*w));
  for (StageId s : {StageId::Align, StageId::Cage, StageId::Coordinates, StageId::Fit,
                    StageId::Transfer, StageId::Refine, StageId::Optimise})
    EXPECT_EQ(c->status(s).executions, runs[int(s)]) << stage_name(s) << " ran again";
  EXPECT_GT(c->status(StageId::Interpolate).executions, runs[int(StageId::Interpolate)]);
  EXPECT_EQ(int(c->results(0).frames.size()), 40 + 2);
  EXPECT_FALSE(c->anything_out_of_date());

  // A cancel in the coordinates of a new cage keeps the alignment.
  ASSERT_TRUE(c->set_parameter(StageId::Cage, "cage.kind", "sphere162"));
  ASSERT_TRUE(c->set_parameter(StageId::Coordinates, "coordinates.kind", "hc"));
  cancelled = false;
  connection = QObject::connect(c, &PipelineController::status_changed, [&](StageId s) {
    if (s == StageId::Coordinates && c->status(s).state == NodeState::Running && !cancelled) {
      cancelled = true;
      c->cancel();
    }
  });
  for (int s = 0; s < kStageCount; ++s) runs[s] = c->status(stage_at(s)).executions;
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(c->wait_for_run(kRunTimeoutMs));
  QObject::disconnect(connection);
  ASSERT_TRUE(cancelled);
  EXPECT_NE(c->status(StageId::Align).state, NodeState::OutOfDate);
  EXPECT_NE(c->status(StageId::Cage).state, NodeState::OutOfDate);
  EXPECT_EQ(c->status(StageId::Coordinates).state, NodeState::OutOfDate);
  EXPECT_EQ(c->status(StageId::Transfer).state, NodeState::OutOfDate);
  ASSERT_TRUE(run(*w));
  EXPECT_EQ(c->status(StageId::Align).executions, runs[int(StageId::Align)]);
  EXPECT_EQ(c->status(StageId::Cage).executions, runs[int(StageId::Cage)] + 1);
  EXPECT_FALSE(c->anything_out_of_date());
}

// Horse -> camel (21887 target points): a drag event in the window, the
// preview (corrected cage, product, points written into the shown meshes)
// and the whole drag_to call with the T1 view's render, medians over 25
// events, printed (BENCHMARKS.md has the product's Google Benchmark); T1 is
// the product.
TEST(GuiCageEdit, DragEventsOnHorseToCamel) {
  CAGEX_REQUIRE_SHARED(dir, "sumner");
  auto w = make_window();
  ASSERT_TRUE(w->load_input(InputSlot::S0,
                            QString::fromStdString((dir / "horse/horse-reference.obj").string())));
  ASSERT_TRUE(
      w->load_input(InputSlot::S1, QString::fromStdString((dir / "horse/horse-01.obj").string())));
  ASSERT_TRUE(w->load_input(InputSlot::T0,
                            QString::fromStdString((dir / "camel/camel-reference.obj").string())));
  PipelineController* c = w->controller();
  // The transfer stages only: the preview does not depend on the others.
  ASSERT_TRUE(c->set_parameter(StageId::Refine, "refine.enabled", false));
  ASSERT_TRUE(c->set_parameter(StageId::Optimise, "detail.enabled", false));
  ASSERT_TRUE(c->set_parameter(StageId::Interpolate, "interpolation.frames", 0));
  ASSERT_TRUE(run(*w));
  ASSERT_TRUE(c->can_edit_cage());
  action(*w, "edit.cage")->setChecked(true);
  QApplication::processEvents();
  const BranchResults& r = c->results(0);
  ASSERT_EQ(r.t1->GetNumberOfPoints(), 21887);
  const int v = most_influential_vertex(r);
  const Eigen::MatrixX3d fitted = r.fitted_cage;
  const double diag = bbox_diagonal(t1_of(*w));
  CageEditor* editor = w->cage_editor();
  std::vector<double> preview, event;
  editor->begin_drag(v);
  for (int k = 1; k <= 25; ++k) {
    QElapsedTimer timer;
    timer.start();
    editor->drag_to(fitted.row(v).transpose() + Eigen::Vector3d(0.002 * k * diag, 0, 0));
    event.push_back(timer.nsecsElapsed() * 1e-6);
    preview.push_back(1e3 * c->last_preview_seconds());
  }
  editor->end_drag();
  Eigen::MatrixX3d V = fitted;
  V.row(v) += Eigen::RowVector3d(0.05 * diag, 0, 0);
  // The defaults: the product, blended with the run's local cages.
  ASSERT_TRUE(r.local_cages);
  const Eigen::MatrixX3d expected =
      cagex::blend_local_cages(*r.local_cages, cagex::transfer(*r.target_coordinates, *r.rest_cage, V));
  EXPECT_LT((t1_of(*w) - expected).cwiseAbs().maxCoeff(), 1e-9 * diag);
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
  };
  std::printf(
      "horse -> camel, %d cage vertices: preview %.2f ms, drag event with the T1 view's render "
      "%.2f ms (medians of 25)\n",
      int(fitted.rows()), median(preview), median(event));
}

TEST(GuiCageEdit, HandlesAtTheDefaultSizeShowAndLeaveTheModelVisible) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  EXPECT_EQ(w->size(), QSize(1240, 820));
  ASSERT_TRUE(run_example(*w));
  RenderView* view = w->views()->view(ViewArea::Transfer);
  const QImage without = view->capture();
  action(*w, "edit.cage")->setChecked(true);
  QApplication::processEvents();
  const QImage with = view->capture();  // vtkWindowToImageFilter
  ASSERT_EQ(with.size(), without.size());
  EXPECT_TRUE(with.save("gui_cage_edit_handles.png"));
  // Handle pixels (the handles' cyan), and how much of the picture changed.
  long handle_pixels = 0, changed = 0;
  for (int y = 0; y < with.height(); ++y)
    for (int x = 0; x < with.width(); ++x) {
      const QColor a = with.pixelColor(x, y), b = without.pixelColor(x, y);
      if (a.blue() > 180 && a.green() > 150 && a.red() < 140) ++handle_pixels;
      changed += std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
                     std::abs(a.blue() - b.blue()) >
                 40;
    }
  const double area = double(with.width()) * with.height();
  const int n = w->cage_editor()->handle_count();
  EXPECT_GT(handle_pixels, 10 * n / 2) << "the handles show";
  EXPECT_LT(double(changed) / area, 0.06) << "the handles hide little of the view";
  std::printf("T1 view %d x %d: %d handles, %ld handle pixels, %.2f %% of the view changed\n",
              with.width(), with.height(), n, handle_pixels, 100.0 * double(changed) / area);
}

