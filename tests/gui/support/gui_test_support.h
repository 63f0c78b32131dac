// Shared by the GUI test programs: their main (gui_test_main.cpp: QSettings in
// a folder of this run, never the user's; QStandardPaths in test mode; the
// default OpenGL surface format; a QApplication named after the test program)
// and a window made as the tests need it.
#pragma once

#include <memory>

#include "cagex/ui/main_window.h"

namespace cagex::ui::test {

// A main window without the first-start example, the auto-run or the saved
// layout, shown, and (EXPECT) exposed: at its default size.
std::unique_ptr<MainWindow> shown_window();

}  // namespace cagex::ui::test
