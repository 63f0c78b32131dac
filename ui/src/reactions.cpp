#include "cagex/ui/reactions.h"

#include <QAction>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <QCheckBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QSpinBox>
#include <QTimer>
#include <QCoreApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QProgressBar>
#include <QStandardPaths>
#include <QStatusBar>
#include <memory>

#include <filesystem>
#include <nlohmann/json.hpp>

#include <vtkPolyData.h>

#include "cagex/pipeline/project.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/stage_panel.h"

namespace cagex::ui {

Reaction::Reaction(QAction* action, MainWindow* window)
    : QObject(action), window_(window), action_(action) {
  connect(action, &QAction::triggered, this, [this] { on_triggered(); });
  PipelineController* c = window->controller();
  for (auto signal : {&PipelineController::run_started, &PipelineController::inputs_changed,
                      &PipelineController::results_changed})
    connect(c, signal, this, [this] { update_enable_state(); });
  connect(c, &PipelineController::run_finished, this, [this] { update_enable_state(); });
  connect(c, &PipelineController::status_changed, this, [this] { update_enable_state(); });
  QTimer::singleShot(0, this, [this] { update_enable_state(); });
}

void Reaction::update_enable_state() { action_->setEnabled(!window_->controller()->is_running()); }

static const char* kMeshFilter = "Meshes (*.obj *.off *.ply *.stl *.vtp);;All files (*)";

// The project file is the command line's (lib/core project.h: `cagex run
// PROJECT.json` runs a project saved here): the controller's parameters are
// lib/core's PipelineParams; what only the window has (view settings, the
// comparison's branch B) goes under "view", which the command line ignores.
bool SaveProjectReaction::save(MainWindow& window, const QString& path) {
  PipelineController* controller = window.controller();
  ViewArea* views = window.views();
  LogPanel* log = window.log_panel();
  const QDir base = QFileInfo(path).absoluteDir();
  nlohmann::json j;
  try {
    j = project_to_json(controller->params(), base.absolutePath().toStdString());
  } catch (const std::exception& e) {
    log->append(2, QString("%1: could not save the project: %2").arg(path, e.what()));
    return false;
  }
  nlohmann::json& v = j["view"];
  v["layout"] = view_layout_key(views->layout_mode());
  v["colour_map"] = colour_map_key(views->colour_map());
  v["range_preset"] = range_preset_key(views->range_preset());
  v["linked_cameras"] = views->linked_cameras();
  v["show_cage"] = views->show_cage();
  v["wireframe"] = views->wireframe();
  v["edges"] = views->edges();
  v["scalar_bar"] = views->scalar_bar();
  v["comparison"] = controller->comparison();
  v["comparison_coords"] = controller->comparison_setting("coords").toString().toStdString();
  v["comparison_cage"] = controller->comparison_setting("cage").toString().toStdString();
  QSaveFile out(path);  // temporary file + rename: never half-written
  const std::string text = j.dump(2) + "\n";
  if (!out.open(QIODevice::WriteOnly) || out.write(text.data(), qint64(text.size())) != qint64(text.size()) ||
      !out.commit()) {
    log->append(2, QString("%1: could not write the project: %2").arg(path, out.errorString()));
    return false;
  }
  window.set_project_path(path);
  log->append(0, QString("saved project %1").arg(path));
  return true;
}

bool OpenProjectReaction::open(MainWindow& window, const QString& path) {
  PipelineController* controller = window.controller();
  ViewArea* views = window.views();
  LogPanel* log = window.log_panel();
  if (controller->is_running()) {
    log->append(1, QString("%1: not opened, a run is going").arg(path));
    return false;
  }
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    log->append(2, QString("%1: could not open the project: %2").arg(path, file.errorString()));
    return false;
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(file.readAll().toStdString());
    if (!j.is_object()) throw std::runtime_error("not a JSON object");
  } catch (const std::exception& e) {
    log->append(2, QString("%1: not a project file: %2").arg(path, e.what()));
    return false;
  }
  const QDir base = QFileInfo(path).absoluteDir();
  PipelineParams params;
  try {
    params = project_from_json(j, base.absolutePath().toStdString(), path.toStdString());
  } catch (const std::exception& e) {
    log->append(2, QString("%1: not a project file: %2").arg(path, e.what()));
    return false;
  }
  bool ok = true;
  auto load = [&](InputSlot slot, const std::filesystem::path& p) {
    if (!p.empty()) ok &= window.load_input(slot, QString::fromStdString(p.string()));
  };
  load(InputSlot::S0, params.s0);
  load(InputSlot::S1, params.s1);
  if (!params.t0.empty()) load(InputSlot::T0, params.t0.front());
  if (params.t0.size() > 1)
    log->append(1, QString("%1: %2 targets; the window shows the first").arg(path).arg(params.t0.size()));
  if (!params.reference.empty()) load(InputSlot::Reference, params.reference.front());
  controller->set_params(params);
  if (j.contains("view") && j["view"].is_object()) {
    const nlohmann::json& v = j["view"];
    // The window's own settings: a value of the wrong type is ignored with a
    // warning (it must not throw out of the event loop).
    auto flag = [&](const char* k, bool fallback) {
      if (!v.contains(k)) return fallback;
      if (v[k].is_boolean()) return v[k].get<bool>();
      log->append(1, QString("%1: view.%2: expected true or false, ignored").arg(path, k));
      return fallback;
    };
    auto text = [&](const char* k) {
      if (v.contains(k) && v[k].is_string()) return QString::fromStdString(v[k].get<std::string>());
      if (v.contains(k)) log->append(1, QString("%1: view.%2: expected a string, ignored").arg(path, k));
      return QString();
    };
    if (v.contains("comparison_coords")) controller->set_comparison_setting("coords", text("comparison_coords"));
    if (v.contains("comparison_cage")) controller->set_comparison_setting("cage", text("comparison_cage"));
    views->set_linked_cameras(flag("linked_cameras", true));
    views->set_show_cage(flag("show_cage", true));
    views->set_wireframe(flag("wireframe", false));
    views->set_edges(flag("edges", false));
    views->set_scalar_bar(flag("scalar_bar", true));
    window.set_comparison(flag("comparison", false));
    if (v.contains("layout")) window.set_layout_mode(view_layout_from_key(text("layout")));
    if (v.contains("range_preset")) window.set_range_preset(range_preset_from_key(text("range_preset")));
    if (v.contains("colour_map")) window.set_colour_map(colour_map_from_key(text("colour_map")));
  }
  window.sync_widgets();
  window.set_project_path(path, ok);
  log->append(ok ? 0 : 1, ok ? QString("opened project %1").arg(path)
                             : QString("opened project %1 without every input (not added to Recent projects)").arg(path));
  if (window.options().auto_run && controller->inputs_complete()) window.run();
  return ok;
}

// The files `cagex run` writes for the same project (lib/core's
// write_pipeline_outputs: the same names, meshes and metrics.json, written
// atomically); in comparison mode branch B's go into folder/B.
bool ExportMeshesReaction::export_to(MainWindow& window, const QString& folder) {
  PipelineController* controller = window.controller();
  LogPanel* log = window.log_panel();
  const int branches = controller->comparison() ? 2 : 1;
  for (int b = 0; b < branches; ++b)
    if (!controller->results(b).result) {
      log->append(1, "export: run the pipeline first");
      return false;
    }
  for (int b = 0; b < branches; ++b) {
    const BranchResults& r = controller->results(b);
    PipelineParams params = r.params;
    params.out = std::filesystem::path(folder.toStdString()) / (b == 0 ? "" : "B");
    if (b == 0) params.out = std::filesystem::path(folder.toStdString());
    try {
      const std::vector<std::string> names = write_pipeline_outputs(params, *r.result);
      log->append(0, QString("exported %1 files into %2").arg(names.size()).arg(QString::fromStdString(params.out.string())));
    } catch (const std::exception& e) {
      log->append(2, QString("export: %1").arg(QString::fromLocal8Bit(e.what())));
      return false;
    }
  }
  return true;
}

void OpenInputReaction::on_triggered() {
  const QString path = QFileDialog::getOpenFileName(
      window_, QString("Open %1").arg(input_name(slot_)), QString(), kMeshFilter);
  if (!path.isEmpty()) window_->load_input(slot_, path);
}

void OpenProjectReaction::on_triggered() {
  const QString path =
      QFileDialog::getOpenFileName(window_, "Open project", QString(), "Projects (*.json)");
  if (!path.isEmpty()) open(*window_, path);
}

void SaveProjectReaction::on_triggered() {
  QString path = save_as_ ? QString() : window_->project_path();
  if (path.isEmpty())
    path = QFileDialog::getSaveFileName(window_, "Save project", QString(), "Projects (*.json)");
  if (!path.isEmpty()) save(*window_, path);
}

void OpenExampleReaction::on_triggered() { window_->open_example(true); }

void ExportMeshesReaction::on_triggered() {
  const QString dir = QFileDialog::getExistingDirectory(window_, "Export result meshes into");
  if (!dir.isEmpty()) export_to(*window_, dir);
}
void ExportMeshesReaction::update_enable_state() {
  action_->setEnabled(!window_->controller()->is_running() && window_->controller()->results(0).t_op);
}

namespace {

QProcess* g_report = nullptr;  // the report being written (one at a time)

}  // namespace

QString cagex_program() {
  const QString dir = QCoreApplication::applicationDirPath();
  for (const QString& p : {dir + "/cagex", dir + "/../cagex"})
    if (QFileInfo(p).isExecutable() && !QFileInfo(p).isDir()) return QFileInfo(p).canonicalFilePath();
  return QStandardPaths::findExecutable("cagex");
}

bool ReportReaction::running() { return g_report != nullptr; }

bool ReportReaction::start(MainWindow& window, const QString& html, std::function<void(bool)> done) {
  LogPanel* log = window.log_panel();
  auto fail = [&](const QString& why) {
    log->append(2, "report: " + why);
    if (done) done(false);
    return false;
  };
  if (g_report) return fail("a report is being written already");
  const QString program = cagex_program();
  if (program.isEmpty()) return fail("the command line program cagex was not found beside " +
                                     QCoreApplication::applicationDirPath() + " or on PATH");
  const QFileInfo info(html);
  const QString base = info.absolutePath() + "/" + info.completeBaseName();
  const QString run_dir = base + "_run";
  if (!ExportMeshesReaction::export_to(window, run_dir)) return fail("the results could not be exported");
  QStringList args{"report", run_dir};
  if (window.controller()->comparison()) args << run_dir + "/B";
  args << "--out" << info.absoluteFilePath() << "--pdf" << base + ".pdf" << "--json-progress" << "--quiet";
  auto* process = new QProcess(&window);
  g_report = process;
  process->setProcessChannelMode(QProcess::SeparateChannels);
  QProgressBar* bar = window.progress_bar();
  bar->setValue(0);
  bar->show();
  auto last_error = std::make_shared<QString>();
  QObject::connect(process, &QProcess::readyReadStandardError, &window, [process, bar, last_error, &window] {
    while (process->canReadLine()) {
      const QByteArray line = process->readLine().trimmed();
      const QJsonDocument j = QJsonDocument::fromJson(line);
      if (j.isObject()) {
        bar->setValue(int(100 * j.object().value("fraction").toDouble()));
        window.statusBar()->showMessage(j.object().value("stage").toString());
      } else if (!line.isEmpty()) {
        *last_error = QString::fromLocal8Bit(line);
      }
    }
  });
  process->setReadChannel(QProcess::StandardError);
  QObject::connect(process, qOverload<int, QProcess::ExitStatus>(&QProcess::finished), &window,
                   [process, bar, last_error, log, done, html = info.absoluteFilePath(), pdf = base + ".pdf"](
                       int code, QProcess::ExitStatus status) {
                     bar->hide();
                     const bool ok = status == QProcess::NormalExit && code == 0;
                     if (ok) log->append(0, QString("report: wrote %1 and %2").arg(html, pdf));
                     else
                       log->append(2, "report: " + (last_error->isEmpty() ? QString("cagex report failed")
                                                                         : *last_error));
                     g_report = nullptr;
                     process->deleteLater();
                     if (done) done(ok);
                   });
  log->append(0, "report: writing " + info.absoluteFilePath() + " (" + program + " " + args.join(' ') + ")");
  process->start(program, args);
  return true;
}

void ReportReaction::on_triggered() {
  const QString path = QFileDialog::getSaveFileName(window_, "Write report", "report.html", "HTML (*.html)");
  if (path.isEmpty()) return;
  action_->setEnabled(false);
  start(*window_, path, [this](bool) { update_enable_state(); });
}
void ReportReaction::update_enable_state() {
  action_->setEnabled(!running() && !window_->controller()->is_running() && window_->controller()->results(0).t_op);
}

void ScreenshotReaction::on_triggered() {
  QDialog dialog(window_);
  dialog.setWindowTitle("Screenshot");
  auto* form = new QFormLayout(&dialog);
  auto* magnification = new QSpinBox(&dialog);
  magnification->setRange(1, 8);
  auto* whole = new QCheckBox("All views of the layout", &dialog);
  whole->setChecked(true);
  auto* transparent = new QCheckBox("Transparent background", &dialog);
  form->addRow("Magnification", magnification);
  form->addRow(whole);
  form->addRow(transparent);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  const QString path = QFileDialog::getSaveFileName(window_, "Save screenshot", "cage-explorer.png",
                                                    "PNG images (*.png)");
  if (!path.isEmpty())
    window_->save_screenshot(path, whole->isChecked(), magnification->value(), transparent->isChecked());
}

void RunReaction::on_triggered() { window_->run(); }
void RunReaction::update_enable_state() {
  PipelineController* c = window_->controller();
  action_->setEnabled(!c->is_running() && c->inputs_complete());
}

void CancelReaction::on_triggered() { window_->controller()->cancel(); }
void CancelReaction::update_enable_state() { action_->setEnabled(window_->controller()->is_running()); }

void ViewReaction::on_triggered() { apply_(action_->isChecked()); }
void ViewReaction::update_enable_state() {
  action_->setEnabled(always_ || !window_->controller()->is_running());
}

}  // namespace cagex::ui
