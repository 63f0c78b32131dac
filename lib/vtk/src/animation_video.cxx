// Video of an animation: one off-screen render window, one actor whose
// points change per frame, a fixed camera; frames go to vtkOggTheoraWriter
// (.ogv) or to ffmpeg's standard input as raw RGB (.mp4).
#include "cagex/vtk/animation_video.h"

#include <unistd.h>
#include <sys/wait.h>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkImageData.h>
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

#include "cagex/mesh/error.h"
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

void write_animation_video(const fs::path& path, const Animation& anim, const VideoOptions& options) {
  check_video_path(path);
  if (anim.frames.empty()) throw Error(ErrorKind::InvalidArgument, path.string() + ": the animation has no frames");
  if (options.width < 16 || options.height < 16 || options.width % 2 || options.height % 2)
    throw Error(ErrorKind::InvalidArgument, path.string() + ": the video size must be even and at least 16 pixels");
  for (std::size_t k = 0; k < anim.frames.size(); ++k)
    if (anim.frames[k].rows() != anim.rest.num_vertices())
      throw Error(ErrorKind::InvalidArgument, path.string() + ": frame " + std::to_string(k) + " has " +
                                                  std::to_string(anim.frames[k].rows()) + " vertices, the rest mesh " +
                                                  std::to_string(anim.rest.num_vertices()));
  require_display();

  vtkSmartPointer<vtkPolyData> mesh = to_polydata(anim.rest);
  auto normals = vtkSmartPointer<vtkPolyDataNormals>::New();
  normals->SetInputData(mesh);
  normals->SplittingOff();
  normals->ConsistencyOff();
  normals->ComputePointNormalsOn();
  normals->ComputeCellNormalsOff();
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(normals->GetOutputPort());
  mapper->ScalarVisibilityOff();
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

  // One camera for every frame: the rest mesh's principal view, fit to the
  // bounds of all frames (the animation moves inside a still picture).
  double bounds[6] = {1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (const Eigen::MatrixX3d& X : anim.frames)
    for (int c = 0; c < 3; ++c) {
      bounds[2 * c] = std::min(bounds[2 * c], X.col(c).minCoeff());
      bounds[2 * c + 1] = std::max(bounds[2 * c + 1], X.col(c).maxCoeff());
    }
  const ViewFrame frame = principal_view(anim.rest.V);
  auto camera = make_camera(frame, options.azimuth, options.elevation);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->SetBackground(1.0, 1.0, 1.0);
  renderer->SetActiveCamera(camera);
  renderer->TwoSidedLightingOn();
  renderer->AddActor(actor);
  renderer->ResetCamera(bounds);
  camera->Zoom(0.95);
  renderer->ResetCameraClippingRange(bounds);
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetMultiSamples(0);
  window->SetSize(options.width, options.height);
  window->AddRenderer(renderer);
  auto grab = vtkSmartPointer<vtkWindowToImageFilter>::New();
  grab->SetInput(window);
  grab->SetInputBufferTypeToRGB();
  grab->ReadFrontBufferOff();

  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  const bool ogg = is_ogg(path);
  vtkSmartPointer<vtkOggTheoraWriter> theora;
  std::unique_ptr<FfmpegPipe> ffmpeg;
  if (ogg) {
    theora = vtkSmartPointer<vtkOggTheoraWriter>::New();
    theora->SetInputConnection(grab->GetOutputPort());
    theora->SetFileName(path.c_str());
    theora->SetRate(std::max(1, static_cast<int>(std::lround(options.fps))));
    theora->SetQuality(2);  // the best of 0..2
    theora->SetSubsampling(0);
  } else {
    ffmpeg = std::make_unique<FfmpegPipe>(find_ffmpeg(), path, options.width, options.height, options.fps);
  }
  vtkPoints* points = mesh->GetPoints();
  for (std::size_t k = 0; k < anim.frames.size(); ++k) {
    const Eigen::MatrixX3d& X = anim.frames[k];
    for (Eigen::Index v = 0; v < X.rows(); ++v) points->SetPoint(v, X(v, 0), X(v, 1), X(v, 2));
    points->Modified();
    mesh->Modified();
    window->Render();
    grab->Modified();
    grab->Update();
    if (ogg) {
      if (k == 0) theora->Start();
      theora->Write();
      if (theora->GetError())
        throw Error(ErrorKind::IoError, path.string() + ": the Ogg Theora writer failed at frame " + std::to_string(k));
    } else {
      vtkImageData* image = grab->GetOutput();
      auto* rgb = vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetScalars());
      if (!rgb || rgb->GetNumberOfComponents() != 3)
        throw Error(ErrorKind::IoError, path.string() + ": the rendered frame is not RGB");
      ffmpeg->write(rgb->GetPointer(0), static_cast<std::size_t>(rgb->GetNumberOfValues()));
    }
  }
  if (ogg) theora->End();
  else ffmpeg->finish();
  window->Finalize();
  if (!fs::exists(path, ec) || fs::file_size(path, ec) == 0)
    throw Error(ErrorKind::IoError, path.string() + ": the video was not written");
}

}  // namespace cagex::vtk
