#include "cagex/ui/view_area.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QGridLayout>
#include <QPainter>
#include <QThread>
#include <QTimer>

#include <algorithm>
#include <cmath>

#include <vtkCamera.h>
#include <vtkLookupTable.h>
#include <vtkPolyData.h>
#include <vtkRenderer.h>

#include "cagex/ui/render_view.h"

namespace cagex::ui {

const char* view_layout_key(ViewLayout layout) {
  static const char* keys[] = {"single", "grid", "side-by-side"};
  return keys[int(layout)];
}
ViewLayout view_layout_from_key(const QString& key) {
  for (int i = 0; i < 3; ++i)
    if (key == view_layout_key(ViewLayout(i))) return ViewLayout(i);
  return ViewLayout::Grid;
}

ViewArea::ViewArea(const PipelineController* controller, QWidget* parent)
    : QWidget(parent), controller_(controller) {
  const char* titles[] = {"S0 + cage | S1 + deformed cage", "Target T0 + cage",
                          "Transfer T1 + deformed cage", "Result T_op", "Comparison"};
  grid_ = new QGridLayout(this);
  grid_->setContentsMargins(0, 0, 0, 0);
  grid_->setSpacing(2);
  shared_camera_ = vtkSmartPointer<vtkCamera>::New();
  for (int i = 0; i < kViewCount; ++i) {
    views_[i] = new RenderView(titles[i], this);
    connect(views_[i], &RenderView::camera_moved, this, [this, i] { follow_camera(i); });
    connect(views_[i], &RenderView::activated, this, [this, i] {
      if (i != active_) set_active_view(i);
    });
  }
  set_linked_cameras(true);
  relayout();
  // Cage editing moves T1 and the deformed cage in place: the T1 view draws
  // them at every drag event, the other views (the sources' deformed cage)
  // and a colour map follow when the drag pauses (each render of a large
  // model costs tens of ms without a GPU: all views at every event made a
  // drag on the camel 4 x slower).
  auto* after_pause = new QTimer(this);
  after_pause->setSingleShot(true);
  after_pause->setInterval(120);
  connect(after_pause, &QTimer::timeout, this, [this] {
    if (map_ != ColourMap::None) refresh();
    else render_all();
  });
  connect(controller_, &PipelineController::preview_changed, this, [this, after_pause] {
    if (views_[Transfer]->isVisible()) views_[Transfer]->render();
    after_pause->start();
  });
}

ViewArea::~ViewArea() {
  if (colour_worker_) {
    colour_worker_->wait();
    delete colour_worker_;
  }
}

bool ViewArea::is_visible_in_layout(int index) const {
  switch (layout_) {
    case ViewLayout::Single: return index == active_;
    case ViewLayout::Grid: return comparison_ ? index >= Target : index <= Result;
    case ViewLayout::SideBySide:
      return comparison_ ? (index == Result || index == Comparison) : (index == Target || index == Result);
  }
  return false;
}

void ViewArea::relayout() {
  // A view that stays is not hidden and shown again (each show of a VTK
  // widget is a new draw at the new size).
  for (int i = 0; i < kViewCount; ++i) {
    grid_->removeWidget(views_[i]);
    if (!is_visible_in_layout(i)) views_[i]->hide();
  }
  int slot = 0;
  for (int i = 0; i < kViewCount; ++i) {
    if (!is_visible_in_layout(i)) continue;
    const int row = layout_ == ViewLayout::Grid ? slot / 2 : 0;
    const int col = layout_ == ViewLayout::Grid ? slot % 2 : slot;
    grid_->addWidget(views_[i], row, col);
    views_[i]->show();
    ++slot;
  }
  mark_active();
}

void ViewArea::set_layout_mode(ViewLayout layout) {
  if (layout == layout_) return;
  layout_ = layout;
  relayout();
  // Qt draws the views it shows or resizes (QVTKOpenGLNativeWidget renders
  // in its paintGL, the texts fitted at the start of every render): drawing
  // them here too drew each twice, the first time at the old size.
}

void ViewArea::set_active_view(int index) {
  active_ = std::clamp(index, 0, kViewCount - 1);
  if (layout_ == ViewLayout::Single) relayout();
  mark_active();
  // The views whose mark changed (or that the layout shows anew).
  for (RenderView* v : views_)
    if (v->isVisible()) v->render_if_changed();
}

int ViewArea::active_index() const {
  // The active view is always one on screen: a layout that hides it makes
  // the first shown view active (the screenshot of the active view saved a
  // hidden view).
  if (is_visible_in_layout(active_)) return active_;
  for (int i = kViewCount - 1; i >= 0; --i)
    if (i != Sources && is_visible_in_layout(i)) return i;
  return active_;
}

void ViewArea::mark_active() {
  const int shown = active_index();
  for (int i = 0; i < kViewCount; ++i) views_[i]->set_active(i == shown && layout_ != ViewLayout::Single);
}

void ViewArea::show_stage(StageId stage) {
  static const int view_of[] = {Sources, Sources, Target, Target, Sources, Transfer, Result, Result};
  set_active_view(view_of[int(stage)]);
}

void ViewArea::set_comparison(bool on) {
  comparison_ = on;
  if (on && layout_ == ViewLayout::Single) layout_ = ViewLayout::SideBySide;
  if (on) linked_ = true, set_linked_cameras(true);
  relayout();
  refresh();
}

void ViewArea::set_linked_cameras(bool on) {
  linked_ = on;
  // The sources view shows S0 and S1 side by side: it keeps its own camera.
  for (int i = Target; i < kViewCount; ++i) {
    RenderView* v = views_[i];
    if (on) {
      v->set_camera(shared_camera_);
    } else {
      vtkNew<vtkCamera> own;
      own->DeepCopy(shared_camera_);
      v->set_camera(own);
    }
  }
  render_all();
}

void ViewArea::follow_camera(int from) {
  if (!linked_ || follow_pending_) return;
  follow_pending_ = true;
  QTimer::singleShot(0, this, [this, from] {
    follow_pending_ = false;
    for (int i = 0; i < kViewCount; ++i)
      if (i != from && views_[i]->isVisible()) views_[i]->render();
  });
}

void ViewArea::set_show_cage(bool on) {
  show_cage_ = on;
  for (RenderView* v : views_) v->set_show_cage(on);
  render_all();
}
void ViewArea::set_wireframe(bool on) {
  wireframe_ = on;
  for (RenderView* v : views_) v->set_wireframe(on);
  render_all();
}
void ViewArea::set_edges(bool on) {
  edges_ = on;
  for (RenderView* v : views_) v->set_edges(on);
  render_all();
}
void ViewArea::set_scalar_bar(bool on) {
  scalar_bar_ = on;
  for (RenderView* v : views_) v->set_scalar_bar(on);
  render_all();
}

void ViewArea::set_colour_map(ColourMap map) {
  map_ = map;
  refresh();
}

void ViewArea::set_range_preset(RangePreset preset, std::array<double, 2> fixed) {
  preset_ = preset;
  fixed_ = fixed;
  locked_valid_ = false;  // a new preset is a new range, locked again at once
  refresh();
}

void ViewArea::set_range_locked(bool on) {
  locked_ = on;
  locked_valid_ = false;
  refresh();
}

int ViewArea::frame_count() const { return int(controller_->results(0).frames.size()); }

void ViewArea::set_frame(int frame) {
  const int n = frame_count();
  frame_ = n == 0 ? -1 : std::clamp(frame, -1, n - 1);
  refresh();
}

void ViewArea::reset_cameras() {
  views_[Sources]->reset_camera();
  if (!linked_) {
    for (RenderView* v : views_) v->reset_camera();
    render_all();
    return;
  }
  // One camera for the linked views: it frames everything any of them shows
  // (T1's deformed cage can reach beyond T0's), fitted in the narrowest view
  // (the side-by-side layout's tall halves cropped the model otherwise).
  double bounds[6] = {1, -1, 1, -1, 1, -1};
  RenderView* narrowest = nullptr;
  double narrowest_aspect = 0;
  for (int i = Target; i < kViewCount; ++i) {
    RenderView* v = views_[i];
    if (!is_visible_in_layout(i)) continue;
    double b[6];
    v->renderer()->ComputeVisiblePropBounds(b);
    if (b[0] > b[1]) continue;  // nothing shown
    for (int k = 0; k < 3; ++k) {
      if (bounds[2 * k] > bounds[2 * k + 1]) bounds[2 * k] = b[2 * k], bounds[2 * k + 1] = b[2 * k + 1];
      bounds[2 * k] = std::min(bounds[2 * k], b[2 * k]);
      bounds[2 * k + 1] = std::max(bounds[2 * k + 1], b[2 * k + 1]);
    }
    const double aspect = double(std::max(1, v->width())) / std::max(1, v->height());
    if (!narrowest || aspect < narrowest_aspect) narrowest = v, narrowest_aspect = aspect;
  }
  if (narrowest) {
    narrowest->renderer()->ResetCamera(bounds);
    narrowest->renderer()->ResetCameraClippingRange();
  } else {
    views_[Target]->reset_camera();
  }
  render_all();
}

void ViewArea::render_all() {
  for (RenderView* v : views_)
    if (v->isVisible()) v->render();
}

namespace {
vtkPolyData* frame_or_final(const BranchResults& r, int frame) {
  if (frame >= 0 && frame < int(r.frames.size()) && r.frames[frame]) return r.frames[frame];
  return r.t_op;
}
double width_of(vtkPolyData* mesh) {
  if (!mesh) return 0;
  double b[6];
  mesh->GetBounds(b);
  return b[1] - b[0];
}
}  // namespace

ViewArea::ColourKey ViewArea::key_of(const ColourRequest& r) {
  return {int(r.map), r.mesh.GetPointer(), r.mesh ? static_cast<unsigned long>(r.mesh->GetMTime()) : 0ul,
          r.rest.GetPointer(), r.reference.GetPointer()};
}

const Colouring* ViewArea::colouring(const ColourRequest& request, std::vector<ColourRequest>& missing) {
  const ColourKey key = key_of(request);
  auto it = colour_cache_.find(key);
  if (it != colour_cache_.end()) return &it->second.colouring;
  if (!request.mesh) return nullptr;
  if (request.mesh->GetNumberOfPoints() >= kSyncVertices) {
    for (const ColourRequest& m : missing)
      if (key_of(m) == key) return nullptr;
    missing.push_back(request);
    return nullptr;
  }
  return remember(request, colour_mesh(request.map, request.mesh, request.rest, request.reference));
}

const Colouring* ViewArea::remember(const ColourRequest& request, Colouring c) {
  return remember(key_of(request), request, std::move(c));
}

const Colouring* ViewArea::remember(const ColourKey& key, const ColourRequest& request, Colouring c) {
  auto it = colour_cache_.find(key);
  if (it != colour_cache_.end()) return &it->second.colouring;
  // At most this many colourings are kept (the oldest go first).
  constexpr std::size_t kCacheSize = 32;
  while (colour_order_.size() >= kCacheSize) {
    colour_cache_.erase(colour_order_.front());
    colour_order_.pop_front();
  }
  colour_order_.push_back(key);
  return &(colour_cache_[key] = CachedColouring{request, std::move(c)}).colouring;
}

void ViewArea::start_colour_worker(std::vector<ColourRequest> requests) {
  if (colour_worker_ || requests.empty()) return;  // the end of the running job refreshes again
  // The worker colours its own copies, one per distinct mesh. The meshes
  // that nothing changes after the hand-over (inputs, frames, T_op) are
  // copied by the worker (four copies of the elephant cost the GUI thread
  // tens of ms); T1 and the deformed cage, which the cage editing moves in
  // place, are copied here. Their bounds are computed first, so that the
  // GUI thread's renders only read the cached values meanwhile.
  const BranchResults& a = controller_->results(0);
  struct Source {
    vtkSmartPointer<vtkPolyData> mesh;  // copy on the worker
    vtkSmartPointer<vtkPolyData> copy;  // made here
  };
  std::map<const vtkPolyData*, std::shared_ptr<Source>> sources;
  auto source = [&](const vtkSmartPointer<vtkPolyData>& m) -> std::shared_ptr<Source> {
    if (!m) return nullptr;
    auto& s = sources[m.GetPointer()];
    if (!s) {
      s = std::make_shared<Source>();
      if (m == a.t1 || m == a.deformed_cage) {
        s->copy = vtkSmartPointer<vtkPolyData>::New();
        s->copy->DeepCopy(m);
      } else {
        double bounds[6];
        m->GetBounds(bounds);
        s->mesh = m;
      }
    }
    return s;
  };
  struct Task {
    ColourMap map;
    std::shared_ptr<Source> mesh, rest, reference;
  };
  auto job = std::make_shared<std::vector<ColourResult>>();
  std::vector<Task> tasks;
  for (const ColourRequest& r : requests) {
    job->push_back({key_of(r), r, Colouring{}});
    tasks.push_back({r.map, source(r.mesh), source(r.rest), source(r.reference)});
  }
  colour_job_ = job;
  colour_worker_ = QThread::create([job, tasks] {
    auto copy_of = [](const std::shared_ptr<Source>& s) -> vtkPolyData* {
      if (!s) return nullptr;
      if (!s->copy) {
        s->copy = vtkSmartPointer<vtkPolyData>::New();
        s->copy->DeepCopy(s->mesh);
      }
      return s->copy;
    };
    for (std::size_t i = 0; i < tasks.size(); ++i)
      (*job)[i].colouring = colour_mesh(tasks[i].map, copy_of(tasks[i].mesh), copy_of(tasks[i].rest),
                                        copy_of(tasks[i].reference));
  });
  connect(colour_worker_, &QThread::finished, this, &ViewArea::on_colours_done, Qt::QueuedConnection);
  colour_worker_->start();
}

void ViewArea::on_colours_done() {
  colour_worker_->wait();
  delete colour_worker_;
  colour_worker_ = nullptr;
  // Under the key the mesh had when it was asked for (T1 may have moved since).
  for (auto& r : *colour_job_) remember(r.key, r.request, std::move(r.colouring));
  colour_job_.reset();
  refresh();  // shows them, and starts the next job for anything still missing
}

bool ViewArea::wait_for_colours(int msec) {
  QElapsedTimer timer;
  timer.start();
  while (colour_worker_ && timer.elapsed() < msec)
    QCoreApplication::processEvents(QEventLoop::AllEvents, 10);
  return colour_worker_ == nullptr;
}

void ViewArea::request_refresh() {
  if (refresh_pending_) return;
  refresh_pending_ = true;
  QTimer::singleShot(0, this, [this] {
    if (refresh_pending_) refresh();
  });
}

void ViewArea::refresh() {
  refresh_pending_ = false;
  const PipelineController& c = *controller_;
  const BranchResults& a = c.results(0);
  const BranchResults& b = c.results(1);
  vtkPolyData* s0 = a.aligned_s0 ? a.aligned_s0.GetPointer() : c.input_mesh(InputSlot::S0);
  vtkPolyData* s1 = a.aligned_s1 ? a.aligned_s1.GetPointer() : c.input_mesh(InputSlot::S1);
  vtkPolyData* t0 = c.input_mesh(InputSlot::T0);
  vtkPolyData* reference = c.input_mesh(InputSlot::Reference);

  // The colour map goes on the target side; one range over every view shown.
  std::array<Colouring, kViewCount> colourings;
  std::array<vtkPolyData*, kViewCount> shown{{nullptr, t0, a.t1, frame_or_final(a, frame_),
                                              comparison_ ? frame_or_final(b, frame_) : nullptr}};
  map_problem_.clear();
  std::vector<const Colouring*> used;
  std::vector<ColourRequest> missing;
  // The reference is the final pose's answer: an animation frame between
  // T0 and T_op is not compared with it as if it were its own.
  const bool in_between = frame_ >= 0 && frame_ < frame_count() - 1;
  for (int i = Target; i < kViewCount; ++i) {
    if (!shown[i]) continue;
    if (map_ == ColourMap::None) continue;
    // T0 is the rest mesh: distortion and error maps are about the results.
    const bool rest_only = i == Target && map_ != ColourMap::MeanCurvature &&
                           map_ != ColourMap::GaussianCurvature;
    if (rest_only) continue;
    if (map_ == ColourMap::ErrorToReference && in_between && (i == Result || i == Comparison)) {
      map_problem_ = QString("the reference is the final pose's answer: the error is shown on T_op and the "
                             "last frame, not on frame %1 of %2").arg(frame_ + 1).arg(frame_count());
      continue;
    }
    const Colouring* cached = colouring({map_, shown[i], t0, reference}, missing);
    if (!cached) continue;  // on the worker: the plain mesh until it ends
    colourings[i] = *cached;
    if (!colourings[i].unavailable.isEmpty()) {
      map_problem_ = colourings[i].unavailable;
      colourings[i] = Colouring{};
      continue;
    }
    used.push_back(&colourings[i]);
  }
  const bool coloured = !used.empty();
  bool diverging = false;
  std::string colormap;
  for (const Colouring* col : used) {
    diverging |= col->diverging;
    if (colormap.empty()) colormap = col->colormap;
  }
  if (!locked_ || !locked_valid_ || locked_map_ != map_) {
    if (coloured || !locked_) range_ = shared_range(preset_, used, fixed_);
    if (locked_ && coloured) {
      locked_valid_ = true;
      locked_map_ = map_;
    }
  }
  // The same table while its range and colours stay: the views' mappers
  // then keep their colours (a new table makes each map every value again).
  vtkSmartPointer<vtkLookupTable> lut;
  if (coloured) {
    const LutKey key{diverging, range_, colormap};
    if (!lut_ || !(lut_key_ == key)) {
      lut_ = make_lookup_table(diverging, range_, colormap);
      lut_key_ = key;
    }
    lut = lut_;
  }

  auto item = [](vtkPolyData* mesh, bool cage, double dx = 0) {
    RenderView::Item it;
    it.mesh = mesh;
    it.is_cage = cage;
    it.offset = {{dx, 0, 0}};
    return it;
  };
  auto shown_or_plain = [&](int i) -> vtkPolyData* {
    return colourings[i].mesh ? colourings[i].mesh.GetPointer() : shown[i];
  };
  const double dx = 1.3 * std::max(width_of(s0), width_of(s1));
  views_[Sources]->set_items({item(s0, false), item(a.cage, true), item(s1, false, dx),
                              item(a.deformed_cage, true, dx)});
  auto local = [&](vtkPolyData* boxes) {
    RenderView::Item it = item(boxes, true);
    it.local_cage = true;
    return it;
  };
  views_[Target]->set_items(
      {item(shown_or_plain(Target), false), item(a.cage, true), local(a.local_cages_rest)});
  views_[Transfer]->set_items(
      {item(shown_or_plain(Transfer), false), item(a.deformed_cage, true), local(a.local_cages_deformed)});
  views_[Result]->set_items({item(shown_or_plain(Result), false)});
  views_[Comparison]->set_items({item(shown_or_plain(Comparison), false)});

  const QString frame_text =
      frame_ >= 0 ? QString(" (frame %1 / %2)").arg(frame_ + 1).arg(frame_count()) : QString();
  views_[Result]->set_title((comparison_ ? QString("A: %1").arg(a.label) : QString("Result T_op")) + frame_text);
  views_[Comparison]->set_title(QString("B: %1").arg(b.label) + frame_text);
  // Metrics per branch: time, distortion summary, error to the reference.
  auto metrics = [&](const BranchResults& r) {
    if (!r.t_op) return QString();
    // One number a line: a narrow view of the 2x2 layout keeps them all.
    QString text = QString("time %1 s").arg(r.seconds, 0, 'f', 3);
    const Colouring* area = colouring({ColourMap::AreaDistortion, r.t_op, t0, nullptr}, missing);
    if (!area) {
      text += "\nmean |log2 area ratio| ...";
    } else if (area->unavailable.isEmpty() && !area->values.empty()) {
      double sum = 0;
      for (double v : area->values) sum += std::abs(v);
      text += QString("\nmean |log2 area ratio| %1").arg(sum / area->values.size(), 0, 'g', 3);
    }
    // The run's own number (cagex::reference_error, as in metrics.json): the
    // final result's, whatever frame is shown.
    if (r.result && !r.result->targets.empty()) {
      const cagex::TargetResult& t = r.result->targets[0];
      const auto& e = t.optimized ? t.error_optimized : t.refined ? t.error_refined : t.error;
      if (e) text += QString("\nRMS error / diag %1%2").arg(e->rms, 0, 'g', 3).arg(in_between ? " (T_op)" : "");
    }
    return text;
  };
  views_[Result]->set_annotation(metrics(a));
  views_[Comparison]->set_annotation(comparison_ ? metrics(b) : QString());
  for (int i = 0; i < kViewCount; ++i)
    views_[i]->set_colouring(i >= Target && colourings[i].mesh ? lut.GetPointer() : nullptr,
                             colour_map_title(map_));
  start_colour_worker(std::move(missing));
  if (coloured) emit colour_range_changed(range_[0], range_[1]);
  shown_values_[0] = colourings[Result].values;
  shown_values_[1] = comparison_ ? colourings[Comparison].values : std::vector<double>{};
  emit colour_values_changed();
  // Fit the cameras when the shown models change (new inputs, new
  // alignment) and when a target's first results come (its deformed cage).
  const bool new_target = t0 && t0 != fitted_target_;
  const bool first_results = t0 && a.deformed_cage && fitted_results_for_ != t0;
  if (new_target || first_results) {
    fitted_target_ = t0;
    if (a.deformed_cage) fitted_results_for_ = t0;
    reset_cameras();
  }
  if (s1 && s1 != fitted_sources_) {
    fitted_sources_ = s1;
    views_[Sources]->reset_camera();
    views_[Sources]->render();
  }
  // Only the views that show something new are drawn again (playback
  // changes the result views only).
  for (RenderView* v : views_)
    if (v->isVisible()) v->render_if_changed();
}

QImage ViewArea::capture(bool whole_area, int magnification, bool transparent) {
  if (refresh_pending_) refresh();
  magnification = std::max(1, magnification);
  if (!whole_area) return active_view()->capture(magnification, transparent);
  QImage out(size() * magnification, QImage::Format_RGBA8888);
  out.fill(transparent ? Qt::transparent : QColor(40, 42, 48));
  QPainter painter(&out);
  for (RenderView* v : views_) {
    if (!v->isVisible()) continue;
    const QImage part = v->capture(magnification, transparent);
    painter.drawImage(v->geometry().topLeft() * magnification, part);
  }
  painter.end();
  return out;
}

}  // namespace cagex::ui
