#include "cagex/ui/pipeline_graph.h"

#include <QGraphicsItem>
#include <QGraphicsScene>
#include <QMouseEvent>
#include <QPainter>

namespace cagex::ui {

class PipelineNodeItem : public QGraphicsItem {
 public:
  // Compact enough that all nine nodes fit the dock at the default window size.
  static constexpr double kWidth = 170, kHeight = 40;
  PipelineNodeItem(StageId stage) : stage_(stage) { setData(0, int(stage)); }
  QRectF boundingRect() const override { return {0, 0, kWidth, kHeight}; }
  void set_status(const NodeStatus& status, bool selected) {
    status_ = status;
    selected_ = selected;
    update();
  }
  QString text() const {
    QString t = QString("%1: %2").arg(stage_name(stage_), to_string(status_.state));
    if (status_.last_seconds >= 0) t += QString(", %1 s").arg(status_.last_seconds, 0, 'f', 3);
    return t;
  }
  void paint(QPainter* p, const QStyleOptionGraphicsItem*, QWidget*) override {
    QColor fill;
    switch (status_.state) {
      case NodeState::Empty: fill = QColor(90, 90, 95); break;
      case NodeState::OutOfDate: fill = QColor(150, 120, 40); break;
      case NodeState::UpToDate: fill = QColor(46, 125, 70); break;
      case NodeState::Running: fill = QColor(40, 95, 160); break;
      case NodeState::Failed: fill = QColor(170, 45, 45); break;
      case NodeState::Warning: fill = QColor(190, 140, 20); break;
    }
    p->setRenderHint(QPainter::Antialiasing);
    p->setPen(QPen(selected_ ? Qt::white : QColor(30, 30, 30), selected_ ? 3 : 1));
    p->setBrush(fill);
    p->drawRoundedRect(boundingRect().adjusted(1, 1, -1, -1), 7, 7);
    if (status_.state == NodeState::Running) {
      p->setPen(Qt::NoPen);
      p->setBrush(QColor(120, 180, 255));
      p->drawRect(QRectF(8, kHeight - 6, (kWidth - 16) * status_.progress, 3));
    }
    p->setPen(Qt::white);
    QFont f = p->font();
    f.setBold(true);
    p->setFont(f);
    p->drawText(QRectF(10, 2, kWidth - 20, 19), Qt::AlignLeft | Qt::AlignVCenter, stage_name(stage_));
    f.setBold(false);
    f.setPointSizeF(f.pointSizeF() * 0.85);
    p->setFont(f);
    QString sub = to_string(status_.state);
    if (status_.last_seconds >= 0) sub += QString("  %1 s").arg(status_.last_seconds, 0, 'f', 3);
    p->drawText(QRectF(10, 19, kWidth - 20, 15), Qt::AlignLeft | Qt::AlignVCenter, sub);
  }

 private:
  StageId stage_;
  NodeStatus status_;
  bool selected_ = false;
};

PipelineGraph::PipelineGraph(const PipelineController* controller, QWidget* parent)
    : QGraphicsView(parent), controller_(controller) {
  auto* scene = new QGraphicsScene(this);
  setScene(scene);
  setRenderHint(QPainter::Antialiasing);
  setBackgroundBrush(QColor(34, 36, 40));
  const double gap = 12;
  for (int s = 0; s < kStageCount; ++s) {
    nodes_[s] = new PipelineNodeItem(stage_at(s));
    nodes_[s]->setPos(0, s * (PipelineNodeItem::kHeight + gap));
    scene->addItem(nodes_[s]);
    if (s > 0) {  // the arrow from the previous stage
      const double x = PipelineNodeItem::kWidth / 2;
      const double y0 = s * (PipelineNodeItem::kHeight + gap) - gap + 2, y1 = y0 + gap - 4;
      QPen pen(QColor(170, 170, 170), 2);
      scene->addLine(x, y0, x, y1, pen);
      QPolygonF head;
      head << QPointF(x - 5, y1 - 7) << QPointF(x + 5, y1 - 7) << QPointF(x, y1);
      scene->addPolygon(head, pen, QColor(170, 170, 170));
    }
  }
  setAlignment(Qt::AlignHCenter | Qt::AlignTop);
  setMinimumWidth(int(PipelineNodeItem::kWidth) + 30);
  for (int s = 0; s < kStageCount; ++s) update_node(stage_at(s));
  connect(controller, &PipelineController::status_changed, this, &PipelineGraph::update_node);
}

void PipelineGraph::update_node(StageId stage) {
  nodes_[int(stage)]->set_status(controller_->status(stage), stage == selected_);
  nodes_[int(stage)]->setToolTip(node_text(stage) + "\n" + controller_->status(stage).message);
}

QString PipelineGraph::node_text(StageId stage) const { return nodes_[int(stage)]->text(); }

QRect PipelineGraph::node_rect(StageId stage) const {
  const PipelineNodeItem* node = nodes_[int(stage)];
  return mapFromScene(node->mapToScene(node->boundingRect())).boundingRect();
}

QSize PipelineGraph::sizeHint() const {
  const QRectF scene_rect = scene()->itemsBoundingRect();
  return {int(scene_rect.width()) + 2 * frameWidth() + 8, int(scene_rect.height()) + 2 * frameWidth() + 8};
}

void PipelineGraph::select(StageId stage) {
  const StageId before = selected_;
  selected_ = stage;
  update_node(before);
  update_node(stage);
  emit stage_selected(stage);
}

void PipelineGraph::mousePressEvent(QMouseEvent* event) {
  for (QGraphicsItem* item : items(event->pos())) {
    const QVariant id = item->data(0);
    if (id.isValid()) {
      select(stage_at(id.toInt()));
      return;
    }
  }
  QGraphicsView::mousePressEvent(event);
}

}  // namespace cagex::ui
