#include "cagex/ui/surface_format.h"

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

namespace cagex::ui {

void set_default_surface_format() {
  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
}

}  // namespace cagex::ui
