// Video of an animation: one off-screen render window, one actor whose
// points change per frame, a fixed camera; frames go to vtkOggTheoraWriter
// (.ogv) or to ffmpeg's standard input as raw RGB (.mp4).
#include "cagex/vtk/animation_video.h"

#include <unistd.h>
#include <sys/wait.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkImageData.h>
#include <vtkLookupTable.h>
#include <vtkOggTheoraWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkPolyDataNormals.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkPointData.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <system_error>

#include "cagex/export/staged_files.h"
#include "cagex/mesh/error.h"
#include "cagex/vtk/colormap.h"
#include "cagex/vtk/convert.h"
#include "cagex/vtk/render.h"

namespace cagex::vtk {

namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool is_ogg(const fs::path& p) { return lower_extension(p) == ".ogv" || lower_extension(p) == ".ogg"; }

// ffmpeg reading raw RGB frames from its standard input (no shell: the path
// is passed as one argument).
class FfmpegPipe {
 public:
  FfmpegPipe(const fs::path& ffmpeg, const fs::path& out, int width, int height, double fps) : out_(out) {
    int fds[2];
    if (::pipe(fds) != 0) throw Error(ErrorKind::IoError, out.string() + ": cannot start ffmpeg (pipe)");
    const std::string size = std::to_string(width) + "x" + std::to_string(height), rate = std::to_string(fps);
    pid_ = ::fork();
    if (pid_ < 0) throw Error(ErrorKind::IoError, out.string() + ": cannot start ffmpeg (fork)");
    if (pid_ == 0) {
      ::dup2(fds[0], 0);
      ::close(fds[0]);
      ::close(fds[1]);
      // VTK's images are bottom-up: vflip. yuv420p for every player.
      ::execl(ffmpeg.c_str(), "ffmpeg", "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s",
              size.c_str(), "-r", rate.c_str(), "-i", "-", "-vf", "vflip", "-c:v", "libx264", "-pix_fmt", "yuv420p",
              out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fds[0]);
    pipe_ = ::fdopen(fds[1], "wb");
    // An ffmpeg that stops early must give a write error, not kill us.
    old_sigpipe_ = std::signal(SIGPIPE, SIG_IGN);
  }
  ~FfmpegPipe() {
    if (pid_ > 0) finish(false);
    std::signal(SIGPIPE, old_sigpipe_);
  }
  void write(const unsigned char* data, std::size_t bytes) {
    if (!pipe_ || std::fwrite(data, 1, bytes, pipe_) != bytes)
      throw Error(ErrorKind::IoError, out_.string() + ": ffmpeg stopped reading frames");
  }
  void finish(bool check = true) {
    if (pipe_) std::fclose(pipe_);
    pipe_ = nullptr;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (check && !(WIFEXITED(status) && WEXITSTATUS(status) == 0))
      throw Error(ErrorKind::IoError, out_.string() + ": ffmpeg failed (exit status " +
                                          std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }

 private:
  fs::path out_;
  pid_t pid_ = -1;
  std::FILE* pipe_ = nullptr;
  void (*old_sigpipe_)(int) = SIG_DFL;
};

}  // namespace

fs::path find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / "ffmpeg";
    if (end > begin && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    begin = end + 1;
  }
  return {};
}

void check_video_path(const fs::path& path) {
  const std::string e = lower_extension(path);
  if (!is_ogg(path) && e != ".mp4")
    throw Error(ErrorKind::InvalidArgument,
                path.string() + ": a video is written as .ogv (Ogg Theora, VTK) or .mp4 (through ffmpeg)");
  if (e == ".mp4" && find_ffmpeg().empty())
    throw Error(ErrorKind::Unavailable, path.string() +
                                            ": MP4 is written through the ffmpeg program, which is not installed "
                                            "(apt-get install ffmpeg); .ogv needs nothing more");
}

struct AnimationVideoWriter::Impl {
  fs::path path;
  std::unique_ptr<StagedFiles> staged;
  fs::path tmp;  // where the encoder writes
  Animation anim;
  VideoOptions options;
  bool ogg = true;
  int written = 0;
  bool finished = false;
  vtkSmartPointer<vtkPolyData> mesh;
  vtkSmartPointer<vtkRenderWindow> window;
  vtkSmartPointer<vtkWindowToImageFilter> grab;
  vtkSmartPointer<vtkOggTheoraWriter> theora;
  std::unique_ptr<FfmpegPipe> ffmpeg;
  bool theora_started = false;
  vtkSmartPointer<vtkDoubleArray> scalars;  // the colouring's values of the frame

  ~Impl() {
    // Not finished: stop the encoder; the staged file goes with staged.
    if (theora && theora_started && !finished) theora->End();
    ffmpeg.reset();
    if (window) window->Finalize();
  }
};

AnimationVideoWriter::AnimationVideoWriter(const fs::path& path, const Animation& anim, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  check_video_path(path);
  if (anim.frames.empty()) throw Error(ErrorKind::InvalidArgument, path.string() + ": the animation has no frames");
  if (options.width < 16 || options.height < 16 || options.width % 2 || options.height % 2)
    throw Error(ErrorKind::InvalidArgument, path.string() + ": the video size must be even and at least 16 pixels");
  if (!(options.fps > 0) || !std::isfinite(options.fps))
    throw Error(ErrorKind::InvalidArgument, path.string() + ": the frame rate must be positive");
  for (std::size_t k = 0; k < anim.frames.size(); ++k)
    if (anim.frames[k].rows() != anim.rest.num_vertices())
      throw Error(ErrorKind::InvalidArgument, path.string() + ": frame " + std::to_string(k) + " has " +
                                                  std::to_string(anim.frames[k].rows()) + " vertices, the rest mesh " +
                                                  std::to_string(anim.rest.num_vertices()));
  require_display();
  Impl& m = *impl_;
  m.path = path;
  m.anim = anim;
  m.options = options;

  m.mesh = to_polydata(anim.rest);
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(m.mesh);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(normals->GetOutputPort());
  mapper->ScalarVisibilityOff();
  vtkSmartPointer<vtkScalarBarActor> bar;
  if (options.colouring) {
    const VideoColouring& c = *options.colouring;
    if (!c.values || !(c.lo < c.hi))
      throw Error(ErrorKind::InvalidArgument, path.string() + ": a colour map needs its values and a range lo < hi");
    vtkSmartPointer<vtkLookupTable> lut = make_lookup_table(c.colormap, c.lo, c.hi);
    m.scalars = vtkSmartPointer<vtkDoubleArray>::New();
    m.scalars->SetName("colour_map");
    m.scalars->SetNumberOfTuples(c.on_faces ? m.mesh->GetNumberOfCells() : m.mesh->GetNumberOfPoints());
    m.scalars->Fill(0.0);
    if (c.on_faces) m.mesh->GetCellData()->SetScalars(m.scalars);
    else m.mesh->GetPointData()->SetScalars(m.scalars);
    mapper->ScalarVisibilityOn();
    mapper->SetScalarModeToDefault();
    mapper->SetColorModeToMapScalars();
    mapper->SetLookupTable(lut);
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetInterpolateScalarsBeforeMapping(!c.on_faces);
    if (c.scalar_bar) {
      // At the right, sized in pixels of the video (the window's bar is
      // sized in points; a video has no DPI).
      bar = vtkSmartPointer<vtkScalarBarActor>::New();
      bar->SetLookupTable(lut);
      // Two lines when long ("Mean" / "curvature"), as the window does: the
      // title is centred over the narrow bar and would leave the picture.
      std::string title = c.bar_title;
      if (title.size() > 10) {
        std::size_t best = std::string::npos;
        for (std::size_t i = 0; i < title.size(); ++i)
          if (title[i] == ' ' && (best == std::string::npos ||
                                  std::abs(double(i) - title.size() / 2.0) < std::abs(double(best) - title.size() / 2.0)))
            best = i;
        if (best != std::string::npos) title[best] = '\n';
      }
      bar->SetTitle(title.c_str());
      bar->SetNumberOfLabels(lut->GetNumberOfTableValues() == 2 ? 2 : 5);  // folded faces: 0 and 1
      bar->SetLabelFormat("%-#6.3g");
      bar->UnconstrainedFontSizeOn();
      const int font = std::max(8, options.height / 34);
      for (vtkTextProperty* t : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
        t->SetColor(0.1, 0.1, 0.1);
        t->SetFontSize(font);
        t->ShadowOff();
        t->BoldOff();
        t->ItalicOff();
      }
      bar->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
      bar->GetPositionCoordinate()->SetValue(0.84, 0.1);
      bar->SetWidth(0.12);
      bar->SetHeight(0.78);
      bar->SetBarRatio(0.3);
    }
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  vtkProperty* prop = actor->GetProperty();
  prop->SetInterpolationToPhong();
  prop->SetColor(options.color[0], options.color[1], options.color[2]);
  prop->SetSpecular(0.15);
  prop->SetSpecularPower(20.0);
  if (options.edges) {
    prop->EdgeVisibilityOn();
    prop->SetEdgeColor(0.15, 0.15, 0.15);
  }

  // One camera for every frame (the animation moves inside a still
  // picture): the given one, else the rest mesh's principal view fit to the
  // bounds of all frames.
  double bounds[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const Eigen::MatrixX3d& X : anim.frames)
    for (int c = 0; c < 3; ++c) {
      bounds[2 * c] = std::min(bounds[2 * c], X.col(c).minCoeff());
      bounds[2 * c + 1] = std::max(bounds[2 * c + 1], X.col(c).maxCoeff());
    }
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->TwoSidedLightingOn();
  renderer->AddActor(actor);
  if (bar) renderer->AddActor2D(bar);
  if (options.camera) {
    const VideoCamera& c = *options.camera;
    auto camera = vtkSmartPointer<vtkCamera>::New();
    camera->SetPosition(c.position.data());
    camera->SetFocalPoint(c.focal_point.data());
    camera->SetViewUp(c.view_up.data());
    camera->SetViewAngle(c.view_angle);
    camera->SetParallelProjection(c.parallel);
    camera->SetParallelScale(c.parallel_scale);
    renderer->SetActiveCamera(camera);
  } else {
    const ViewFrame frame = principal_view(anim.rest.V);
    auto camera = make_camera(frame, options.azimuth, options.elevation);
    renderer->SetActiveCamera(camera);
    renderer->ResetCamera(bounds);
    camera->Zoom(0.95);
  }
  renderer->ResetCameraClippingRange(bounds);
  m.window = vtkSmartPointer<vtkRenderWindow>::New();
  m.window->SetOffScreenRendering(1);
  m.window->SetMultiSamples(0);
  m.window->SetSize(options.width, options.height);
  m.window->AddRenderer(renderer);
  m.grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  m.grab->SetInput(m.window);
  m.grab->SetInputBufferTypeToRGB();
  m.grab->ReadFrontBufferOff();

  // Under a temporary name beside path (the extension kept: ffmpeg picks
  // the container by it), renamed into place by finish().
  m.staged = std::make_unique<StagedFiles>(path.has_parent_path() ? path.parent_path() : fs::path("."),
                                           StagedFiles::Where::Inside, path.filename().string());
  m.tmp = m.staged->path(path.filename().string());
  m.ogg = is_ogg(path);
  if (m.ogg) {
    m.theora = vtkSmartPointer<vtkOggTheoraWriter>::New();
    m.theora->SetInputConnection(m.grab->GetOutputPort());
    m.theora->SetFileName(m.tmp.c_str());
    m.theora->SetRate(std::max(1, static_cast<int>(std::lround(options.fps))));
    m.theora->SetQuality(2);  // the best of 0..2
    m.theora->SetSubsampling(0);
  } else {
    m.ffmpeg = std::make_unique<FfmpegPipe>(find_ffmpeg(), m.tmp, options.width, options.height, options.fps);
  }
}

AnimationVideoWriter::~AnimationVideoWriter() = default;

int AnimationVideoWriter::frame_count() const { return static_cast<int>(impl_->anim.frames.size()); }
int AnimationVideoWriter::frames_written() const { return impl_->written; }

void AnimationVideoWriter::write_frame() {
  Impl& m = *impl_;
  if (m.finished || m.written >= frame_count())
    throw Error(ErrorKind::InvalidArgument, m.path.string() + ": every frame is written already");
  const int k = m.written;
  const Eigen::MatrixX3d& X = m.anim.frames[static_cast<std::size_t>(k)];
  vtkPoints* points = m.mesh->GetPoints();
  for (Eigen::Index v = 0; v < X.rows(); ++v) points->SetPoint(v, X(v, 0), X(v, 1), X(v, 2));
  points->Modified();
  if (m.scalars) {
    const std::vector<double> values = m.options.colouring->values(k);
    if (static_cast<vtkIdType>(values.size()) != m.scalars->GetNumberOfTuples())
      throw Error(ErrorKind::InvalidArgument, m.path.string() + ": the colour map of frame " + std::to_string(k) +
                                                  " has " + std::to_string(values.size()) + " values, the mesh " +
                                                  std::to_string(m.scalars->GetNumberOfTuples()) +
                                                  (m.options.colouring->on_faces ? " faces" : " vertices"));
    for (vtkIdType i = 0; i < m.scalars->GetNumberOfTuples(); ++i) m.scalars->SetValue(i, values[std::size_t(i)]);
    m.scalars->Modified();
  }
  m.mesh->Modified();
  m.window->Render();
  m.grab->Modified();
  m.grab->Update();
  if (m.ogg) {
    if (!m.theora_started) {
      m.theora->Start();
      m.theora_started = true;
    }
    m.theora->Write();
    if (m.theora->GetError())
      throw Error(ErrorKind::IoError, m.path.string() + ": the Ogg Theora writer failed at frame " + std::to_string(k));
  } else {
    vtkImageData* image = m.grab->GetOutput();
    auto* rgb = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
    if (!rgb || rgb->GetNumberOfComponents() != 3)
      throw Error(ErrorKind::IoError, m.path.string() + ": the rendered frame is not RGB");
    m.ffmpeg->write(rgb->GetPointer(0), static_cast<std::size_t>(rgb->GetNumberOfValues()));
  }
  ++m.written;
}

void AnimationVideoWriter::finish() {
  Impl& m = *impl_;
  if (m.finished) return;
  if (m.written != frame_count())
    throw Error(ErrorKind::InvalidArgument, m.path.string() + ": " + std::to_string(m.written) + " of " +
                                                std::to_string(frame_count()) + " frames written");
  if (m.ogg) m.theora->End();
  else m.ffmpeg->finish();
  m.finished = true;
  m.window->Finalize();
  std::error_code ec;
  if (!fs::exists(m.tmp, ec) || fs::file_size(m.tmp, ec) == 0)
    throw Error(ErrorKind::IoError, m.path.string() + ": the video was not written");
  m.staged->commit({m.path.filename().string()});
}

void write_animation_video(const fs::path& path, const Animation& anim, const VideoOptions& options,
                           Progress* progress) {
  AnimationVideoWriter writer(path, anim, options);
  while (!writer.all_frames_written()) {
    check_cancelled(progress, "video");
    report(progress, "video", static_cast<double>(writer.frames_written()) / writer.frame_count());
    writer.write_frame();
  }
  check_cancelled(progress, "video");
  writer.finish();
  report(progress, "video", 1.0);
}

}  // namespace cagex::vtk
