// The histogram of the colour map shown on the result views, one bar series
// per branch over the views' shared colour range (VTK's charts, as the
// report's histograms), with each branch's mean, median, 95th percentile and
// max beside it. In the Metrics dock.
#pragma once

#include <QString>
#include <QWidget>

#include <Eigen/Core>
#include <vector>

#include <vtkSmartPointer.h>

#include "cagex/quality/quality.h"

class QLabel;
class QVTKOpenGLNativeWidget;
class vtkChartXY;
class vtkContextView;

namespace cagex::ui {

class HistogramView : public QWidget {
  Q_OBJECT
 public:
  static constexpr int kBins = 40;
  struct Series {
    QString label;           // "A: MVC, joint cage"
    Eigen::VectorXd values;  // the map's values on that branch's shown mesh
  };
  explicit HistogramView(QWidget* parent = nullptr);
  // No series (or an empty range): the view says there is nothing to show.
  void set_data(const QString& title, ScalarRange range, const std::vector<Series>& series);
  int series_count() const { return int(counts_.size()); }
  const std::vector<double>& counts(int series) const { return counts_[series]; }
  const ValueStats& stats(int series) const { return stats_[series]; }
  QString summary() const;  // the text beside the chart
  QVTKOpenGLNativeWidget* chart_widget() const { return widget_; }

 private:
  void render_if_shown();
  QVTKOpenGLNativeWidget* widget_ = nullptr;
  QLabel* summary_ = nullptr;
  vtkSmartPointer<vtkContextView> view_;
  vtkSmartPointer<vtkChartXY> chart_;
  std::vector<std::vector<double>> counts_;
  std::vector<ValueStats> stats_;
};

}  // namespace cagex::ui
