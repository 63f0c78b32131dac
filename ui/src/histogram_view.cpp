#include "cagex/ui/histogram_view.h"

#include <QHBoxLayout>
#include <QLabel>

#include <QVTKOpenGLNativeWidget.h>
#include <vtkAxis.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPlot.h>
#include <vtkRenderer.h>
#include <vtkTable.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <array>

namespace cagex::ui {

namespace {
// Okabe-Ito blue and orange, as the report's runs.
constexpr std::array<std::array<unsigned char, 3>, 2> kBranchColours = {{{0, 114, 178}, {230, 159, 0}}};
}  // namespace

HistogramView::HistogramView(QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(0, 0, 0, 0);
  widget_ = new QVTKOpenGLNativeWidget(this);
  widget_->setObjectName("metrics.histogram");
  widget_->setMinimumSize(240, 90);
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  widget_->setRenderWindow(window);
  view_ = vtkSmartPointer<vtkContextView>::New();
  view_->SetRenderWindow(window);
  view_->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  chart_ = vtkSmartPointer<vtkChartXY>::New();
  view_->GetScene()->AddItem(chart_);
  chart_->SetShowLegend(false);  // the summary beside it names the branches in their colours
  chart_->GetAxis(vtkAxis::LEFT)->SetTitle("count");
  for (int a : {vtkAxis::LEFT, vtkAxis::BOTTOM}) {
    chart_->GetAxis(a)->GetLabelProperties()->SetFontSize(10);
    chart_->GetAxis(a)->GetTitleProperties()->SetFontSize(10);
  }
  chart_->GetTitleProperties()->SetFontSize(11);
  row->addWidget(widget_, 2);
  summary_ = new QLabel(this);
  summary_->setObjectName("metrics.histogram_summary");
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
  summary_->setWordWrap(true);
  row->addWidget(summary_, 1);
  set_data(QString(), {0, 1}, {});
}

void HistogramView::set_data(const QString& title, ScalarRange range, const std::vector<Series>& series) {
  counts_.clear();
  stats_.clear();
  chart_->ClearPlots();
  const bool empty = series.empty() || !(range.max > range.min);
  chart_->SetTitle(empty ? "Histogram: choose a colour map (and run)" : title.toStdString());
  if (empty) {
    summary_->clear();
    render_if_shown();
    return;
  }
  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = vtkSmartPointer<vtkDoubleArray>::New();
  x->SetName("value");
  x->SetNumberOfTuples(kBins);
  const double width = (range.max - range.min) / kBins;
  for (int b = 0; b < kBins; ++b) x->SetValue(b, range.min + (b + 0.5) * width);
  table->AddColumn(x);
  QStringList lines;
  for (std::size_t s = 0; s < series.size(); ++s) {
    counts_.push_back(histogram_counts(series[s].values, range, kBins));
    stats_.push_back(value_stats(series[s].values));
    auto c = vtkSmartPointer<vtkDoubleArray>::New();
    c->SetName(series[s].label.toStdString().c_str());
    c->SetNumberOfTuples(kBins);
    for (int b = 0; b < kBins; ++b) c->SetValue(b, counts_.back()[b]);
    table->AddColumn(c);
    const ValueStats& st = stats_.back();
    const auto& colour = kBranchColours[s % kBranchColours.size()];
    lines << QString("<span style=\"color:#%1%2%3\">&#9632;</span> <b>%4</b>: mean %5, median %6, "
                     "95th percentile %7, max %8")
                 .arg(colour[0], 2, 16, QChar('0'))
                 .arg(colour[1], 2, 16, QChar('0'))
                 .arg(colour[2], 2, 16, QChar('0'))
                 .arg(series[s].label.toHtmlEscaped())
                 .arg(st.mean, 0, 'g', 4)
                 .arg(st.median, 0, 'g', 4)
                 .arg(st.p95, 0, 'g', 4)
                 .arg(st.max, 0, 'g', 4);
  }
  chart_->SetBarWidthFraction(series.size() > 1 ? 0.9f : 0.95f);
  for (std::size_t s = 0; s < series.size(); ++s) {
    vtkPlot* bar = chart_->AddPlot(vtkChart::BAR);
    bar->SetInputData(table, 0, static_cast<vtkIdType>(s + 1));
    const auto& c = kBranchColours[s % kBranchColours.size()];
    bar->SetColor(c[0], c[1], c[2], 255);
    bar->SetLabel(series[s].label.toStdString());
  }
  vtkAxis* bottom = chart_->GetAxis(vtkAxis::BOTTOM);
  bottom->SetBehavior(vtkAxis::FIXED);
  bottom->SetRange(range.min, range.max);
  bottom->SetTitle(title.toStdString());
  summary_->setText(lines.join("<br><br>"));
  render_if_shown();
}

void HistogramView::render_if_shown() {
  // A hidden chart (its dock behind the Log's tab) is drawn when it is shown
  // (the widget paints itself then): each refresh of the views drew it on
  // the GUI thread before.
  if (widget_->isVisible()) widget_->renderWindow()->Render();
}

QString HistogramView::summary() const { return summary_->text(); }

}  // namespace cagex::ui
