// File > Export animation...: the dialog, and the export in the background.
#include "cagex/ui/animation_export.h"

#include <vtkCamera.h>
#include <vtkPolyData.h>

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPointer>
#include <QProgressDialog>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>

#include "cagex/mesh/error.h"
#include "cagex/ui/colour_maps.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/timeline_widget.h"

namespace cagex::ui {

namespace {

struct FormatInfo {
  const char* title;
  const char* suffix;  // of the default name: an extension, or "_obj" for a folder
};
const FormatInfo kFormats[kAnimationFormatCount] = {
    {"glTF binary (.glb)", ".glb"},      {"glTF text (.gltf + .bin)", ".gltf"},
    {"Ogg Theora video (.ogv)", ".ogv"}, {"MP4 video (.mp4, ffmpeg)", ".mp4"},
    {"OBJ sequence (a folder)", "_obj"}, {"PLY sequence (a folder)", "_ply"}};

const FormatInfo& info(AnimationFormat f) { return kFormats[int(f)]; }

QString ffmpeg_missing() {
  return cagex::vtk::find_ffmpeg().empty() ? QString(
                                                 "MP4 is written through the ffmpeg program, which "
                                                 "is not installed (apt-get install ffmpeg); "
                                                 "Ogg Theora needs nothing more")
                                           : QString();
}

// path with its format suffix replaced by format's (or added).
QString with_suffix(QString path, AnimationFormat format) {
  for (const FormatInfo& f : kFormats)
    if (path.endsWith(f.suffix, Qt::CaseInsensitive)) {
      path.chop(int(qstrlen(f.suffix)));
      break;
    }
  if (path.endsWith(".ogg", Qt::CaseInsensitive)) path.chop(4);
  return path + info(format).suffix;
}

const BranchResults* branch_results(const MainWindow& window, int branch) {
  PipelineController* c = window.controller();
  if (branch < 0 || branch > 1 || (branch == 1 && !c->comparison())) return nullptr;
  const BranchResults& r = c->results(branch);
  return r.result ? &r : nullptr;
}

int animation_frames(const MainWindow& window, int branch) {
  const BranchResults* r = branch_results(window, branch);
  if (!r || r->result->targets.empty()) return 0;
  try {
    return int(result_animation(*r->result, 0).frames.size());
  } catch (const std::exception&) {
    return 0;
  }
}

// One export at a time. Owned by the window (a child): a window closed
// during an export stops it, and the worker is waited for.
class ExportJob : public QObject, public Progress {
 public:
  ExportJob(MainWindow& w, const AnimationExportSettings& s)
      : QObject(&w), window(&w), settings(s) {}
  ~ExportJob() override {
    cancel = true;
    if (worker) {
      worker->wait();
      delete worker;
    }
  }
  // Progress, polled by lib/core's writers on the worker thread.
  void report(const std::string&, double f) override { fraction = f; }
  bool cancelled() const override { return cancel; }

  MainWindow* window;
  AnimationExportSettings settings;
  cagex::vtk::AnimationExportRequest request;
  Animation animation;  // every frame; the request selects its range
  int frames = 0;       // in the range
  std::atomic<bool> cancel{false};
  std::atomic<double> fraction{0.0};
  QThread* worker = nullptr;
  std::string error;  // the worker's
  std::unique_ptr<cagex::vtk::AnimationVideoWriter> video;
  std::optional<cagex::vtk::VideoColouring> colouring;
  QTimer* tick = nullptr;
  QProgressDialog* dialog = nullptr;
  std::function<void(bool)> done;
};

QPointer<ExportJob> g_job;

QString output_name(const AnimationExportSettings& s) { return QDir::toNativeSeparators(s.path); }

void finish_job(bool ok, const QString& message) {
  ExportJob* job = g_job;
  if (!job) return;
  g_job = nullptr;
  if (job->tick) job->tick->stop();
  job->video.reset();  // an unfinished video removes its temporary file
  if (job->dialog) {
    job->dialog->hide();
    job->dialog->deleteLater();
  }
  LogPanel* log = job->window->log_panel();
  if (ok) {
    log->append(0, message);
    job->window->statusBar()->showMessage(message, 8000);
  } else {
    log->append(job->cancel ? 1 : 2, message);
    job->window->statusBar()->showMessage(user_message(message), 8000);
  }
  auto done = std::move(job->done);
  job->deleteLater();
  if (done) done(ok);
}

QString success_message(const ExportJob& job) {
  return QString("export animation: wrote %1 (%2 frames)")
      .arg(output_name(job.settings))
      .arg(job.frames);
}

void video_step() {
  ExportJob* job = g_job;
  if (!job) return;
  if (job->cancel) return finish_job(false, "export animation: cancelled; no file written");
  try {
    if (!job->video) {
      const Animation anim =
          select_frames(job->animation, job->request.first_frame, job->request.last_frame);
      cagex::vtk::VideoOptions options = cagex::vtk::video_options(job->request);
      options.colouring = job->colouring;
      job->video =
          std::make_unique<cagex::vtk::AnimationVideoWriter>(job->request.video, anim, options);
    } else if (!job->video->all_frames_written()) {
      job->video->write_frame();
    } else {
      job->video->finish();
      job->video.reset();
      return finish_job(true, success_message(*job));
    }
  } catch (const std::exception& e) {
    return finish_job(false, QString("export animation: %1").arg(QString::fromLocal8Bit(e.what())));
  }
  if (job->dialog && job->video) {
    job->dialog->setValue(job->video->frames_written());
    job->dialog->setLabelText(QString("Rendering frame %1 of %2")
                                  .arg(std::min(job->video->frames_written() + 1, job->frames))
                                  .arg(job->frames));
  }
}

}  // namespace

const char* animation_format_title(AnimationFormat format) { return info(format).title; }
bool is_video(AnimationFormat f) { return f == AnimationFormat::Ogg || f == AnimationFormat::Mp4; }
bool is_sequence(AnimationFormat f) {
  return f == AnimationFormat::Obj || f == AnimationFormat::Ply;
}

QString animation_unavailable_reason(const MainWindow& window, int branch) {
  PipelineController* c = window.controller();
  if (g_job) return "an animation is being exported";
  if (c->is_running()) return "a run is going";
  if (!branch_results(window, branch))
    return branch == 1 && !c->comparison() ? "branch B exists in comparison mode only"
                                           : "run the pipeline first";
  if (animation_frames(window, branch) == 0)
    return "the result has no animation: set Interpolate > frames above 0 and run";
  return {};
}

cagex::vtk::AnimationExportRequest make_request(const MainWindow& window,
                                                const AnimationExportSettings& s) {
  cagex::vtk::AnimationExportRequest r;
  const std::string path = s.path.toStdString();
  switch (s.format) {
    case AnimationFormat::Glb:
    case AnimationFormat::Gltf:
      r.gltf = path;
      break;
    case AnimationFormat::Ogg:
    case AnimationFormat::Mp4:
      r.video = path;
      break;
    case AnimationFormat::Obj:
    case AnimationFormat::Ply:
      r.meshes = path;
      r.mesh_format = s.format == AnimationFormat::Obj ? "obj" : "ply";
      break;
  }
  r.fps = s.fps;
  r.interpolation = s.step_keys ? "step" : "linear";
  r.width = s.width;
  r.first_frame = s.first_frame;
  r.last_frame = s.last_frame;
  if (is_video(s.format) && s.camera == VideoCameraChoice::CurrentView) {
    // The result view of the branch: what the user looks at.
    RenderView* view =
        window.views()->view(s.branch == 1 ? ViewArea::Comparison : ViewArea::Result);
    vtkCamera* cam = view->camera();
    cagex::vtk::VideoCamera c;
    cam->GetPosition(c.position.data());
    cam->GetFocalPoint(c.focal_point.data());
    cam->GetViewUp(c.view_up.data());
    c.view_angle = cam->GetViewAngle();
    c.parallel = cam->GetParallelProjection() != 0;
    c.parallel_scale = cam->GetParallelScale();
    r.camera = c;
  }
  return r;
}

std::optional<cagex::vtk::VideoColouring> shown_colouring(const MainWindow& window, int branch,
                                                          int first_frame, QString* why) {
  auto say = [&](const QString& text) {
    if (why) *why = text;
    return std::nullopt;
  };
  const ColourMap map = window.views()->colour_map();
  if (map == ColourMap::None) return say("no colour map is shown (toolbar: Colour map)");
  // As the views: the reference is the final pose's answer, not an
  // in-between frame's.
  if (map == ColourMap::ErrorToReference)
    return say(
        "the error to the reference is the final pose's, not drawn on the animation's frames");
  const BranchResults* r = branch_results(window, branch);
  if (!r || r->frames.empty()) return say("no frames");
  PipelineController* c = window.controller();
  // The frames as the result view shows them, with the rest and the
  // reference the views use: the same values, range and table.
  vtkSmartPointer<vtkPolyData> t0 = c->input_mesh(InputSlot::T0),
                               reference = c->input_mesh(InputSlot::Reference);
  std::vector<vtkSmartPointer<vtkPolyData>> frames(
      r->frames.begin() + std::clamp(first_frame, 0, int(r->frames.size())), r->frames.end());
  if (frames.empty()) return say("no frames");
  const Colouring first = colour_mesh(map, frames.front(), t0, reference);
  if (!first.unavailable.isEmpty())
    return say(QString("%1: %2").arg(colour_map_title(map), first.unavailable));
  cagex::vtk::VideoColouring v;
  v.on_faces = first.on_cells;
  // The table make_lookup_table (colour_maps.h) gives the views.
  v.colormap =
      first.colormap.empty() ? (first.diverging ? "cool_warm" : "viridis") : first.colormap;
  v.lo = window.views()->colour_range()[0];
  v.hi = window.views()->colour_range()[1];
  if (!(v.lo < v.hi)) return say(QString("%1: the range is empty").arg(colour_map_title(map)));
  v.bar_title = colour_map_title(map);
  v.scalar_bar = window.views()->scalar_bar();
  v.values = [map, frames, t0, reference](int k) {
    if (k < 0 || k >= int(frames.size())) return std::vector<double>();
    const Colouring col = colour_mesh(map, frames[std::size_t(k)], t0, reference);
    return col.values;
  };
  return v;
}

bool animation_export_running() { return g_job != nullptr; }

void cancel_animation_export() {
  if (g_job) g_job->cancel = true;
}

int animation_export_progress_frames() {
  ExportJob* job = g_job;
  if (!job) return 0;
  if (job->video) return job->video->frames_written();
  return int(job->fraction * job->frames);
}

bool start_animation_export(MainWindow& window, const AnimationExportSettings& settings,
                            std::function<void(bool)> done) {
  LogPanel* log = window.log_panel();
  auto fail = [&](const QString& why) {
    log->append(2, "export animation: " + why);
    window.statusBar()->showMessage(user_message("export animation: " + why), 8000);
    if (done) done(false);
    return false;
  };
  const QString reason = animation_unavailable_reason(window, settings.branch);
  if (!reason.isEmpty()) return fail(reason);
  if (settings.path.isEmpty()) return fail("no output path");
  auto job = std::make_unique<ExportJob>(window, settings);
  try {
    job->animation = result_animation(*branch_results(window, settings.branch)->result, 0);
    job->request = make_request(window, settings);
    cagex::vtk::check_animation_export(job->request, is_video(settings.format));
    job->frames =
        int(select_frames(job->animation, settings.first_frame, settings.last_frame).frames.size());
    if (is_video(settings.format) && settings.colour_map)
      job->colouring = shown_colouring(window, settings.branch, settings.first_frame);
  } catch (const std::exception& e) {
    return fail(QString::fromLocal8Bit(e.what()));
  }
  job->done = std::move(done);
  g_job = job.release();
  ExportJob* j = g_job;

  j->dialog = new QProgressDialog(QString("Exporting %1").arg(output_name(settings)), "Cancel", 0,
                                  j->frames, &window);
  j->dialog->setObjectName("export_animation.progress");
  j->dialog->setWindowTitle("Export animation");
  j->dialog->setWindowModality(Qt::NonModal);  // the window stays usable
  j->dialog->setAutoClose(false);
  j->dialog->setAutoReset(false);
  j->dialog->setMinimumDuration(0);
  j->dialog->setValue(0);
  QObject::connect(j->dialog, &QProgressDialog::canceled, j, [] { cancel_animation_export(); });
  j->dialog->show();
  log->append(0, QString("export animation: writing %1 (%2 frames)")
                     .arg(output_name(settings))
                     .arg(j->frames));

  j->tick = new QTimer(j);
  if (is_video(settings.format)) {
    // Rendering needs the render window, so it happens here on the GUI
    // thread, one frame per turn of the event loop.
    j->tick->setInterval(0);
    QObject::connect(j->tick, &QTimer::timeout, j, [] { video_step(); });
  } else {
    // glTF and meshes: lib/core's writers on a worker thread, polled for
    // progress; cancel is seen between frames.
    j->worker = QThread::create([j] {
      try {
        cagex::vtk::export_animation(j->animation, j->request, j);
      } catch (const std::exception& e) {
        j->error = e.what();
      }
    });
    QObject::connect(
        j->worker, &QThread::finished, j,
        [j] {
          if (g_job != j) return;
          if (j->cancel)
            finish_job(false, "export animation: cancelled; no file written");
          else if (!j->error.empty())
            finish_job(
                false,
                QString("export animation: %1").arg(QString::fromLocal8Bit(j->error.c_str())));
          else
            finish_job(true, success_message(*j));
        },
        Qt::QueuedConnection);
    j->tick->setInterval(50);
    QObject::connect(j->tick, &QTimer::timeout, j, [j] {
      if (j->dialog) j->dialog->setValue(int(j->fraction * j->frames));
    });
    // Started when the event loop comes back: a cancel right after this
    // call is seen before the first frame.
    QTimer::singleShot(0, j, [j] {
      if (j->worker && !j->worker->isRunning() && !j->worker->isFinished()) j->worker->start();
    });
  }
  j->tick->start();
  return true;
}

// ---- The dialog.

AnimationExportDialog::AnimationExportDialog(MainWindow* window)
    : QDialog(window), window_(window) {
  setObjectName("export_animation");
  setWindowTitle("Export animation");
  namespace help = cagex::vtk::export_help;
  auto* column = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  column->addLayout(form);

  format_ = new QComboBox(this);
  format_->setObjectName("export_animation.format");
  for (int f = 0; f < kAnimationFormatCount; ++f)
    format_->addItem(animation_format_title(AnimationFormat(f)));
  if (const QString why = ffmpeg_missing(); !why.isEmpty()) {
    auto* model = qobject_cast<QStandardItemModel*>(format_->model());
    QStandardItem* mp4 = model->item(int(AnimationFormat::Mp4));
    mp4->setFlags(mp4->flags() & ~Qt::ItemIsEnabled);
    mp4->setText("MP4 video (needs ffmpeg, not installed)");
    mp4->setToolTip(why);
  }
  form->addRow("Format", format_);

  auto* path_row = new QHBoxLayout;
  path_ = new QLineEdit(this);
  path_->setObjectName("export_animation.path");
  path_->setMinimumWidth(320);
  browse_ = new QPushButton("Browse...", this);
  browse_->setObjectName("export_animation.browse");
  path_row->addWidget(path_, 1);
  path_row->addWidget(browse_);
  form->addRow("Output", path_row);

  branch_ = new QComboBox(this);
  branch_->setObjectName("export_animation.branch");
  branch_->addItem(QString("A: %1").arg(window->controller()->results(0).label));
  branch_->addItem(QString("B: %1").arg(window->controller()->results(1).label));
  branch_->setToolTip("The result of the comparison's branch A or B (comparison mode only)");
  form->addRow("Branch", branch_);

  auto* range = new QHBoxLayout;
  first_ = new QSpinBox(this);
  first_->setObjectName("export_animation.first");
  first_->setToolTip(
      "First frame exported, numbered from 1 as on the timeline (`cagex export --first-frame` "
      "counts from 0)");
  last_ = new QSpinBox(this);
  last_->setObjectName("export_animation.last");
  last_->setToolTip(QString(help::last_frame) + ", numbered from 1 as on the timeline");
  first_->setRange(1, 1);
  last_->setRange(1, 1);  // at its maximum: update_widgets keeps it at the last frame
  range->addWidget(first_);
  range->addWidget(new QLabel("to", this));
  range->addWidget(last_);
  range->addStretch(1);
  form->addRow("Frames", range);

  fps_ = new QDoubleSpinBox(this);
  fps_->setObjectName("export_animation.fps");
  fps_->setRange(0.1, 1000.0);
  fps_->setDecimals(1);
  fps_->setSuffix(" frames/s");
  fps_->setToolTip(QString(help::fps) +
                   "; the timeline's rate to begin with (`cagex export --fps`: 24)");
  fps_->setValue(window->timeline()->fps() > 0 ? window->timeline()->fps() : 24.0);
  auto* fps_row = new QHBoxLayout;
  fps_row->addWidget(fps_);
  fps_row->addStretch(1);
  form->addRow("Frame rate", fps_row);

  keys_ = new QComboBox(this);
  keys_->setObjectName("export_animation.keys");
  keys_->addItems({"linear (consecutive frames blend)", "step (each frame held)"});
  keys_->setToolTip(help::interpolation);
  form->addRow("glTF keys", keys_);

  auto* size_row = new QHBoxLayout;
  width_ = new QSpinBox(this);
  width_->setObjectName("export_animation.width");
  width_->setRange(16, 7680);
  width_->setSingleStep(2);
  width_->setValue(640);
  width_->setSuffix(" px");
  width_->setToolTip(help::width);
  height_ = new QLabel(this);
  size_row->addWidget(width_);
  size_row->addWidget(height_);
  size_row->addStretch(1);
  form->addRow("Video size", size_row);

  camera_ = new QComboBox(this);
  camera_->setObjectName("export_animation.camera");
  camera_->addItems({"Fixed camera (as cagex export)", "Current view (the result view's camera)"});
  camera_->setCurrentIndex(int(VideoCameraChoice::CurrentView));
  camera_->setToolTip(help::camera);
  form->addRow("Video camera", camera_);

  colours_ = new QCheckBox(this);
  colours_->setObjectName("export_animation.colour_map");
  colours_->setChecked(true);
  form->addRow("Video colours", colours_);

  note_ = new QLabel(this);
  note_->setObjectName("export_animation.note");
  note_->setWordWrap(true);
  note_->setTextFormat(Qt::PlainText);
  column->addWidget(note_);

  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  ok_ = buttons->button(QDialogButtonBox::Ok);
  ok_->setText("Export");
  ok_->setObjectName("export_animation.ok");
  column->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, [this] {
    if (problem().isEmpty()) accept();
  });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(browse_, &QPushButton::clicked, this, &AnimationExportDialog::browse);

  const QString project = window->project_path();
  const QString dir = project.isEmpty() ? QDir::homePath() : QFileInfo(project).absolutePath();
  const QString stem = project.isEmpty() ? QString("animation")
                                         : QFileInfo(project).completeBaseName() + "_animation";
  path_->setText(QDir(dir).filePath(stem + info(AnimationFormat::Glb).suffix));

  connect(format_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int) {
    const AnimationFormat f = AnimationFormat(format_->currentIndex());
    path_->setText(with_suffix(path_->text(), f));
    last_format_ = f;
    update_widgets();
  });
  connect(branch_, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int) { update_widgets(); });
  for (QSpinBox* s : {first_, last_, width_})
    connect(s, QOverload<int>::of(&QSpinBox::valueChanged), this,
            [this](int) { update_widgets(); });
  connect(path_, &QLineEdit::textChanged, this, [this] { update_widgets(); });
  update_widgets();
}

AnimationExportSettings AnimationExportDialog::settings() const {
  AnimationExportSettings s;
  s.format = AnimationFormat(format_->currentIndex());
  s.path = path_->text().trimmed();
  s.branch = branch_->currentIndex();
  s.first_frame = first_->value() - 1;
  s.last_frame = last_->value() - 1;
  s.fps = fps_->value();
  s.width = width_->value();
  s.camera = VideoCameraChoice(camera_->currentIndex());
  s.step_keys = keys_->currentIndex() == 1;
  s.colour_map = colours_->isChecked();
  return s;
}

void AnimationExportDialog::set_settings(const AnimationExportSettings& s) {
  format_->setCurrentIndex(int(s.format));
  path_->setText(s.path);
  branch_->setCurrentIndex(s.branch);
  first_->setValue(s.first_frame + 1);
  last_->setValue(s.last_frame < 0 ? last_->maximum() : s.last_frame + 1);
  fps_->setValue(s.fps);
  width_->setValue(s.width);
  camera_->setCurrentIndex(int(s.camera));
  keys_->setCurrentIndex(s.step_keys ? 1 : 0);
  colours_->setChecked(s.colour_map);
  update_widgets();
}

QString AnimationExportDialog::problem() const {
  const AnimationExportSettings s = settings();
  if (const QString why = animation_unavailable_reason(*window_, s.branch); !why.isEmpty())
    return why;
  if (s.format == AnimationFormat::Mp4 && !ffmpeg_missing().isEmpty()) return ffmpeg_missing();
  if (s.path.isEmpty()) return "choose where to write (Browse...)";
  const QFileInfo out(s.path);
  if (is_sequence(s.format)) {
    if (out.exists() && !out.isDir()) return QString("%1: exists and is not a folder").arg(s.path);
  } else {
    if (out.isDir()) return QString("%1: is a folder; give a file name").arg(s.path);
    const QString ext = "." + out.suffix().toLower();
    const bool ok = s.format == AnimationFormat::Ogg ? ext == ".ogv" || ext == ".ogg"
                                                     : ext == info(s.format).suffix;
    if (!ok)
      return QString("%1: a %2 file ends in %3")
          .arg(out.fileName(), animation_format_title(s.format), info(s.format).suffix);
  }
  if (s.first_frame > s.last_frame) return "the first frame is after the last";
  if (is_video(s.format) && s.width % 2) return "the video width must be even";
  return {};
}

void AnimationExportDialog::update_widgets() {
  const AnimationFormat f = AnimationFormat(format_->currentIndex());
  const bool comparison = window_->controller()->comparison();
  branch_->setEnabled(comparison);
  if (!comparison && branch_->currentIndex() != 0) branch_->setCurrentIndex(0);
  const int n = animation_frames(*window_, branch_->currentIndex());
  const bool was_all = last_->value() == last_->maximum();
  first_->setRange(1, std::max(1, n));
  last_->setRange(1, std::max(1, n));
  if (was_all) last_->setValue(last_->maximum());
  first_->setSuffix(QString(" of %1").arg(n));
  last_->setSuffix(QString(" of %1").arg(n));
  fps_->setEnabled(!is_sequence(f));
  keys_->setEnabled(f == AnimationFormat::Glb || f == AnimationFormat::Gltf);
  width_->setEnabled(is_video(f));
  camera_->setEnabled(is_video(f));
  height_->setText(QString("x %1 px").arg(cagex::vtk::video_height(width_->value())));
  height_->setEnabled(is_video(f));
  QString no_colours;
  const auto colouring =
      shown_colouring(*window_, branch_->currentIndex(), first_->value() - 1, &no_colours);
  colours_->setEnabled(is_video(f) && colouring.has_value());
  colours_->setText(colouring ? QString("%1 burnt in%2")
                                    .arg(QString::fromStdString(colouring->bar_title))
                                    .arg(colouring->scalar_bar ? ", with its scalar bar" : "")
                              : QString("plain shading: %1").arg(no_colours));
  colours_->setToolTip(
      "The colour map the views show, with their range and colours (and the scalar bar when "
      "View > Scalar bar is on), drawn into every frame of the video");
  const QString why = problem();
  ok_->setEnabled(why.isEmpty());
  if (!why.isEmpty()) {
    note_->setText("Cannot export: " + why + ".");
    note_->setStyleSheet("color: #b00020;");
    return;
  }
  note_->setStyleSheet(QString());
  const int frames = std::max(0, last_->value() - first_->value() + 1);
  const BranchResults* r = branch_results(*window_, branch_->currentIndex());
  const int vertices = r && r->t_op ? int(r->t_op->GetNumberOfPoints()) : 0;
  QString what =
      is_sequence(f) ? QString("%1 files frame_0000%2 ... into the folder")
                           .arg(frames)
                           .arg(f == AnimationFormat::Obj ? ".obj" : ".ply")
      : is_video(f)
          ? QString("%1 frames rendered at %2 x %3 px")
                .arg(frames)
                .arg(width_->value())
                .arg(cagex::vtk::video_height(width_->value()))
          : QString("%1 morph targets (one per frame) on %2 vertices").arg(frames).arg(vertices);
  note_->setText(
      is_video(f)
          ? QString("Writes %1, one at a time while the window stays usable; Cancel leaves "
                    "no file. (`cagex export --video` renders the fixed camera, plain shading.)")
                .arg(what)
          : QString("Writes %1: the same bytes as `cagex export` of this project's run, in the "
                    "background; Cancel leaves no file.")
                .arg(what));
}

void AnimationExportDialog::browse() {
  const AnimationFormat f = AnimationFormat(format_->currentIndex());
  QString chosen;
  if (is_sequence(f)) {
    chosen = QFileDialog::getExistingDirectory(this, "Export the frames into",
                                               QFileInfo(path_->text()).absolutePath());
  } else {
    const QString filter = f == AnimationFormat::Glb    ? "glTF binary (*.glb)"
                           : f == AnimationFormat::Gltf ? "glTF (*.gltf)"
                           : f == AnimationFormat::Ogg  ? "Ogg Theora video (*.ogv *.ogg)"
                                                        : "MP4 video (*.mp4)";
    chosen = QFileDialog::getSaveFileName(this, "Export animation", path_->text(), filter);
    if (!chosen.isEmpty() && QFileInfo(chosen).suffix().isEmpty()) chosen = with_suffix(chosen, f);
  }
  if (!chosen.isEmpty()) path_->setText(chosen);
}

// ---- The reaction.

void ExportAnimationReaction::on_triggered() {
  AnimationExportDialog dialog(window_);
  if (dialog.exec() != QDialog::Accepted) return;
  action_->setEnabled(false);
  start_animation_export(*window_, dialog.settings(), [this](bool) { update_enable_state(); });
}

void ExportAnimationReaction::update_enable_state() {
  const QString why = animation_unavailable_reason(*window_, 0);
  action_->setEnabled(why.isEmpty());
  const QString tip = why.isEmpty()
                          ? QString("Write the animation as glTF, a video or a mesh sequence")
                          : QString("Export animation: %1").arg(why);
  action_->setToolTip(tip);
  action_->setStatusTip(tip);
}

}  // namespace cagex::ui
