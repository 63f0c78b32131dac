// Editing the deformed cage in the T1 view: one VTK handle widget
// (vtkHandleWidget with a fixed-size sphere) per cage vertex; dragging one
// moves that vertex in the view plane and T1 follows live (the controller's
// preview_cage: T = A_t V + B_t N(V), one matrix product per drag event).
// The drag's end is one undoable step (EditHistory) that sets the cage
// correction, the correction on top of the fit that the project file keeps
// and `cagex run` applies; the stages after the transfer then re-run (the
// window's auto-run, or Apply). Widgets only: the numbers are the
// controller's.
#pragma once

#include <vtkCommand.h>
#include <vtkHandleWidget.h>
#include <vtkSmartPointer.h>

#include <Eigen/Core>
#include <QObject>
#include <QString>
#include <optional>
#include <utility>
#include <vector>

#include "cagex/ui/pipeline_controller.h"

namespace cagex::ui {

class EditHistory;
class RenderView;

class CageEditor : public QObject {
  Q_OBJECT
 public:
  CageEditor(PipelineController* controller, EditHistory* history, RenderView* view,
             QObject* parent = nullptr);
  ~CageEditor() override;

  // Handles shown and draggable (Edit > Edit cage vertices), where a run has
  // left a cage. A drag during a run (the background re-run after the last
  // edit) cancels the run; its edit is applied when the run has ended.
  void set_enabled(bool on);
  bool enabled() const { return enabled_; }
  int handle_count() const { return int(handles_.size()); }
  vtkHandleWidget* handle(int vertex) const { return handles_.at(std::size_t(vertex)); }

  // What a handle's drag calls (public for tests and scripts): the start on
  // a vertex, each move (its new position, world coordinates), the end (one
  // undo step when the vertex moved; while a run is ending, once it has).
  void begin_drag(int vertex);
  void drag_to(const Eigen::Vector3d& position);
  void end_drag();
  int dragged_vertex() const { return dragged_; }

  // Back to the fit (one undo step). False when there is nothing to reset.
  bool reset();
  // The edited deformed cage (the rest cage's triangles) to a mesh file
  // (write_mesh: OBJ, OFF, PLY, STL, ...); usable as a cage file.
  bool save_edited_cage(const QString& path, QString* error = nullptr);

 signals:
  void edit_finished();  // a drag's end or a reset changed the correction

 private:
  void rebuild();
  void place_handles();
  void apply_pending();

  PipelineController* controller_;
  EditHistory* history_;
  RenderView* view_;
  std::vector<vtkSmartPointer<vtkHandleWidget>> handles_;
  std::vector<vtkSmartPointer<vtkCommand>> observers_;
  bool enabled_ = false;
  int dragged_ = -1;
  CageCorrection drag_start_, drag_now_;
  // A drag that ended while a run was going (it is cancelled): its
  // correction and step name, set when the run has ended.
  std::optional<std::pair<CageCorrection, QString>> pending_;
  bool rebuild_after_drag_ = false;  // a run ended during the drag
};

}  // namespace cagex::ui
