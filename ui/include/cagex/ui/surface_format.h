// The one helper that sets the default OpenGL surface format. Call it before
// QApplication is constructed, in every executable and test that shows a
// QVTKOpenGLNativeWidget (VTK needs a core-profile context with a depth and
// stencil buffer; Qt's default is a compatibility context without them).
#pragma once

namespace cagex::ui {

void set_default_surface_format();

}  // namespace cagex::ui
