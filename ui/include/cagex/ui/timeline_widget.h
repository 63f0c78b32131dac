// The timeline under the views: scrub the interpolated frames, play / pause,
// loop, frame rate.
#pragma once

#include <QWidget>

class QCheckBox;
class QLabel;
class QSlider;
class QSpinBox;
class QTimer;
class QToolButton;

namespace cagex::ui {

class TimelineWidget : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineWidget(QWidget* parent = nullptr);
  void set_frame_count(int count);
  int frame_count() const { return count_; }
  int frame() const;
  void set_frame(int frame);
  bool playing() const;
  void set_playing(bool on);
  bool loop() const;
  void set_loop(bool on);
  int fps() const;
  void set_fps(int fps);

 signals:
  void frame_changed(int frame);

 private:
  void step();
  void update_label();
  QSlider* slider_ = nullptr;
  QToolButton* play_ = nullptr;
  QCheckBox* loop_ = nullptr;
  QSpinBox* fps_ = nullptr;
  QLabel* label_ = nullptr;
  QTimer* timer_ = nullptr;
  int count_ = 0;
};

}  // namespace cagex::ui
