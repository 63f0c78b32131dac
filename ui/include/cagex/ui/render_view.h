// One render view: a QVTKOpenGLNativeWidget with a vtkGenericOpenGLRenderWindow,
// showing meshes (optionally coloured by a map) and cages (wireframe).
#pragma once

#include <QImage>
#include <QRect>
#include <QRectF>
#include <QWidget>

#include <array>
#include <vector>

#include <vtkSmartPointer.h>
#include <vtkTimeStamp.h>

class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkCamera;
class vtkGenericOpenGLRenderWindow;
class vtkLookupTable;
class vtkPolyData;
class vtkRenderer;
class vtkScalarBarActor;
class vtkCagexScalarBarActor;
class vtkTextActor;

namespace cagex::ui {

class RenderView : public QWidget {
  Q_OBJECT
 public:
  explicit RenderView(const QString& title, QWidget* parent = nullptr);
  ~RenderView() override;

  struct Item {
    vtkSmartPointer<vtkPolyData> mesh;  // active scalars (if any) are coloured by the table
    bool is_cage = false;
    bool local_cage = false;  // a cage drawn in the local cages' colour (teal), else orange
    std::array<double, 3> offset{{0, 0, 0}};  // actor translation (side-by-side sources)
  };
  void set_items(const std::vector<Item>& items);
  int item_count() const { return int(items_.size()); }
  int actor_count() const { return int(actors_.size()); }  // the items with a mesh

  // The active view's title is marked (orange, bold); it is the one "screenshot of the active view" saves. A click in a
  // view makes it active.
  void set_active(bool on);
  bool is_active() const { return active_; }

  void set_title(const QString& title);
  QString title() const { return title_; }
  void set_annotation(const QString& text);  // lower-left corner: metrics
  // lut null: plain shading. The scalar bar shows bar_title.
  void set_colouring(vtkLookupTable* lut, const QString& bar_title);
  void set_show_cage(bool on);
  void set_wireframe(bool on);
  void set_edges(bool on);
  void set_scalar_bar(bool on);

  void set_camera(vtkCamera* camera);
  vtkCamera* camera() const;
  void reset_camera();
  void render();
  // Renders only when something shown changed since the last render (the
  // items, colouring, texts or display options were set to something else,
  // or a shown mesh was modified): a refresh of the views redraws the ones
  // that show something new (software OpenGL redraws a view of the elephant
  // in tens of ms). True when it rendered.
  bool render_if_changed();

  vtkGenericOpenGLRenderWindow* render_window() const;
  vtkRenderer* renderer() const;
  QVTKOpenGLNativeWidget* vtk_widget() const { return widget_; }

  // Pixel extent of the title or the annotation as drawn now, and the
  // scalar bar's box in view pixels (empty when hidden), for tests.
  enum class TextItem { Title, Annotation };
  QSize text_extent(TextItem item);
  QRect scalar_bar_rect();
  vtkScalarBarActor* scalar_bar() const;
  // The scalar bar's colour swatch (first), title (second) and labels as
  // last drawn, in VTK's view pixels (origin lower left); empty when the bar
  // is hidden.
  std::vector<QRectF> scalar_bar_text_boxes();
  QString annotation() const;
  // Every text size times scale (capture() sets it to the magnification
  // while it renders).
  void set_text_scale(int scale);
  int text_scale() const { return text_scale_; }

  // Text sizes in points.
  static constexpr int kTitlePoints = 11, kAnnotationPoints = 10, kBarTitlePoints = 9, kBarLabelPoints = 9;

  // The view's pixels through vtkWindowToImageFilter, magnified, with a
  // transparent background (alpha) when asked.
  QImage capture(int magnification = 1, bool transparent = false);

 signals:
  void camera_moved();
  void activated();  // clicked

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild();
  // Title and annotation at their sizes or smaller to fit the width, the
  // scalar bar placed in points; every text size times scale (a magnified
  // screenshot).
  void fit_texts(int scale);

  QString title_;
  QVTKOpenGLNativeWidget* widget_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> window_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkTextActor> title_actor_, annotation_actor_;
  vtkSmartPointer<vtkCagexScalarBarActor> scalar_bar_;
  vtkSmartPointer<vtkLookupTable> lut_;
  std::vector<Item> items_;
  std::vector<vtkSmartPointer<vtkActor>> actors_;
  std::vector<bool> actor_is_cage_;  // per actor: shows a cage
  QString bar_title_;
  bool changed_ = true;              // set since the last render
  vtkTimeStamp rendered_at_;         // the last render
  bool show_cage_ = true, wireframe_ = false, edges_ = false, scalar_bar_on_ = true;
  unsigned long camera_observer_ = 0;
  std::array<double, 11> camera_pose_{};  // at the last camera_moved
  int text_scale_ = 1;
  bool active_ = false;
};

}  // namespace cagex::ui
