// File > Export animation... (issue 14): the target's animation as glTF
// (.glb / .gltf), a video (Ogg Theora, MP4 through ffmpeg) or a mesh
// sequence (OBJ, PLY), in the background with progress and cancel. The
// request, the checks and the writers are the command line's
// (cagex/vtk/animation_export_request.h): the window writes the same files
// as `cagex export` of the run the window's project makes.
#pragma once

#include <QDialog>
#include <QString>
#include <functional>

#include "cagex/vtk/animation_export_request.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;

namespace cagex::ui {

class MainWindow;

enum class AnimationFormat { Glb, Gltf, Ogg, Mp4, Obj, Ply };
constexpr int kAnimationFormatCount = 6;
const char* animation_format_title(AnimationFormat format);  // "glTF binary (.glb)", ...
bool is_video(AnimationFormat format);
bool is_sequence(AnimationFormat format);  // one file per frame into a folder

enum class VideoCameraChoice { Fixed, CurrentView };

// What the dialog asks for, in the window's terms: frames are 0-based here
// (the dialog shows them 1-based, as the timeline does).
struct AnimationExportSettings {
  AnimationFormat format = AnimationFormat::Glb;
  QString path;                          // a file; a folder for the sequences
  int branch = 0;                        // comparison mode: 0 = A, 1 = B
  int first_frame = 0, last_frame = -1;  // -1: the last
  double fps = 24.0;
  int width = 640;  // video; the height is 3/4 of it
  VideoCameraChoice camera = VideoCameraChoice::CurrentView;
  bool step_keys = false;  // glTF: step instead of linear
  // Video: the colour map the views show (its range, table and scalar
  // bar) burnt in; ignored when none is shown.
  bool colour_map = true;
};

// Why the window cannot export an animation now (no results, no frames:
// interpolation.frames is 0, a run going, an export going), or empty.
QString animation_unavailable_reason(const MainWindow& window, int branch = 0);

// The request lib/vtk's export_animation takes for these settings (the
// current view's camera read from the window's result view).
cagex::vtk::AnimationExportRequest make_request(const MainWindow& window,
                                                const AnimationExportSettings& settings);

// The colour map the views show, for a video of branch's frames from
// first_frame on (the values function takes the k-th of them):
// per frame the values of the result view's map (colour_mesh), the views'
// shared range and table, the scalar bar when it is shown. Empty when no
// map is shown (or it cannot be shown); why in *why then.
std::optional<cagex::vtk::VideoColouring> shown_colouring(const MainWindow& window, int branch,
                                                          int first_frame, QString* why = nullptr);

// Starts an export of the window's current results: glTF and meshes on a
// worker thread, a video frame by frame from the event loop (it renders);
// a progress dialog with Cancel; done(ok) when it has ended (ok false for
// an error or a cancel, which leave no file). The worker starts once the
// event loop comes back, so cancel() right after start() always cancels.
// Returns false (and logs why) when it cannot start.
bool start_animation_export(MainWindow& window, const AnimationExportSettings& settings,
                            std::function<void(bool)> done = {});
bool animation_export_running();
void cancel_animation_export();
// Frames written so far by the running export (a video: rendered frames).
int animation_export_progress_frames();

class AnimationExportDialog : public QDialog {
  Q_OBJECT
 public:
  explicit AnimationExportDialog(MainWindow* window);
  AnimationExportSettings settings() const;
  void set_settings(const AnimationExportSettings& settings);
  // Empty when the settings can be exported, else why not (shown in the dialog).
  QString problem() const;

 private:
  void update_widgets();
  void browse();
  MainWindow* window_;
  QComboBox* format_ = nullptr;
  QLineEdit* path_ = nullptr;
  QPushButton* browse_ = nullptr;
  QComboBox* branch_ = nullptr;
  QSpinBox* first_ = nullptr;
  QSpinBox* last_ = nullptr;
  QDoubleSpinBox* fps_ = nullptr;
  QSpinBox* width_ = nullptr;
  QLabel* height_ = nullptr;
  QComboBox* camera_ = nullptr;
  QComboBox* keys_ = nullptr;
  QCheckBox* colours_ = nullptr;
  QLabel* note_ = nullptr;
  QPushButton* ok_ = nullptr;
  AnimationFormat last_format_ = AnimationFormat::Glb;
};

}  // namespace cagex::ui
