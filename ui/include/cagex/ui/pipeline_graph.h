// The visual pipeline: a node graph (QGraphicsView) of the stages
// Inputs -> Align -> Cage -> Coordinates -> Fit -> Transfer -> Refine -> Optimise ->
// Interpolate. Each node shows its state (colour and text), the progress of
// a running stage and its last run time; a click selects it.
#pragma once

#include <QGraphicsView>

#include <array>

#include "cagex/ui/pipeline_controller.h"

namespace cagex::ui {

class PipelineNodeItem;

class PipelineGraph : public QGraphicsView {
  Q_OBJECT
 public:
  explicit PipelineGraph(const PipelineController* controller, QWidget* parent = nullptr);
  void select(StageId stage);
  StageId selected() const { return selected_; }
  // The text a node shows (state, time), for tests and tooltips.
  QString node_text(StageId stage) const;
  // A node's box in viewport coordinates (inside viewport()->rect() when it
  // is visible without scrolling).
  QRect node_rect(StageId stage) const;
  QSize sizeHint() const override;

 signals:
  void stage_selected(cagex::ui::StageId stage);

 public slots:
  void update_node(cagex::ui::StageId stage);

 protected:
  void mousePressEvent(QMouseEvent* event) override;

 private:
  const PipelineController* controller_;
  std::array<PipelineNodeItem*, kStageCount> nodes_{};
  StageId selected_ = StageId::Inputs;
};

}  // namespace cagex::ui
