#include "cagex/ui/metrics_panel.h"

#include <QApplication>
#include <QClipboard>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QPushButton>
#include <QSaveFile>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <functional>
#include <set>

#include "cagex/pipeline/project.h"
#include "cagex/ui/pipeline_controller.h"

namespace cagex::ui {

std::vector<std::pair<std::string, nlohmann::json>> flatten_metrics(const nlohmann::json& metrics) {
  std::vector<std::pair<std::string, nlohmann::json>> rows;
  std::function<void(const nlohmann::json&, const std::string&)> walk = [&](const nlohmann::json& v,
                                                                           const std::string& key) {
    if (v.is_object()) {
      for (auto it = v.begin(); it != v.end(); ++it) {
        if (key.empty() && (it.key() == "params" || it.key() == "run" || it.key() == "outputs")) continue;
        walk(it.value(), key.empty() ? it.key() : key + "." + it.key());
      }
    } else if (v.is_array()) {
      if (v.size() > 4) return;
      for (std::size_t i = 0; i < v.size(); ++i) walk(v[i], key + "[" + std::to_string(i) + "]");
    } else if (!v.is_null()) {
      rows.emplace_back(key, v);
    }
  };
  walk(metrics, "");
  return rows;
}

namespace {

QString shown(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? "yes" : "no";
  if (v.is_number_integer()) return QString::number(v.get<long long>());
  if (v.is_number()) return QString::number(v.get<double>(), 'g', 6);
  if (v.is_string()) return QString::fromStdString(v.get<std::string>());
  return QString::fromStdString(v.dump());
}

QString exact(const nlohmann::json& v) {
  if (v.is_number_float()) return QString::number(v.get<double>(), 'g', 17);
  return shown(v);
}

// Keys whose smaller value is the better one.
bool lower_is_better(const std::string& key) {
  // The errors to the reference: "targets[0].reference_optimized.rms", ...
  auto ends_with = [&](const std::string& tail) {
    return key.size() >= tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0;
  };
  if (key.find("reference") != std::string::npos &&
      (ends_with(".rms") || ends_with(".max") || ends_with(".rms_offset_removed")))
    return true;
  for (const char* word : {"error", "residual", "inverted", "outside", "self_intersections", "seconds",
                           "detail_loss", "deviation", "mismatch"})
    if (key.find(word) != std::string::npos) return true;
  return false;
}

QString csv_field(QString s) {
  if (s.contains(',') || s.contains('"') || s.contains('\n')) s = '"' + s.replace("\"", "\"\"") + '"';
  return s;
}

}  // namespace

MetricsPanel::MetricsPanel(const PipelineController* controller, QWidget* parent)
    : QWidget(parent), controller_(controller) {
  auto* column = new QVBoxLayout(this);
  column->setContentsMargins(2, 2, 2, 2);
  table_ = new QTableWidget(this);
  table_->setObjectName("metrics.table");
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->setSelectionMode(QAbstractItemView::ExtendedSelection);
  table_->setAlternatingRowColors(true);
  column->addWidget(table_);
  auto* buttons = new QHBoxLayout;
  auto* copy = new QPushButton("Copy", this);
  copy->setObjectName("metrics.copy");
  copy->setToolTip("Copy the selected rows (or all) as tab-separated text");
  connect(copy, &QPushButton::clicked, this, &MetricsPanel::copy_to_clipboard);
  buttons->addWidget(copy);
  buttons->addStretch();
  column->addLayout(buttons);
  connect(controller, &PipelineController::results_changed, this, &MetricsPanel::refresh);
  refresh();
}

nlohmann::json MetricsPanel::branch_metrics(int branch) const {
  const BranchResults& r = controller_->results(branch);
  // Made on the run's worker thread (BranchResults::metrics).
  if (!r.result || !r.metrics) return nullptr;
  return *r.metrics;
}

void MetricsPanel::refresh() {
  const int branches = controller_->comparison() && controller_->results(1).result ? 2 : 1;
  std::vector<std::vector<std::pair<std::string, nlohmann::json>>> columns;
  for (int b = 0; b < branches; ++b) columns.push_back(flatten_metrics(branch_metrics(b)));
  // The keys in A's order, then any only B has.
  std::vector<std::string> keys;
  std::set<std::string> seen;
  for (const auto& c : columns)
    for (const auto& [k, v] : c)
      if (seen.insert(k).second) keys.push_back(k);
  table_->clear();
  table_->setColumnCount(1 + branches);
  QStringList headers{"metric"};
  for (int b = 0; b < branches; ++b)
    headers << (branches == 1 ? QString("value")
                              : QString("%1: %2").arg(b == 0 ? "A" : "B", controller_->results(b).label));
  table_->setHorizontalHeaderLabels(headers);
  table_->setRowCount(int(keys.size()));
  for (int row = 0; row < int(keys.size()); ++row) {
    table_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(keys[row])));
    std::vector<const nlohmann::json*> values(branches, nullptr);
    for (int b = 0; b < branches; ++b)
      for (const auto& [k, v] : columns[b])
        if (k == keys[row]) values[b] = &v;
    for (int b = 0; b < branches; ++b) {
      auto* item = new QTableWidgetItem(values[b] ? shown(*values[b]) : QString());
      if (values[b]) {
        item->setData(Qt::UserRole, exact(*values[b]));
        item->setToolTip(exact(*values[b]));
      }
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
      table_->setItem(row, 1 + b, item);
    }
    // The better of two numbers, where lower is better.
    if (branches == 2 && values[0] && values[1] && values[0]->is_number() && values[1]->is_number() &&
        lower_is_better(keys[row])) {
      const double a = values[0]->get<double>(), b = values[1]->get<double>();
      if (a != b && std::isfinite(a) && std::isfinite(b)) {
        QTableWidgetItem* better = table_->item(row, a < b ? 1 : 2);
        QFont f = better->font();
        f.setBold(true);
        better->setFont(f);
        better->setBackground(QColor(60, 140, 80, 90));
        better->setData(Qt::UserRole + 1, true);
        better->setToolTip(better->toolTip() + " (better)");
      }
    }
  }
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
}

QString MetricsPanel::to_csv() const {
  QStringList lines;
  QStringList header;
  for (int c = 0; c < table_->columnCount(); ++c) header << csv_field(table_->horizontalHeaderItem(c)->text());
  lines << header.join(',');
  for (int r = 0; r < table_->rowCount(); ++r) {
    QStringList fields;
    for (int c = 0; c < table_->columnCount(); ++c) {
      const QTableWidgetItem* item = table_->item(r, c);
      fields << csv_field(!item ? QString() : c == 0 ? item->text() : item->data(Qt::UserRole).toString());
    }
    lines << fields.join(',');
  }
  return lines.join('\n') + '\n';
}

bool MetricsPanel::export_csv(const QString& path, QString* error) const {
  QSaveFile out(path);
  if (!out.open(QIODevice::WriteOnly) || out.write(to_csv().toUtf8()) < 0 || !out.commit()) {
    if (error) *error = out.errorString();
    return false;
  }
  return true;
}

void MetricsPanel::copy_to_clipboard() const {
  std::set<int> rows;
  for (const QTableWidgetItem* item : table_->selectedItems()) rows.insert(item->row());
  if (rows.empty())
    for (int r = 0; r < table_->rowCount(); ++r) rows.insert(r);
  QStringList lines;
  QStringList header;
  for (int c = 0; c < table_->columnCount(); ++c) header << table_->horizontalHeaderItem(c)->text();
  lines << header.join('\t');
  for (int r : rows) {
    QStringList fields;
    for (int c = 0; c < table_->columnCount(); ++c) {
      const QTableWidgetItem* item = table_->item(r, c);
      fields << (!item ? QString() : c == 0 ? item->text() : item->data(Qt::UserRole).toString());
    }
    lines << fields.join('\t');
  }
  QApplication::clipboard()->setText(lines.join('\n') + '\n');
}

}  // namespace cagex::ui
