// The Metrics dock: every number of the run's metrics.json (lib/core's
// metrics_json, the file `cagex run` and the window's export write) for
// branch A and, in comparison mode, branch B side by side; the better of two
// values is marked where lower is better (errors, residuals, folded faces,
// points outside, self-intersections, times). Copy (the selection, or all)
// as tab-separated text; export as CSV.
#pragma once

#include <QString>
#include <QWidget>

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

class QTableWidget;

namespace cagex::ui {

class PipelineController;

// metrics.json flattened to (key, value) rows: objects by their dotted keys,
// short arrays (at most 4 entries) by index ("energy[0]"); longer arrays
// (curves, matrices), "params", "run" and "outputs" are left out.
std::vector<std::pair<std::string, nlohmann::json>> flatten_metrics(const nlohmann::json& metrics);

class MetricsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MetricsPanel(const PipelineController* controller, QWidget* parent = nullptr);
  QTableWidget* table() const { return table_; }
  // The metrics.json of a branch's last result (null when there is none).
  nlohmann::json branch_metrics(int branch) const;
  // Rows as shown; numbers at full precision.
  QString to_csv() const;
  bool export_csv(const QString& path, QString* error = nullptr) const;
  void copy_to_clipboard() const;

 public slots:
  void refresh();

 private:
  const PipelineController* controller_;
  QTableWidget* table_ = nullptr;
};

}  // namespace cagex::ui
