#include "cagex/ui/cage_editor.h"

#include <vtkCommand.h>
#include <vtkFixedSizeHandleRepresentation3D.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkHandleWidget.h>
#include <vtkPolyData.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>

#include <algorithm>
#include <exception>

#include "cagex/mesh/mesh_io.h"
#include "cagex/ui/edit_history.h"
#include "cagex/ui/render_view.h"

namespace cagex::ui {

namespace {

// A handle's drag, passed on to the editor (the same calls a test makes).
class HandleObserver : public vtkCommand {
 public:
  static HandleObserver* New() { return new HandleObserver; }
  CageEditor* editor = nullptr;
  int vertex = 0;
  void Execute(vtkObject* caller, unsigned long event, void*) override {
    auto* widget = static_cast<vtkHandleWidget*>(caller);
    if (event == vtkCommand::StartInteractionEvent) {
      editor->begin_drag(vertex);
    } else if (event == vtkCommand::InteractionEvent) {
      double p[3];
      widget->GetHandleRepresentation()->GetWorldPosition(p);
      editor->drag_to(Eigen::Vector3d(p[0], p[1], p[2]));
    } else if (event == vtkCommand::EndInteractionEvent) {
      editor->end_drag();
    }
  }
};

// The correction with vertex's offset set (kept in vertex order).
CageCorrection with_offset(CageCorrection c, int vertex, const Eigen::Vector3d& offset) {
  auto it = std::find_if(c.begin(), c.end(),
                         [&](const CageVertexOffset& e) { return e.vertex >= vertex; });
  if (it != c.end() && it->vertex == vertex)
    it->offset = offset;
  else
    c.insert(it, CageVertexOffset{vertex, offset});
  return c;
}

}  // namespace

CageEditor::CageEditor(PipelineController* controller, EditHistory* history, RenderView* view,
                       QObject* parent)
    : QObject(parent), controller_(controller), history_(history), view_(view) {
  // The handles stay during a run (the shown results are the last run's
  // until it ends); a drag then cancels it (begin_drag). When it ends they
  // are made again on its results, after a drag that is going on, and an
  // edit made meanwhile is applied.
  connect(controller_, &PipelineController::run_finished, this, [this] {
    if (dragged_ >= 0) {
      rebuild_after_drag_ = true;
      return;
    }
    apply_pending();
    rebuild();
  });
  connect(controller_, &PipelineController::preview_changed, this, [this] { place_handles(); });
}

CageEditor::~CageEditor() {
  for (auto& h : handles_) h->EnabledOff();
}

void CageEditor::set_enabled(bool on) {
  enabled_ = on;
  rebuild();
}

void CageEditor::rebuild() {
  const bool had_handles = !handles_.empty();
  for (auto& h : handles_) h->EnabledOff();
  handles_.clear();
  observers_.clear();
  dragged_ = -1;
  rebuild_after_drag_ = false;
  vtkRenderWindowInteractor* interactor = view_->render_window()->GetInteractor();
  if (!enabled_ || !controller_->can_edit_cage() || !interactor) {
    // Drawn again only when handles went or the view shows something new
    // (after a run the views' refresh has drawn it: a second draw of the
    // elephant's T1 view cost the GUI thread 50-100 ms more).
    if (had_handles) view_->render();
    else view_->render_if_changed();
    return;
  }
  const Eigen::MatrixX3d V = controller_->edited_cage();
  for (int v = 0; v < int(V.rows()); ++v) {
    // A small sphere of fixed screen size: visible on the model, hiding
    // little of it (the cage's own wireframe shows where its edges go).
    vtkNew<vtkFixedSizeHandleRepresentation3D> rep;
    rep->SetHandleSizeInPixels(9);
    rep->SetHandleSizeToleranceInPixels(4);
    rep->GetProperty()->SetColor(0.25, 0.85, 1.0);
    rep->GetProperty()->SetAmbient(0.4);
    rep->GetSelectedProperty()->SetColor(1.0, 1.0, 0.3);
    double p[3] = {V(v, 0), V(v, 1), V(v, 2)};
    rep->SetWorldPosition(p);
    auto widget = vtkSmartPointer<vtkHandleWidget>::New();
    widget->SetInteractor(interactor);
    widget->SetCurrentRenderer(view_->renderer());
    widget->SetRepresentation(rep);
    widget->AllowHandleResizeOff();
    vtkNew<HandleObserver> obs;
    obs->editor = this;
    obs->vertex = v;
    for (unsigned long e : {vtkCommand::StartInteractionEvent, vtkCommand::InteractionEvent,
                            vtkCommand::EndInteractionEvent})
      widget->AddObserver(e, obs);
    widget->EnabledOn();
    handles_.push_back(widget);
    observers_.emplace_back(obs.GetPointer());
  }
  view_->render();
}

void CageEditor::place_handles() {
  if (handles_.empty() || dragged_ >= 0) return;
  const Eigen::MatrixX3d V = controller_->edited_cage();
  if (V.rows() != int(handles_.size())) return rebuild();
  for (int v = 0; v < int(V.rows()); ++v) {
    double p[3] = {V(v, 0), V(v, 1), V(v, 2)};
    handles_[std::size_t(v)]->GetHandleRepresentation()->SetWorldPosition(p);
  }
}

void CageEditor::begin_drag(int vertex) {
  if (!controller_->can_edit_cage()) return;
  if (vertex < 0 || vertex >= controller_->results(0).fitted_cage.rows()) return;
  // A run going (the re-run after the last drag): it would show a cage that
  // is no longer the user's. The stages before the transfer stay done.
  if (controller_->is_running()) controller_->cancel();
  dragged_ = vertex;
  drag_start_ = drag_now_ = pending_ ? pending_->first : controller_->cage_correction();
}

void CageEditor::drag_to(const Eigen::Vector3d& position) {
  if (dragged_ < 0) return;
  const Eigen::MatrixX3d& fitted = controller_->results(0).fitted_cage;
  const Eigen::Vector3d offset = position - fitted.row(dragged_).transpose();
  drag_now_ = with_offset(drag_start_, dragged_, offset);
  controller_->preview_cage(drag_now_);  // the views draw it again (preview_changed)
}

void CageEditor::end_drag() {
  if (dragged_ < 0) return;
  const int vertex = dragged_;
  dragged_ = -1;
  if (!(drag_now_ == drag_start_)) {
    const QString text = QString("Move cage vertex %1").arg(vertex);
    if (controller_->is_running())
      pending_ = std::make_pair(drag_now_, text);  // applied when the run ends
    else if (history_->set_cage_correction(drag_now_, text))
      emit edit_finished();
    else
      controller_->preview_cage(
          controller_->cage_correction());  // refused: back to the kept correction
  }
  if (rebuild_after_drag_ && !controller_->is_running()) {
    apply_pending();
    rebuild();
  }
}

void CageEditor::apply_pending() {
  if (!pending_) return;
  const auto [correction, text] = *pending_;
  pending_.reset();
  if (history_->set_cage_correction(correction, text)) emit edit_finished();
}

bool CageEditor::reset() {
  if (controller_->is_running() || controller_->cage_correction().empty()) return false;
  if (!history_->set_cage_correction({}, "Reset cage edits")) return false;
  emit edit_finished();
  return true;
}

bool CageEditor::save_edited_cage(const QString& path, QString* error) {
  const BranchResults& r = controller_->results(0);
  if (!r.rest_cage || !r.deformed_cage) {
    if (error) *error = "no cage yet: run the pipeline first";
    return false;
  }
  try {
    write_mesh(path.toStdString(),
               SurfaceMesh::from_triangles(controller_->edited_cage(), r.rest_cage->F));
  } catch (const std::exception& e) {
    if (error) *error = QString::fromLocal8Bit(e.what());
    return false;
  }
  return true;
}

}  // namespace cagex::ui
