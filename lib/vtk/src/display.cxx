// require_display (render.h), in a file of its own: Xlib's macros (None,
// Bool, Status) would clash with the project's names elsewhere.
#include <cstdlib>
#include <mutex>
#include <string>

#include "cagex/mesh/error.h"
#include "cagex/vtk/render.h"

// Xlib.h last, after everything that could meet its macros (None, Success).
// clang-format off
#include <X11/Xlib.h>
// clang-format on

namespace cagex::vtk {

void require_display() {
  const char* name = std::getenv("DISPLAY");
  if (!name || !*name)
    throw Error(ErrorKind::Unavailable,
                "rendering needs an X display and DISPLAY is not set: run under "
                "scripts/with-display.sh (Xvfb)");
  static std::mutex mutex;
  static std::string checked;  // the display that opened last
  std::lock_guard<std::mutex> lock(mutex);
  if (checked == name) return;
  Display* display = XOpenDisplay(name);
  if (!display)
    throw Error(ErrorKind::Unavailable,
                std::string("rendering needs an X display and ") + name +
                    " cannot be opened: run under scripts/with-display.sh (Xvfb)");
  XCloseDisplay(display);
  checked = name;
}

}  // namespace cagex::vtk
