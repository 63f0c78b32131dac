#include "cagex/ui/render_view.h"

#include "interactor_style.h"
#include "scalar_bar_actor.h"

#include <QEvent>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <QVTKOpenGLNativeWidget.h>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkDataSetAttributes.h>
#include <vtkCellData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

namespace cagex::ui {

RenderView::RenderView(const QString& title, QWidget* parent) : QWidget(parent), title_(title) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  widget_ = new QVTKOpenGLNativeWidget(this);
  widget_->installEventFilter(this);
  layout->addWidget(widget_);
  window_ = vtkSmartPointer<vtkGenericOpenGLRenderWindow>::New();
  window_->SetAlphaBitPlanes(1);
  widget_->setRenderWindow(window_);
  renderer_ = vtkSmartPointer<vtkRenderer>::New();
  renderer_->SetBackground(0.16, 0.17, 0.20);
  renderer_->SetBackground2(0.36, 0.38, 0.43);
  renderer_->GradientBackgroundOn();
  window_->AddRenderer(renderer_);

  // Text sizes are points (the window's DPI is the screen's, below); a
  // text that does not fit the view's width is set smaller in render().
  title_actor_ = vtkSmartPointer<vtkTextActor>::New();
  title_actor_->GetTextProperty()->SetFontSize(kTitlePoints);
  title_actor_->GetTextProperty()->SetColor(0.95, 0.95, 0.95);
  title_actor_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  title_actor_->GetTextProperty()->SetVerticalJustificationToTop();
  title_actor_->SetPosition(0.02, 0.97);
  title_actor_->SetInput(title.toUtf8().constData());
  renderer_->AddActor2D(title_actor_);
  annotation_actor_ = vtkSmartPointer<vtkTextActor>::New();
  annotation_actor_->GetTextProperty()->SetFontSize(kAnnotationPoints);
  annotation_actor_->GetTextProperty()->SetColor(0.9, 0.9, 0.7);
  annotation_actor_->GetTextProperty()->SetLineSpacing(1.15);
  annotation_actor_->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  annotation_actor_->SetPosition(0.02, 0.02);
  renderer_->AddActor2D(annotation_actor_);
  // The scalar bar's text at fixed sizes (not squeezed into the bar's box,
  // which made the title ~5 px in the 2x2 layout), the title above the top
  // label with a gap.
  scalar_bar_ = vtkSmartPointer<vtkCagexScalarBarActor>::New();
  scalar_bar_->SetNumberOfLabels(5);
  scalar_bar_->UnconstrainedFontSizeOn();
  scalar_bar_->SetTextPositionToSucceedScalarBar();
  scalar_bar_->SetLabelFormat("%.3g");
  for (vtkTextProperty* text : {scalar_bar_->GetTitleTextProperty(), scalar_bar_->GetLabelTextProperty()}) {
    text->SetColor(0.95, 0.95, 0.95);
    text->ShadowOff();
    text->ItalicOff();
    text->BoldOff();
  }
  scalar_bar_->GetTitleTextProperty()->SetFontSize(kBarTitlePoints);
  scalar_bar_->GetLabelTextProperty()->SetFontSize(kBarLabelPoints);
  scalar_bar_->SetVerticalTitleSeparation(6);
  scalar_bar_->SetTextPad(6);
  scalar_bar_->SetBarRatio(0.2);
  scalar_bar_->VisibilityOff();
  renderer_->AddActor2D(scalar_bar_);
  // The linked views share one camera, so its clipping range is made this
  // view's whenever this view renders, also when Qt repaints the widget on
  // its own (expose, resize), not the range another view left.
  vtkNew<vtkCallbackCommand> clip;
  clip->SetClientData(renderer_.GetPointer());
  clip->SetCallback([](vtkObject*, unsigned long, void* renderer, void*) {
    static_cast<vtkRenderer*>(renderer)->ResetCameraClippingRange();
  });
  renderer_->AddObserver(vtkCommand::StartEvent, clip);
  // The texts fitted to the view's size at every render, also Qt's own after
  // a resize (a layout switch then draws each view once, not once before
  // and once after the resize).
  vtkNew<vtkCallbackCommand> texts;
  texts->SetClientData(this);
  texts->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    auto* view = static_cast<RenderView*>(self);
    view->fit_texts(view->text_scale_);
  });
  renderer_->AddObserver(vtkCommand::StartEvent, texts);

  vtkNew<vtkCallbackCommand> moved;
  moved->SetClientData(this);
  moved->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    // Only when the camera moved: a drag of a cage handle (or a hover) does
    // not make the linked views render again.
    auto* view = static_cast<RenderView*>(self);
    vtkCamera* cam = view->camera();
    if (!cam) return;
    std::array<double, 11> pose{};
    cam->GetPosition(&pose[0]);
    cam->GetFocalPoint(&pose[3]);
    cam->GetViewUp(&pose[6]);
    pose[9] = cam->GetViewAngle();
    pose[10] = cam->GetParallelScale();
    if (pose == view->camera_pose_) return;
    view->camera_pose_ = pose;
    emit view->camera_moved();
  });
  // User input only (not renders), after the interactor style has moved the
  // camera (lower priority), so that linked views follow without feedback.
  if (vtkRenderWindowInteractor* interactor = window_->GetInteractor()) {
    vtkNew<vtkCagexInteractorStyle> style;
    interactor->SetInteractorStyle(style);
  }
  if (vtkRenderWindowInteractor* interactor = window_->GetInteractor())
    for (unsigned long e : {vtkCommand::MouseMoveEvent, vtkCommand::MouseWheelForwardEvent,
                            vtkCommand::MouseWheelBackwardEvent, vtkCommand::KeyPressEvent})
      interactor->AddObserver(e, moved, -1.0f);
  setMinimumSize(160, 120);
}

RenderView::~RenderView() = default;

vtkGenericOpenGLRenderWindow* RenderView::render_window() const { return window_; }
vtkRenderer* RenderView::renderer() const { return renderer_; }

void RenderView::set_items(const std::vector<Item>& items) {
  items_ = items;
  rebuild();
}

void RenderView::rebuild() {
  // An item whose mesh was shown before keeps its actor and mapper: the
  // mapper uploads a mesh to OpenGL once, not at every refresh (a new
  // mapper per refresh made each refresh of the elephant's views upload
  // every mesh again). Only what changed is set (VTK's setters do not
  // modify an object for an equal value).
  std::vector<vtkSmartPointer<vtkActor>> kept;
  std::vector<bool> reused(actors_.size(), false);
  for (const Item& item : items_) {
    if (!item.mesh) continue;
    vtkSmartPointer<vtkActor> actor;
    for (std::size_t k = 0; k < actors_.size(); ++k) {
      if (reused[k]) continue;
      vtkMapper* m = actors_[k]->GetMapper();
      if (m && m->GetInputDataObject(0, 0) == item.mesh && actor_is_cage_[k] == item.is_cage) {
        actor = actors_[k];
        reused[k] = true;
        break;
      }
    }
    if (!actor) {
      vtkNew<vtkPolyDataMapper> mapper;
      mapper->SetInputData(item.mesh);
      actor = vtkSmartPointer<vtkActor>::New();
      actor->SetMapper(mapper);
      renderer_->AddActor(actor);
      changed_ = true;
    }
    auto* mapper = vtkPolyDataMapper::SafeDownCast(actor->GetMapper());
    actor->SetPosition(item.offset[0], item.offset[1], item.offset[2]);
    vtkProperty* p = actor->GetProperty();
    if (item.is_cage) {
      mapper->ScalarVisibilityOff();
      p->SetRepresentationToWireframe();
      if (item.local_cage) p->SetColor(0.1, 0.75, 0.8);
      else p->SetColor(1.0, 0.62, 0.15);
      p->SetLineWidth(1.5);
      p->LightingOff();
      actor->SetVisibility(show_cage_);
    } else {
      const bool point_scalars = item.mesh->GetPointData()->GetScalars() != nullptr;
      const bool cell_scalars = item.mesh->GetCellData()->GetScalars() != nullptr;
      if (lut_ && (point_scalars || cell_scalars)) {
        mapper->ScalarVisibilityOn();
        mapper->SetLookupTable(lut_);
        mapper->UseLookupTableScalarRangeOn();
        if (point_scalars) mapper->SetScalarModeToUsePointData();
        else mapper->SetScalarModeToUseCellData();
      } else {
        mapper->ScalarVisibilityOff();
      }
      p->SetColor(0.86, 0.84, 0.78);
      p->SetSpecular(0.2);
      p->SetSpecularPower(20);
      p->SetInterpolationToPhong();
      if (wireframe_) p->SetRepresentationToWireframe();
      else p->SetRepresentationToSurface();
      p->SetEdgeVisibility(edges_);
      p->SetEdgeColor(0.15, 0.15, 0.2);
    }
    kept.push_back(actor);
  }
  for (std::size_t k = 0; k < actors_.size(); ++k)
    if (!reused[k]) {
      renderer_->RemoveActor(actors_[k]);
      changed_ = true;
    }
  actors_ = std::move(kept);
  actor_is_cage_.clear();
  for (const Item& item : items_)
    if (item.mesh) actor_is_cage_.push_back(item.is_cage);
  scalar_bar_->SetVisibility(lut_ && scalar_bar_on_);
}

bool RenderView::render_if_changed() {
  // Something set since the last render (items, colouring, texts, display
  // options), or a shown mesh moved in place (the cage editing).
  bool moved = false;
  for (vtkActor* a : actors_)
    moved |= a->GetMapper()->GetInputDataObject(0, 0)->GetMTime() > rendered_at_.GetMTime();
  if (!changed_ && !moved) return false;
  render();
  return true;
}

void RenderView::set_active(bool on) {
  if (on == active_) return;
  active_ = on;
  changed_ = true;
  // Drawn by VTK (a Qt frame would make the view's pixels smaller than the
  // widget): the title in the cage's orange, bold.
  vtkTextProperty* p = title_actor_->GetTextProperty();
  if (on) p->SetColor(1.0, 0.67, 0.24);
  else p->SetColor(0.95, 0.95, 0.95);
  p->SetBold(on);
  set_title(title_);
}

bool RenderView::eventFilter(QObject* watched, QEvent* event) {
  if (watched == widget_ && event->type() == QEvent::MouseButtonPress) emit activated();
  return QWidget::eventFilter(watched, event);
}

void RenderView::set_title(const QString& title) {
  changed_ |= title != QString::fromUtf8(title_actor_->GetInput() ? title_actor_->GetInput() : "");
  title_ = title;
  title_actor_->SetInput(title.toUtf8().constData());
}

void RenderView::set_annotation(const QString& text) {
  changed_ |= text != annotation();
  annotation_actor_->SetInput(text.toUtf8().constData());
}

void RenderView::set_colouring(vtkLookupTable* lut, const QString& bar_title) {
  changed_ |= lut != lut_.GetPointer() || (lut && bar_title != bar_title_);
  bar_title_ = bar_title;
  lut_ = lut;
  if (lut) {
    scalar_bar_->SetLookupTable(lut);
    // A two-colour table (folded faces: 0 no, 1 yes) has two labels.
    scalar_bar_->SetNumberOfLabels(lut->GetNumberOfTableValues() == 2 ? 2 : 5);
    // Two lines when long ("Area distortion" / "(log2)"): the bar's box is
    // narrow and the title is centred over it.
    QString text = bar_title;
    if (text.size() > 14) {
      int best = -1;
      for (int i = 0; i < text.size(); ++i)
        if (text[i] == ' ' && (best < 0 || std::abs(i - text.size() / 2) < std::abs(best - text.size() / 2)))
          best = i;
      if (best > 0) text[best] = '\n';
    }
    scalar_bar_->SetTitle(text.toUtf8().constData());
  }
  rebuild();
}

void RenderView::set_show_cage(bool on) {
  changed_ |= show_cage_ != on;
  show_cage_ = on;
  rebuild();
}
void RenderView::set_wireframe(bool on) {
  changed_ |= wireframe_ != on;
  wireframe_ = on;
  rebuild();
}
void RenderView::set_edges(bool on) {
  changed_ |= edges_ != on;
  edges_ = on;
  rebuild();
}
void RenderView::set_scalar_bar(bool on) {
  changed_ |= scalar_bar_on_ != on;
  scalar_bar_on_ = on;
  rebuild();
}

void RenderView::set_camera(vtkCamera* camera) { renderer_->SetActiveCamera(camera); }
vtkCamera* RenderView::camera() const { return renderer_->GetActiveCamera(); }

void RenderView::reset_camera() {
  renderer_->ResetCamera();
  renderer_->ResetCameraClippingRange();
}

void RenderView::fit_texts(int scale) {
  const int* size = window_->GetSize();
  const int w = size[0], h = size[1];
  if (w <= 0 || h <= 0) return;
  // Points at the screen's DPI (QVTKOpenGLNativeWidget leaves VTK's 72).
  const int dpi = std::max(72, logicalDpiY());
  if (window_->GetDPI() != dpi) window_->SetDPI(dpi);
  // Largest size up to the wanted one at which the text fits the width
  // (a long title in a narrow view of the 2x2 layout).
  auto fit = [&](vtkTextActor* actor, int points, double room) {
    vtkTextProperty* p = actor->GetTextProperty();
    for (int s = points; s >= 6; --s) {
      p->SetFontSize(s);
      double extent[2];
      actor->GetSize(renderer_, extent);
      if (extent[0] <= room * w) break;
    }
    p->SetFontSize(p->GetFontSize() * scale);
  };
  fit(title_actor_, kTitlePoints, 0.96);
  fit(annotation_actor_, kAnnotationPoints, 0.96);
  // The scalar bar: a fixed width in points (its labels) at the right edge,
  // from below the title to above the annotation.
  const double pixels_per_point = window_->GetDPI() / 72.0;
  scalar_bar_->GetTitleTextProperty()->SetFontSize(kBarTitlePoints * scale);
  scalar_bar_->GetLabelTextProperty()->SetFontSize(kBarLabelPoints * scale);
  scalar_bar_->SetVerticalTitleSeparation(6 * scale);
  scalar_bar_->SetTextPad(6 * scale);
  const double bar_w = std::min(0.4, 90.0 * pixels_per_point / w);
  const double top = 1.0 - (36.0 * pixels_per_point) / h;
  const double bottom = std::min(0.25, (60.0 * pixels_per_point) / h);
  scalar_bar_->SetPosition(1.0 - bar_w - 0.01, bottom);
  scalar_bar_->SetPosition2(bar_w, std::max(0.2, top - bottom));
}

QSize RenderView::text_extent(TextItem item) {
  vtkTextActor* actor = item == TextItem::Title ? title_actor_.GetPointer() : annotation_actor_.GetPointer();
  double extent[2];
  actor->GetSize(renderer_, extent);
  return {int(std::ceil(extent[0])), int(std::ceil(extent[1]))};
}

vtkScalarBarActor* RenderView::scalar_bar() const { return scalar_bar_; }

QRect RenderView::scalar_bar_rect() {
  if (!scalar_bar_->GetVisibility()) return {};
  const int* p0 = scalar_bar_->GetPositionCoordinate()->GetComputedViewportValue(renderer_);
  const int* p1 = scalar_bar_->GetPosition2Coordinate()->GetComputedViewportValue(renderer_);
  return QRect(QPoint(p0[0], p0[1]), QPoint(p1[0], p1[1]));
}

void RenderView::set_text_scale(int scale) { text_scale_ = std::max(1, scale); }

std::vector<QRectF> RenderView::scalar_bar_text_boxes() {
  std::vector<QRectF> boxes;
  if (!scalar_bar_->GetVisibility()) return boxes;
  auto rect = [](const vtkCagexScalarBarActor::Box& b) { return QRectF(b[0], b[2], b[1] - b[0], b[3] - b[2]); };
  boxes.push_back(rect(scalar_bar_->GetSwatchBox(renderer_)));
  boxes.push_back(rect(scalar_bar_->GetTitleBox(renderer_)));
  for (const auto& b : scalar_bar_->GetLabelBoxes(renderer_)) boxes.push_back(rect(b));
  return boxes;
}

QString RenderView::annotation() const {
  const char* text = annotation_actor_->GetInput();
  return text ? QString::fromUtf8(text) : QString();
}

void RenderView::render() {
  fit_texts(text_scale_);
  renderer_->ResetCameraClippingRange();
  window_->Render();
  changed_ = false;
  rendered_at_.Modified();
}

QImage RenderView::capture(int magnification, bool transparent) {
  const bool gradient = renderer_->GetGradientBackground();
  if (transparent) {
    renderer_->GradientBackgroundOff();
    renderer_->SetBackgroundAlpha(0.0);
  }
  // Text at the magnified size: the image is the view rendered in tiles of
  // the window's size, and VTK draws 2D text at its pixel size in each.
  const int scale_before = text_scale_;
  text_scale_ = std::max(1, magnification);
  fit_texts(text_scale_);
  window_->Render();
  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window_);
  grab->SetScale(std::max(1, magnification));
  grab->SetInputBufferTypeToRGBA();
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOn();
  grab->Update();
  text_scale_ = scale_before;
  fit_texts(text_scale_);
  if (transparent) {
    renderer_->SetGradientBackground(gradient);
    renderer_->SetBackgroundAlpha(1.0);
    window_->Render();
  }
  vtkImageData* image = grab->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  auto* pixels = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
  if (!pixels || dims[0] <= 0 || dims[1] <= 0) return {};
  QImage out(dims[0], dims[1], QImage::Format_RGBA8888);
  const int comps = pixels->GetNumberOfComponents();
  for (int y = 0; y < dims[1]; ++y) {
    // VTK's rows go bottom-up.
    const unsigned char* row = pixels->GetPointer(vtkIdType(dims[1] - 1 - y) * dims[0] * comps);
    uchar* dst = out.scanLine(y);
    for (int x = 0; x < dims[0]; ++x) {
      dst[4 * x + 0] = row[comps * x + 0];
      dst[4 * x + 1] = row[comps * x + 1];
      dst[4 * x + 2] = row[comps * x + 2];
      dst[4 * x + 3] = transparent && comps == 4 ? row[comps * x + 3] : 255;
    }
  }
  return out;
}

}  // namespace cagex::ui
