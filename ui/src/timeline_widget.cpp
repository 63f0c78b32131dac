#include "cagex/ui/timeline_widget.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QTimer>
#include <QToolButton>

namespace cagex::ui {

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(4, 2, 4, 2);
  play_ = new QToolButton(this);
  play_->setObjectName("timeline.play");
  play_->setCheckable(true);
  play_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  play_->setToolTip("Play / pause the interpolation (Space)");
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName("timeline.slider");
  loop_ = new QCheckBox("Loop", this);
  loop_->setChecked(true);
  fps_ = new QSpinBox(this);
  fps_->setRange(1, 120);
  fps_->setValue(12);
  fps_->setSuffix(" fps");
  label_ = new QLabel(this);
  row->addWidget(new QLabel("Animation", this));
  row->addWidget(play_);
  row->addWidget(slider_, 1);
  row->addWidget(label_);
  row->addWidget(loop_);
  row->addWidget(fps_);
  timer_ = new QTimer(this);
  connect(timer_, &QTimer::timeout, this, &TimelineWidget::step);
  connect(play_, &QToolButton::toggled, this, &TimelineWidget::set_playing);
  connect(fps_, QOverload<int>::of(&QSpinBox::valueChanged), this,
          [this](int f) { timer_->setInterval(1000 / f); });
  connect(slider_, &QSlider::valueChanged, this, [this](int f) {
    update_label();
    emit frame_changed(f);
  });
  set_frame_count(0);
}

void TimelineWidget::set_frame_count(int count) {
  count_ = count;
  slider_->setRange(0, std::max(0, count - 1));
  slider_->setValue(std::max(0, count - 1));
  setEnabled(count > 1);
  update_label();
}

int TimelineWidget::frame() const { return slider_->value(); }
void TimelineWidget::set_frame(int frame) { slider_->setValue(frame); }
bool TimelineWidget::playing() const { return timer_->isActive(); }
bool TimelineWidget::loop() const { return loop_->isChecked(); }
void TimelineWidget::set_loop(bool on) { loop_->setChecked(on); }
int TimelineWidget::fps() const { return fps_->value(); }
void TimelineWidget::set_fps(int fps) { fps_->setValue(fps); }

void TimelineWidget::set_playing(bool on) {
  if (on && count_ > 1) {
    if (frame() >= count_ - 1) set_frame(0);
    timer_->start(1000 / fps());
  } else {
    timer_->stop();
  }
  play_->blockSignals(true);
  play_->setChecked(timer_->isActive());
  play_->setIcon(style()->standardIcon(timer_->isActive() ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  play_->blockSignals(false);
}

void TimelineWidget::step() {
  if (frame() + 1 < count_) set_frame(frame() + 1);
  else if (loop()) set_frame(0);
  else set_playing(false);
}

void TimelineWidget::update_label() {
  label_->setText(count_ > 0 ? QString("%1 / %2").arg(frame() + 1).arg(count_) : QString("no frames"));
}

}  // namespace cagex::ui
