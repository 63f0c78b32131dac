// File > Export animation... (issue 14) on the real window and the bundled
// example: the glTF and the OBJ sequence are byte-identical to `cagex
// export` of the run of the project the window saved (all frames, and a
// range with step keys); the Ogg video decodes (ffprobe) to the frames and
// size asked for and is not blank; a cancel leaves no file; the action is
// disabled with a reason without an animation; MP4 is disabled without
// ffmpeg; an unwritable path gives one clear message; the shown colour map
// and its scalar bar are burnt into a video. The dialog is grabbed to a PNG
// (CAGEX_DIALOG_SHOT) for a look at the default size, a coloured video
// frame too (CAGEX_VIDEO_FRAME_SHOT).
#include <gtest/gtest.h>
#include <vtkPolyData.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QProcess>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardItemModel>
#include <QStandardPaths>
#include <QTimer>
#include <QtTest/QTest>
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cagex/export/animation_export.h"
#include "cagex/ui/animation_export.h"
#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/reactions.h"
#include "cagex/ui/render_view.h"
#include "cagex/ui/timeline_widget.h"
#include "gui_test_support.h"
#include "test_support.h"

using namespace cagex::ui;
namespace fs = std::filesystem;

namespace {

constexpr int kRunTimeoutMs = 60000;

std::unique_ptr<MainWindow> make_window() {
  MainWindow::Options options;
  options.open_example_on_first_start = false;
  options.auto_run = false;
  options.restore_layout = false;
  auto w = std::make_unique<MainWindow>(options);
  w->resize(1240, 820);
  w->show();
  QApplication::processEvents();
  return w;
}

bool run_example(MainWindow& w) {
  if (!w.open_example(true)) return false;
  return w.controller()->wait_for_run(kRunTimeoutMs) && w.controller()->results(0).result;
}

// Processes events until the export has ended; its done(ok) in *ok.
bool wait_for_export(int msec) {
  QElapsedTimer t;
  t.start();
  while (animation_export_running() && t.elapsed() < msec) QTest::qWait(20);
  return !animation_export_running();
}

struct Exported {
  bool called = false, ok = false;
};

bool export_now(MainWindow& w, const AnimationExportSettings& s) {
  auto result = std::make_shared<Exported>();
  if (!start_animation_export(w, s, [result](bool ok) { *result = {true, ok}; })) return false;
  return wait_for_export(kRunTimeoutMs) && result->called && result->ok;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The JSON chunk of a .glb (glTF 2.0 binary: 12-byte header, then chunks).
nlohmann::json glb_json(const fs::path& p) {
  const std::string b = read_bytes(p);
  if (b.size() < 20 || b.compare(0, 4, "glTF") != 0) return {};
  std::uint32_t length = 0, type = 0;
  std::memcpy(&length, b.data() + 12, 4);
  std::memcpy(&type, b.data() + 16, 4);
  if (type != 0x4E4F534Au || 20 + length > b.size()) return {};
  return nlohmann::json::parse(b.substr(20, length));
}

// Runs a program; its exit code (-1 when it could not start), output in *out.
int run_program(const QString& program, const QStringList& args, QString* out = nullptr) {
  QProcess p;
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(program, args);
  if (!p.waitForStarted(10000)) return -1;
  p.waitForFinished(240000);
  if (out) *out = QString::fromLocal8Bit(p.readAll());
  return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}

QString q(const fs::path& p) { return QString::fromStdString(p.string()); }

// Files and folders in dir whose name starts with '.' (the staging folders).
int hidden_entries(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    n += e.path().filename().string().rfind('.', 0) == 0;
  return n;
}

#define REQUIRE_EXAMPLE()                                                                        \
  if (!QFile::exists(MainWindow::examples_dir() + "/quadruped-rest.obj")) {                      \
    GTEST_SKIP() << "bundled example not found in " << MainWindow::examples_dir().toStdString(); \
  }

// The window's project, run and exported by the command line: `cagex run
// P --out run`, then `cagex export run ARGS`.
class CliRun {
 public:
  CliRun(MainWindow& w, const cagex::test::TempDir& dir) : run_(dir / "run") {
    const fs::path project = dir / "window.json";
    saved_ = SaveProjectReaction::save(w, q(project));
    QString out;
    ran_ = saved_ &&
           run_program(CAGEX_PROGRAM, {"run", q(project), "--out", q(run_), "--quiet"}, &out) == 0;
    log_ = out;
  }
  bool ok() const { return saved_ && ran_; }
  QString log() const { return log_; }
  const fs::path& dir() const { return run_; }
  bool export_(const QStringList& args) {
    QString out;
    const int rc =
        run_program(CAGEX_PROGRAM, QStringList{"export", q(run_), "--quiet"} + args, &out);
    log_ += out;
    return rc == 0;
  }

 private:
  fs::path run_;
  bool saved_ = false, ran_ = false;
  QString log_;
};

}  // namespace

TEST(GuiAnimationExport, DisabledWithAReasonUntilThereIsAnAnimation) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  auto* action = w->findChild<QAction*>("file.export_animation");
  ASSERT_NE(action, nullptr);
  QApplication::processEvents();
  EXPECT_FALSE(action->isEnabled());
  EXPECT_TRUE(action->toolTip().contains("run the pipeline first"))
      << action->toolTip().toStdString();
  // A run without interpolated frames has no animation: said so.
  ASSERT_TRUE(w->open_example(false));
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Interpolate, "interpolation.frames", 0));
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  QApplication::processEvents();
  EXPECT_FALSE(action->isEnabled());
  EXPECT_TRUE(action->toolTip().contains("no animation")) << action->toolTip().toStdString();
  EXPECT_TRUE(action->toolTip().contains("frames")) << action->toolTip().toStdString();
  // With frames it is enabled.
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Interpolate, "interpolation.frames", 6));
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  QApplication::processEvents();
  EXPECT_TRUE(action->isEnabled()) << action->toolTip().toStdString();
}

TEST(GuiAnimationExport, GltfAndObjSequenceEqualCagexExportOfTheSavedProject) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  // Ten frames (T0, eight in between, T_op), so that a range fits inside.
  ASSERT_TRUE(w->open_example(false));
  ASSERT_TRUE(w->controller()->set_parameter(StageId::Interpolate, "interpolation.frames", 8));
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs))
      << w->log_panel()->entries().join("\n").toStdString();
  cagex::test::TempDir dir("gui-anim");
  CliRun cli(*w, dir);
  ASSERT_TRUE(cli.ok()) << cli.log().toStdString();

  const BranchResults& r = w->controller()->results(0);
  const int frames = int(r.frames.size());
  const int vertices = int(w->controller()->input_mesh(InputSlot::T0)->GetNumberOfPoints());
  ASSERT_EQ(frames, 10);

  // Every frame, linear keys: the dialog's defaults.
  AnimationExportDialog dialog(w.get());
  AnimationExportSettings s = dialog.settings();
  EXPECT_EQ(s.format, AnimationFormat::Glb);
  EXPECT_EQ(s.first_frame, 0);
  EXPECT_EQ(s.last_frame, frames - 1);
  EXPECT_FALSE(s.step_keys);
  s.path = q(dir / "window.glb");
  dialog.set_settings(s);
  EXPECT_TRUE(dialog.problem().isEmpty()) << dialog.problem().toStdString();
  ASSERT_TRUE(export_now(*w, dialog.settings()))
      << w->log_panel()->entries().join("\n").toStdString();
  // The dialog starts at the timeline's frame rate.
  EXPECT_EQ(s.fps, double(w->timeline()->fps()));
  const QString fps = QString::number(s.fps);
  ASSERT_TRUE(cli.export_({"--gltf", q(dir / "cli.glb"), "--fps", fps})) << cli.log().toStdString();
  const std::string window_glb = read_bytes(dir / "window.glb"),
                    cli_glb = read_bytes(dir / "cli.glb");
  ASSERT_FALSE(window_glb.empty());
  EXPECT_TRUE(window_glb == cli_glb)
      << "window.glb (" << window_glb.size() << " bytes) differs from cagex export's ("
      << cli_glb.size() << " bytes)";
  // What the core writer makes of the window's frames, and its structure.
  const cagex::Animation anim = cagex::result_animation(*r.result, 0);
  cagex::GltfOptions options;
  options.fps = s.fps;
  cagex::write_gltf(dir / "core.glb", anim, options);
  EXPECT_TRUE(read_bytes(dir / "core.glb") == window_glb);
  const nlohmann::json j = glb_json(dir / "window.glb");
  ASSERT_TRUE(j.is_object());
  const auto& prim = j["meshes"][0]["primitives"][0];
  EXPECT_EQ(int(prim["targets"].size()), frames);
  EXPECT_EQ(j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<int>(),
            vertices);
  EXPECT_EQ(j["animations"][0]["samplers"][0]["interpolation"], "LINEAR");
  EXPECT_EQ(hidden_entries(dir.path()), 0) << "a staging folder was left";

  // A range (timeline frames 3 to 7) with step keys and 12 frames/s, as
  // `cagex export --first-frame 2 --last-frame 6 --key-interpolation step --fps 12`.
  s.path = q(dir / "range.gltf");
  s.format = AnimationFormat::Gltf;
  s.first_frame = 2;
  s.last_frame = 6;
  s.step_keys = true;
  s.fps = 12;
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  ASSERT_TRUE(cli.export_({"--gltf", q(dir / "cli_range.gltf"), "--first-frame", "2",
                           "--last-frame", "6", "--key-interpolation", "step", "--fps", "12"}))
      << cli.log().toStdString();
  EXPECT_TRUE(read_bytes(dir / "range.bin") == read_bytes(dir / "cli_range.bin"));
  const nlohmann::json range = nlohmann::json::parse(read_bytes(dir / "range.gltf"));
  nlohmann::json cli_range = nlohmann::json::parse(read_bytes(dir / "cli_range.gltf"));
  EXPECT_EQ(cli_range["buffers"][0]["uri"], "cli_range.bin");
  cli_range["buffers"][0]["uri"] = "range.bin";  // each .gltf names its own .bin
  EXPECT_EQ(range, cli_range);
  EXPECT_EQ(int(range["meshes"][0]["primitives"][0]["targets"].size()), 5);
  EXPECT_EQ(range["animations"][0]["samplers"][0]["interpolation"], "STEP");

  // The OBJ sequence: the same names and bytes as cagex export --meshes.
  s = dialog.settings();
  s.format = AnimationFormat::Obj;
  s.path = q(dir / "window_obj");
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  ASSERT_TRUE(cli.export_({"--meshes", q(dir / "cli_obj")})) << cli.log().toStdString();
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir / "cli_obj"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(int(names.size()), frames);
  EXPECT_EQ(names.front(), "frame_0000.obj");
  int window_files = 0;
  for (const auto& e : fs::directory_iterator(dir / "window_obj"))
    window_files += e.is_regular_file();
  EXPECT_EQ(window_files, frames);
  for (const std::string& n : names)
    EXPECT_TRUE(read_bytes(dir / "window_obj" / n) == read_bytes(dir / "cli_obj" / n))
        << n << " differs";
  EXPECT_EQ(hidden_entries(dir.path()), 0) << "a staging folder was left";
}

TEST(GuiAnimationExport, OggVideoHasTheFramesAndSizeAndIsNotBlank) {
  REQUIRE_EXAMPLE();
  const QString ffprobe = QStandardPaths::findExecutable("ffprobe"),
                ffmpeg = QStandardPaths::findExecutable("ffmpeg");
  if (ffprobe.isEmpty() || ffmpeg.isEmpty())
    GTEST_SKIP() << "ffprobe/ffmpeg not installed (scripts/install-deps.sh --test-tools): the "
                    "video is not decoded";
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  cagex::test::TempDir dir("gui-ogv");
  const int frames = int(w->controller()->results(0).frames.size());
  AnimationExportSettings s;
  s.format = AnimationFormat::Ogg;
  s.path = q(dir / "anim.ogv");
  s.first_frame = 0;
  s.last_frame = frames - 1;
  s.width = 320;
  s.fps = 12;
  s.camera = VideoCameraChoice::CurrentView;
  // The window keeps processing events while it renders: a timer beside it fires.
  int ticks = 0;
  QTimer side;
  QObject::connect(&side, &QTimer::timeout, [&] { ++ticks; });
  side.start(0);
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  side.stop();
  EXPECT_GT(ticks, frames) << "the event loop was blocked during the export";
  QString info;
  ASSERT_EQ(run_program(ffprobe,
                        {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                         "stream=nb_read_frames,width,height", "-of", "csv=p=0", s.path},
                        &info),
            0)
      << info.toStdString();
  EXPECT_EQ(info.trimmed(), QString("320,240,%1").arg(frames));
  // A middle frame: the model on the white background, not a blank picture.
  const QString gray = q(dir / "mid.gray");
  QString out;
  ASSERT_EQ(run_program(ffmpeg,
                        {"-v", "error", "-y", "-i", s.path, "-vf",
                         QString("select=eq(n\\,%1)").arg(frames / 2), "-frames:v", "1", "-f",
                         "rawvideo", "-pix_fmt", "gray", gray},
                        &out),
            0)
      << out.toStdString();
  if (const QString shot = qEnvironmentVariable("CAGEX_VIEW_FRAME_SHOT"); !shot.isEmpty()) {
    run_program(ffmpeg, {"-v", "error", "-y", "-i", s.path, "-vf",
                         QString("select=eq(n\\,%1)").arg(frames / 2), "-frames:v", "1", shot});
    w->views()->view(ViewArea::Result)->capture().save(shot + ".view.png");
  }
  const std::string pixels = read_bytes(gray.toStdString());
  ASSERT_EQ(int(pixels.size()), 320 * 240);
  int dark = 0;
  for (unsigned char p : pixels) dark += p < 200;
  // The example's mid frame covers 1.7 % of the picture with pixels below
  // 200 (looked at: the creature on white); a blank frame has none.
  EXPECT_GT(dark, 320 * 240 / 100) << "frame " << frames / 2 << " is (nearly) blank: " << dark
                                  << " dark pixels";
  EXPECT_LT(dark, 320 * 240 * 9 / 10);
  EXPECT_EQ(hidden_entries(dir.path()), 0);
}

// Comparison mode: branch B's animation equals `cagex export` of `cagex run
// P --coords gc` (B's coordinates; the comparison's default), A's does not.
TEST(GuiAnimationExport, BranchBEqualsTheCommandLineRunOfItsSettings) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  w->set_comparison(true);
  ASSERT_TRUE(w->run());
  ASSERT_TRUE(w->controller()->wait_for_run(kRunTimeoutMs));
  ASSERT_TRUE(w->controller()->results(1).result);
  ASSERT_EQ(w->controller()->comparison_setting("coords").toString(), "gc");
  cagex::test::TempDir dir("gui-anim-b");
  const fs::path project = dir / "window.json";
  ASSERT_TRUE(SaveProjectReaction::save(*w, q(project)));
  QString out;
  ASSERT_EQ(run_program(CAGEX_PROGRAM,
                        {"run", q(project), "--coords", "gc", "--out", q(dir / "run_b"), "--quiet"},
                        &out),
            0)
      << out.toStdString();
  AnimationExportDialog dialog(w.get());
  auto* branch = dialog.findChild<QComboBox*>("export_animation.branch");
  ASSERT_NE(branch, nullptr);
  EXPECT_TRUE(branch->isEnabled());
  branch->setCurrentIndex(1);
  AnimationExportSettings s = dialog.settings();
  EXPECT_EQ(s.branch, 1);
  s.path = q(dir / "b.glb");
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  s.branch = 0;
  s.path = q(dir / "a.glb");
  ASSERT_TRUE(export_now(*w, s));
  ASSERT_EQ(run_program(CAGEX_PROGRAM,
                        {"export", q(dir / "run_b"), "--gltf", q(dir / "cli_b.glb"), "--fps",
                         QString::number(s.fps), "--quiet"},
                        &out),
            0)
      << out.toStdString();
  const std::string b = read_bytes(dir / "b.glb");
  ASSERT_FALSE(b.empty());
  EXPECT_TRUE(b == read_bytes(dir / "cli_b.glb"))
      << "branch B's glTF differs from cagex export of the GC run";
  EXPECT_FALSE(b == read_bytes(dir / "a.glb")) << "branch A and B exported the same animation";
}

// Pixels of an RGB frame whose channels differ by more than 80: the beige
// model and the white background have none, a colour map many.
int saturated_pixels(const std::string& rgb) {
  int n = 0;
  for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) {
    const int r = (unsigned char)rgb[i], g = (unsigned char)rgb[i + 1],
              b = (unsigned char)rgb[i + 2];
    n += std::max({r, g, b}) - std::min({r, g, b}) > 80;
  }
  return n;
}

TEST(GuiAnimationExport, VideoBurnsInTheShownColourMapAndItsScalarBar) {
  REQUIRE_EXAMPLE();
  const QString ffmpeg = QStandardPaths::findExecutable("ffmpeg");
  if (ffmpeg.isEmpty())
    GTEST_SKIP() << "ffmpeg not installed (scripts/install-deps.sh --test-tools)";
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  cagex::test::TempDir dir("gui-colour");
  const int frames = int(w->controller()->results(0).frames.size());
  AnimationExportSettings s;
  s.format = AnimationFormat::Ogg;
  s.last_frame = frames - 1;
  s.width = 320;
  s.camera = VideoCameraChoice::Fixed;
  auto middle_frame = [&](const QString& video) {
    const QString raw = q(dir / "frame.rgb");
    QString out;
    EXPECT_EQ(run_program(ffmpeg,
                          {"-v", "error", "-y", "-i", video, "-vf",
                           QString("select=eq(n\\,%1)").arg(frames / 2), "-frames:v", "1", "-f",
                           "rawvideo", "-pix_fmt", "rgb24", raw},
                          &out),
              0)
        << out.toStdString();
    return read_bytes(raw.toStdString());
  };
  // Plain shading: no colour map shown.
  w->set_colour_map(ColourMap::None);
  s.path = q(dir / "plain.ogv");
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  const std::string plain = middle_frame(s.path);
  ASSERT_EQ(int(plain.size()), 320 * 240 * 3);
  // Mean curvature with its scalar bar, as the views show it.
  w->set_colour_map(ColourMap::MeanCurvature);
  AnimationExportDialog dialog(w.get());
  auto* colours = dialog.findChild<QCheckBox*>("export_animation.colour_map");
  ASSERT_NE(colours, nullptr);
  auto* format = dialog.findChild<QComboBox*>("export_animation.format");
  format->setCurrentIndex(int(AnimationFormat::Ogg));
  EXPECT_TRUE(colours->isEnabled());
  EXPECT_TRUE(colours->text().contains("Mean curvature")) << colours->text().toStdString();
  EXPECT_TRUE(colours->text().contains("scalar bar")) << colours->text().toStdString();
  // The error to the reference is the final pose's: not offered for the frames.
  w->set_colour_map(ColourMap::ErrorToReference);
  format->setCurrentIndex(int(AnimationFormat::Glb));
  format->setCurrentIndex(int(AnimationFormat::Ogg));
  EXPECT_FALSE(colours->isEnabled());
  EXPECT_TRUE(colours->text().contains("final pose")) << colours->text().toStdString();
  w->set_colour_map(ColourMap::MeanCurvature);
  s.path = q(dir / "mean.ogv");
  ASSERT_TRUE(export_now(*w, s)) << w->log_panel()->entries().join("\n").toStdString();
  const std::string mean = middle_frame(s.path);
  ASSERT_EQ(int(mean.size()), 320 * 240 * 3);
  if (const QString shot = qEnvironmentVariable("CAGEX_VIDEO_FRAME_SHOT"); !shot.isEmpty())
    QImage(reinterpret_cast<const uchar*>(mean.data()), 320, 240, 320 * 3, QImage::Format_RGB888)
        .save(shot);
  const int before = saturated_pixels(plain), after = saturated_pixels(mean);
  EXPECT_LT(before, 320 * 240 / 500) << "the plain video has colours";
  EXPECT_GT(after, 320 * 240 / 50) << "the colour map is not in the video";
  // The scalar bar: saturated pixels in the right fifth of the picture (the
  // model ends before it).
  int bar = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 256; x < 320; ++x) {
      const std::size_t i = 3 * std::size_t(y * 320 + x);
      const int r = (unsigned char)mean[i], g = (unsigned char)mean[i + 1],
                b = (unsigned char)mean[i + 2];
      bar += std::max({r, g, b}) - std::min({r, g, b}) > 80;
    }
  EXPECT_GT(bar, 200) << "no scalar bar at the right";
  // Off: plain shading again, whatever the views show.
  s.colour_map = false;
  s.path = q(dir / "off.ogv");
  ASSERT_TRUE(export_now(*w, s));
  EXPECT_LT(saturated_pixels(middle_frame(s.path)), 320 * 240 / 500);
}

TEST(GuiAnimationExport, CancelLeavesNoFile) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  cagex::test::TempDir dir("gui-cancel");
  const int frames = int(w->controller()->results(0).frames.size());
  // A video, cancelled after its first frames (rendered from the event loop).
  AnimationExportSettings s;
  s.format = AnimationFormat::Ogg;
  s.path = q(dir / "cancelled.ogv");
  s.last_frame = frames - 1;
  s.width = 320;
  auto result = std::make_shared<Exported>();
  ASSERT_TRUE(start_animation_export(*w, s, [result](bool ok) { *result = {true, ok}; }));
  QElapsedTimer t;
  t.start();
  while (animation_export_progress_frames() < 2 && animation_export_running() &&
         t.elapsed() < kRunTimeoutMs)
    QTest::qWait(5);
  ASSERT_TRUE(animation_export_running()) << "the export ended before it could be cancelled";
  EXPECT_LT(animation_export_progress_frames(), frames);
  cancel_animation_export();
  ASSERT_TRUE(wait_for_export(kRunTimeoutMs));
  EXPECT_TRUE(result->called);
  EXPECT_FALSE(result->ok);
  EXPECT_FALSE(fs::exists(dir / "cancelled.ogv"));
  EXPECT_TRUE(w->log_panel()->entries().last().contains("cancelled"))
      << w->log_panel()->entries().last().toStdString();

  // A mesh sequence (worker thread), cancelled before its first frame.
  s.format = AnimationFormat::Ply;
  s.path = q(dir / "cancelled_ply");
  *result = {};
  ASSERT_TRUE(start_animation_export(*w, s, [result](bool ok) { *result = {true, ok}; }));
  cancel_animation_export();
  ASSERT_TRUE(wait_for_export(kRunTimeoutMs));
  EXPECT_TRUE(result->called);
  EXPECT_FALSE(result->ok);
  EXPECT_FALSE(fs::exists(dir / "cancelled_ply"));
  EXPECT_EQ(hidden_entries(dir.path()), 0) << "a staging folder was left";
  // The window exports again after a cancel.
  s.format = AnimationFormat::Glb;
  s.path = q(dir / "after.glb");
  EXPECT_TRUE(export_now(*w, s));
  EXPECT_TRUE(fs::exists(dir / "after.glb"));
}

TEST(GuiAnimationExport, ErrorsAreOneClearMessage) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  cagex::test::TempDir dir("gui-err");
  // A file where the sequence's folder should be.
  std::ofstream(dir / "taken") << "x";
  AnimationExportSettings s;
  s.format = AnimationFormat::Obj;
  s.path = q(dir / "taken");
  AnimationExportDialog dialog(w.get());
  dialog.set_settings(s);
  EXPECT_TRUE(dialog.problem().contains("not a folder")) << dialog.problem().toStdString();
  EXPECT_FALSE(dialog.findChild<QPushButton*>("export_animation.ok")->isEnabled());
  EXPECT_FALSE(export_now(*w, s));
  const QString last = w->log_panel()->entries().last();
  EXPECT_TRUE(last.contains("taken") && last.contains("not a folder")) << last.toStdString();
  EXPECT_FALSE(last.contains("0x") || last.contains(".cpp") || last.contains(".cxx"))
      << last.toStdString();
  // A frame range outside the animation names the range and the count.
  s.format = AnimationFormat::Glb;
  s.path = q(dir / "x.glb");
  s.first_frame = 0;
  s.last_frame = 999;
  EXPECT_FALSE(start_animation_export(*w, s));
  EXPECT_TRUE(w->log_panel()->entries().last().contains("999"))
      << w->log_panel()->entries().last().toStdString();
  EXPECT_FALSE(fs::exists(dir / "x.glb"));
}

TEST(GuiAnimationExport, Mp4IsDisabledWithoutFfmpeg) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  const QByteArray path = qgetenv("PATH");
  qputenv("PATH", "/nonexistent");
  AnimationExportDialog dialog(w.get());
  qputenv("PATH", path);
  auto* format = dialog.findChild<QComboBox*>("export_animation.format");
  ASSERT_NE(format, nullptr);
  auto* model = qobject_cast<QStandardItemModel*>(format->model());
  QStandardItem* mp4 = model->item(int(AnimationFormat::Mp4));
  EXPECT_FALSE(mp4->flags() & Qt::ItemIsEnabled);
  EXPECT_TRUE(mp4->toolTip().contains("ffmpeg")) << mp4->toolTip().toStdString();
  EXPECT_TRUE(mp4->text().contains("not installed")) << mp4->text().toStdString();
  EXPECT_TRUE(model->item(int(AnimationFormat::Ogg))->flags() & Qt::ItemIsEnabled);
}

TEST(GuiAnimationExport, DialogFitsTheDefaultWindow) {
  REQUIRE_EXAMPLE();
  auto w = make_window();
  ASSERT_TRUE(run_example(*w));
  AnimationExportDialog dialog(w.get());
  dialog.show();
  QApplication::processEvents();
  EXPECT_LE(dialog.width(), w->width());
  EXPECT_LE(dialog.height(), w->height());
  // Every label and field shows its whole text.
  for (QLabel* label : dialog.findChildren<QLabel*>())
    if (!label->wordWrap()) {
      EXPECT_GE(label->width(), label->sizeHint().width()) << label->text().toStdString();
    }
  for (QComboBox* box : dialog.findChildren<QComboBox*>())
    EXPECT_GE(box->width(), box->sizeHint().width()) << box->objectName().toStdString();
  auto* note = dialog.findChild<QLabel*>("export_animation.note");
  ASSERT_NE(note, nullptr);
  EXPECT_TRUE(note->text().contains("morph targets")) << note->text().toStdString();
  // Choosing a format gives the path its extension (a folder for a sequence).
  auto* format = dialog.findChild<QComboBox*>("export_animation.format");
  for (AnimationFormat f : {AnimationFormat::Ogg, AnimationFormat::Obj}) {
    format->setCurrentIndex(int(f));
    const QString text = dialog.findChild<QLineEdit*>("export_animation.path")->text();
    EXPECT_TRUE(f == AnimationFormat::Ogg ? text.endsWith(".ogv") : text.endsWith("_obj"))
        << text.toStdString();
  }
  const QString shot = qEnvironmentVariable("CAGEX_DIALOG_SHOT");
  if (!shot.isEmpty()) {
    // The video rows on, with the shown colour map: every row enabled.
    w->set_colour_map(ColourMap::MeanCurvature);
    format->setCurrentIndex(int(AnimationFormat::Ogg));
    QApplication::processEvents();
    EXPECT_TRUE(dialog.grab().save(shot));
  }
}

