// The render views and their layout: sources (S0 with the rest cage, S1 with
// the deformed cage), target T0 with the cage, T1 with the deformed cage, the
// result T_op / animation frame, and in comparison mode the second branch's
// result. Shows what PipelineController hands over; computes no geometry.
#pragma once

#include <QImage>
#include <QWidget>

#include <array>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <vtkSmartPointer.h>

#include "cagex/ui/colour_maps.h"
#include "cagex/ui/pipeline_controller.h"

class QGridLayout;
class QThread;
class vtkCamera;
class vtkLookupTable;
class vtkPolyData;

namespace cagex::ui {

class RenderView;

enum class ViewLayout { Single, Grid, SideBySide };
const char* view_layout_key(ViewLayout layout);  // "single", "grid", "side-by-side"
ViewLayout view_layout_from_key(const QString& key);

class ViewArea : public QWidget {
  Q_OBJECT
 public:
  enum View { Sources = 0, Target = 1, Transfer = 2, Result = 3, Comparison = 4 };
  static constexpr int kViewCount = 5;

  explicit ViewArea(const PipelineController* controller, QWidget* parent = nullptr);
  ~ViewArea() override;  // waits for a colouring that is being computed

  RenderView* view(int index) const { return views_[index]; }
  // The active view: marked by a frame, always one shown in the layout.
  RenderView* active_view() const { return views_[active_index()]; }
  int active_index() const;
  bool is_visible_in_layout(int index) const;

  void set_layout_mode(ViewLayout layout);
  ViewLayout layout_mode() const { return layout_; }
  void set_active_view(int index);           // shown in the single layout
  void show_stage(StageId stage);            // the view that shows a stage's output
  void set_comparison(bool on);              // side by side: result A | result B
  void set_linked_cameras(bool on);
  bool linked_cameras() const { return linked_; }
  void set_show_cage(bool on);
  void set_wireframe(bool on);
  void set_edges(bool on);
  void set_scalar_bar(bool on);
  bool show_cage() const { return show_cage_; }
  bool wireframe() const { return wireframe_; }
  bool edges() const { return edges_; }
  bool scalar_bar() const { return scalar_bar_; }

  void set_colour_map(ColourMap map);
  ColourMap colour_map() const { return map_; }
  void set_range_preset(RangePreset preset, std::array<double, 2> fixed = {{0, 1}});
  RangePreset range_preset() const { return preset_; }
  std::array<double, 2> colour_range() const { return range_; }
  // Locked: the range stays as it is across animation frames, branches and
  // re-runs (a new colour map gets its range once, then keeps it).
  void set_range_locked(bool on);
  bool range_locked() const { return locked_; }
  QString colour_map_problem() const { return map_problem_; }
  // The shown colour map's values on the result view of branch 0 (A) and 1
  // (B, in comparison mode); empty when not coloured.
  const std::vector<double>& shown_values(int branch) const { return shown_values_[branch]; }

  // Animation frame of the result views (clamped); -1: the final T_op.
  void set_frame(int frame);
  int frame() const { return frame_; }
  int frame_count() const;

  // Each view frames everything it shows; the linked views share one camera
  // that frames everything any of them shows, in the narrowest of them.
  void reset_cameras();
  void render_all();
  // Re-reads the controller's inputs and results (now, or once when the
  // event loop comes back: several changes in a row render once).
  void refresh();
  void request_refresh();

  // The active view, or all views of the layout composed as on screen.
  QImage capture(bool whole_area, int magnification, bool transparent);

  // Colour maps of meshes of kSyncVertices vertices or more are computed on a
  // worker thread (the views show the plain mesh meanwhile and are coloured
  // when it ends), so that the window never stalls on a large model; smaller
  // ones (a few ms) at once. Every colouring is kept (keyed by mesh) until
  // its mesh goes, so frames, presets and layouts do not compute it again.
  static constexpr int kSyncVertices = 10000;
  bool colours_pending() const { return colour_worker_ != nullptr; }
  // For tests and scripts: processes events until no colouring is pending
  // (true) or msec pass (false).
  bool wait_for_colours(int msec);

 signals:
  // The range the colour maps are drawn with, after each refresh that colours.
  void colour_range_changed(double minimum, double maximum);
  // After each refresh: shown_values() and colour_range() are current.
  void colour_values_changed();

 private:
  void relayout();
  void mark_active();
  void update_colours();
  void follow_camera(int from);

  // A colouring: of which map, on which mesh, against which rest and reference.
  struct ColourRequest {
    ColourMap map = ColourMap::None;
    vtkSmartPointer<vtkPolyData> mesh, rest, reference;
  };
  // With the mesh's MTime: the cage editing moves T1's points in place.
  using ColourKey = std::tuple<int, const vtkPolyData*, unsigned long, const vtkPolyData*, const vtkPolyData*>;
  static ColourKey key_of(const ColourRequest& r);
  // The cached colouring, computed now when small; null when it is being (or
  // about to be) computed on the worker.
  const Colouring* colouring(const ColourRequest& request, std::vector<ColourRequest>& missing);
  const Colouring* remember(const ColourRequest& request, Colouring c);
  const Colouring* remember(const ColourKey& key, const ColourRequest& request, Colouring c);
  void start_colour_worker(std::vector<ColourRequest> requests);
  void on_colours_done();
  struct CachedColouring {
    ColourRequest request;  // keeps its meshes alive: a key's pointers are not reused
    Colouring colouring;
  };
  std::map<ColourKey, CachedColouring> colour_cache_;
  std::deque<ColourKey> colour_order_;  // oldest first, for the bound
  QThread* colour_worker_ = nullptr;
  struct ColourResult {
    ColourKey key;  // at the request (a mesh moved meanwhile keeps its old key)
    ColourRequest request;
    Colouring colouring;
  };
  std::shared_ptr<std::vector<ColourResult>> colour_job_;
  // The lookup table of the last refresh, kept while its range and colours stay.
  struct LutKey {
    bool diverging = false;
    std::array<double, 2> range{{0, 0}};
    std::string colormap;
    bool operator==(const LutKey& o) const {
      return diverging == o.diverging && range == o.range && colormap == o.colormap;
    }
  };
  vtkSmartPointer<vtkLookupTable> lut_;
  LutKey lut_key_;

  const PipelineController* controller_;
  std::array<RenderView*, kViewCount> views_{};
  QGridLayout* grid_ = nullptr;
  ViewLayout layout_ = ViewLayout::Grid;
  int active_ = Result;
  bool comparison_ = false, linked_ = true;
  bool show_cage_ = true, wireframe_ = false, edges_ = false, scalar_bar_ = true;
  ColourMap map_ = ColourMap::None;
  RangePreset preset_ = RangePreset::Auto;
  std::array<double, 2> fixed_{{0, 1}}, range_{{0, 1}};
  bool locked_ = false;
  ColourMap locked_map_ = ColourMap::None;  // the map range_ was locked for
  bool locked_valid_ = false;
  QString map_problem_;
  std::array<std::vector<double>, 2> shown_values_;
  int frame_ = -1;
  vtkSmartPointer<vtkCamera> shared_camera_;
  bool follow_pending_ = false;
  bool refresh_pending_ = false;
  const void* fitted_target_ = nullptr;  // the meshes the cameras were last fitted to
  const void* fitted_sources_ = nullptr;
  const void* fitted_results_for_ = nullptr;  // the target whose results the cameras were fitted to
};

}  // namespace cagex::ui
