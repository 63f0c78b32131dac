// cage-explorer: the Qt desktop application. Options let scripts and tests
// drive it: open the bundled example or a project, run, take a screenshot,
// quit when the run ends.
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include <cstdio>
#include <cstdlib>

#include "cagex/pipeline/parameters.h"
#include "cagex/ui/study_panel.h"
#include "cagex/ui/colour_maps.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/pipeline_controller.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/surface_format.h"
#include "cagex/vtk/formats.h"

using namespace cagex::ui;

int main(int argc, char** argv) {
  if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") && !std::getenv("QT_QPA_PLATFORM")) {
    std::fprintf(stderr,
                 "cage-explorer: no display. Run it under X, e.g. scripts/with-display.sh "
                 "build/app/cage-explorer/cage-explorer --example (starts Xvfb), or use the command "
                 "line: build/app/cagex run --help\n");
    return 2;
  }
  cagex::vtk::register_formats();  // .vtp
  set_default_surface_format();  // before QApplication
  QApplication app(argc, argv);
  QApplication::setOrganizationName("cage-explorer");
  QApplication::setApplicationName("cage-explorer");

  QCommandLineParser parser;
  parser.setApplicationDescription("Cage Explorer: transfer a pose change between heterogeneous models through cages");
  parser.addHelpOption();
  QCommandLineOption example("example", "Open the bundled example and run it.");
  QCommandLineOption project("project", "Open a project file (JSON) and run it.", "file");
  QCommandLineOption s0("s0", "Source rest pose.", "file"), s1("s1", "Source deformed pose.", "file"),
      t0("t0", "Target.", "file"), reference("reference", "Reference answer for T0.", "file");
  QCommandLineOption compare("compare", "Comparison mode (MVC vs GC unless --compare-coords).");
  QCommandLineOption compare_coords("compare-coords", "Coordinates of branch B: mvc, gc, hc.", "kind");
  QCommandLineOption colour("colour-map", "none, mean-curvature, gaussian-curvature, area-distortion, "
                            "conformal-distortion, edge-length-change, detail-loss, error-to-reference, folded-faces.", "name");
  QCommandLineOption layout("layout", "single, grid, side-by-side.", "name");
  QCommandLineOption screenshot("screenshot", "After the run, save the view area to this PNG.", "file");
  QCommandLineOption magnification("screenshot-scale", "Screenshot magnification (1-8).", "n", "1");
  QCommandLineOption transparent("transparent", "Screenshot with a transparent background.");
  QCommandLineOption window_shot("screenshot-window", "After the run, save the whole window to this PNG.", "file");
  QCommandLineOption active_only("active-view", "Screenshot of the active view only.");
  QCommandLineOption export_dir("export", "After the run, write into this folder the files `cagex run --out` writes "
                                "(comparison: branch B in its B/ folder).", "folder");
  QCommandLineOption metrics_csv("export-metrics", "After the run, write the Metrics dock's table (both branches "
                                 "in comparison mode) to this CSV file.", "file.csv");
  QCommandLineOption report_file("report", "After the run, write the report (as File > Report...: this HTML file "
                                  "and the PDF beside it).", "file.html");
  QCommandLineOption study_dir("study", "After the run, run the Study panel's study (its default axes) into this "
                                "folder, then load the top-ranked configuration and run it.", "folder");
  QCommandLineOption quit("quit-after-run", "Quit when the run (and the screenshot) is done.");
  QCommandLineOption verbose("verbose", "Echo the log panel on stderr.");
  QCommandLineOption size("size", "Window size WxH (default: as the last session left it; 1240x820 the first time and with "
                          "--quit-after-run).", "WxH");
  for (auto* o : {&example, &project, &s0, &s1, &t0, &reference, &compare, &compare_coords, &colour, &layout,
                  &screenshot, &window_shot, &export_dir, &metrics_csv, &report_file, &study_dir, &magnification, &transparent, &active_only,
                  &quit, &verbose, &size})
    parser.addOption(*o);
  parser.process(app);
  // A name the window does not know is an error that lists the names, like
  // the command line's (not ignored).
  auto check_name = [&](const QCommandLineOption& option, const QStringList& names) {
    if (!parser.isSet(option) || names.contains(parser.value(option))) return true;
    std::fprintf(stderr, "cage-explorer: error: --%s %s: expected one of %s\n",
                 option.names().first().toLocal8Bit().constData(), parser.value(option).toLocal8Bit().constData(),
                 names.join(", ").toLocal8Bit().constData());
    return false;
  };
  QStringList colour_names, layout_names, coord_names;
  for (int i = 0; i < kColourMapCount; ++i) colour_names << colour_map_key(ColourMap(i));
  for (int i = 0; i < 3; ++i) layout_names << view_layout_key(ViewLayout(i));
  for (const auto& c : cagex::parameter_info("coordinates.kind").choices) coord_names << QString::fromStdString(c);
  if (!check_name(colour, colour_names) || !check_name(layout, layout_names) ||
      !check_name(compare_coords, coord_names))
    return 2;
  // Numbers: the same, an error naming the option and what it takes.
  int width = 0, height = 0;
  if (parser.isSet(size)) {
    const QStringList wh = parser.value(size).split('x');
    bool ok_w = false, ok_h = false;
    if (wh.size() == 2) width = wh[0].toInt(&ok_w), height = wh[1].toInt(&ok_h);
    if (!ok_w || !ok_h || width < 320 || height < 240 || width > 16384 || height > 16384) {
      std::fprintf(stderr, "cage-explorer: error: --size %s: expected WIDTHxHEIGHT in pixels, at least 320x240 "
                   "and at most 16384x16384 (e.g. 1240x820)\n", parser.value(size).toLocal8Bit().constData());
      return 2;
    }
  }
  bool scale_ok = false;
  const int scale = parser.value(magnification).toInt(&scale_ok);
  if (!scale_ok || scale < 1 || scale > 8) {
    std::fprintf(stderr, "cage-explorer: error: --screenshot-scale %s: expected a whole number from 1 to 8\n",
                 parser.value(magnification).toLocal8Bit().constData());
    return 2;
  }
  // Options that need another: an error, not silently nothing.
  for (const QCommandLineOption* o : {&transparent, &active_only, &magnification})
    if (parser.isSet(*o) && !parser.isSet(screenshot)) {
      std::fprintf(stderr, "cage-explorer: error: --%s needs --screenshot FILE\n",
                   o->names().first().toLocal8Bit().constData());
      return 2;
    }
  if (!parser.positionalArguments().isEmpty()) {
    std::fprintf(stderr, "cage-explorer: error: %s: unexpected argument (files are given with --s0/--s1/--t0 "
                 "or --project)\n", parser.positionalArguments().first().toLocal8Bit().constData());
    return 2;
  }

  MainWindow::Options options;
  const bool scripted = parser.isSet(example) || parser.isSet(project) || parser.isSet(t0) || parser.isSet(quit);
  options.open_example_on_first_start = !scripted;
  options.auto_run = true;
  options.restore_layout = !parser.isSet(quit);
  MainWindow window(options);
  if (parser.isSet(size)) window.resize(width, height);
  if (parser.isSet(verbose) || parser.isSet(quit))
    QObject::connect(window.log_panel(), &LogPanel::appended, [](int severity, const QString& text) {
      static const char* names[] = {"info", "warning", "error"};
      std::fprintf(stderr, "cage-explorer: %s: %s\n", names[severity], text.toLocal8Bit().constData());
    });
  window.show();

  PipelineController* controller = window.controller();
  int exit_code = 0;
  bool study_started = false;
  auto finish = [&](bool ok) {
    if (parser.isSet(screenshot) &&
        !window.save_screenshot(parser.value(screenshot), !parser.isSet(active_only),
                                scale, parser.isSet(transparent)))
      ok = false;
    if (parser.isSet(window_shot) && !window.save_window_screenshot(parser.value(window_shot))) ok = false;
    if (parser.isSet(export_dir) && !ExportMeshesReaction::export_to(window, parser.value(export_dir))) ok = false;
    if (parser.isSet(metrics_csv) && !window.export_metrics(parser.value(metrics_csv))) ok = false;
    if (parser.isSet(study_dir) && !study_started) {
      // As the panel's Run button; then the top row, as a click on it, whose
      // run ends in finish() again.
      study_started = true;
      window.study_panel()->start(parser.value(study_dir), [&, ok](bool studied) {
        if (studied && ok && window.study_panel()->rows() > 0 && window.study_panel()->load_row(0)) return;
        if (parser.isSet(quit)) {
          exit_code = 1;
          QTimer::singleShot(0, &app, [&] { app.exit(exit_code); });
        }
      });
      return;
    }
    if (parser.isSet(report_file)) {
      // In the background, as from the menu; quitting waits for it.
      ReportReaction::start(window, parser.value(report_file), [&, ok](bool written) {
        if (parser.isSet(quit)) {
          exit_code = ok && written ? 0 : 1;
          QTimer::singleShot(0, &app, [&] { app.exit(exit_code); });
        }
      });
      return;
    }
    if (parser.isSet(quit)) {
      exit_code = ok ? 0 : 1;
      QTimer::singleShot(0, &app, [&] { app.exit(exit_code); });
    }
  };
  QTimer::singleShot(0, &window, [&] {
    if (parser.isSet(layout)) window.set_layout_mode(view_layout_from_key(parser.value(layout)));
    if (parser.isSet(compare_coords)) controller->set_comparison_setting("coords", parser.value(compare_coords));
    if (parser.isSet(compare)) controller->set_comparison(true), window.views()->set_comparison(true);
    if (parser.isSet(colour)) window.set_colour_map(colour_map_from_key(parser.value(colour)));
    bool started = false;
    if (parser.isSet(example)) started = window.open_example(false);
    else if (parser.isSet(project)) started = OpenProjectReaction::open(window, parser.value(project));
    if (parser.isSet(s0)) window.load_input(InputSlot::S0, parser.value(s0));
    if (parser.isSet(s1)) window.load_input(InputSlot::S1, parser.value(s1));
    if (parser.isSet(t0)) window.load_input(InputSlot::T0, parser.value(t0));
    if (parser.isSet(reference)) window.load_input(InputSlot::Reference, parser.value(reference));
    if (!controller->inputs_complete()) {
      if (parser.isSet(quit)) {
        std::fprintf(stderr, "cage-explorer: S0, S1 and T0 are needed (see the log)\n");
        finish(false);
      }
      return;
    }
    (void)started;
    QObject::connect(controller, &PipelineController::run_finished, &window, [&](bool ok) {
      // Let the views take the new results before the screenshot.
      QTimer::singleShot(100, &window, [&, ok] { finish(ok); });
    });
    if (!controller->is_running() && !controller->run()) finish(true);
  });
  const int code = app.exec();
  return code != 0 ? code : exit_code;
}
