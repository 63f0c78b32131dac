// The Study panel (study_panel.h): `cagex study` on the window's project, in
// the background, and its ranking as a sortable table.
#include "cagex/ui/study_panel.h"

#include <QCheckBox>
#include <QColor>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QLineEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <memory>

#include "cagex/ui/log_panel.h"
#include "cagex/ui/main_window.h"
#include "cagex/ui/reactions.h"

namespace cagex::ui {

namespace {

// A table cell that sorts numbers as numbers.
class NumberItem : public QTableWidgetItem {
 public:
  explicit NumberItem(double v) : QTableWidgetItem(QString::number(v, 'g', 4)) { setData(Qt::UserRole, v); }
  bool operator<(const QTableWidgetItem& other) const override {
    return data(Qt::UserRole).toDouble() < other.data(Qt::UserRole).toDouble();
  }
};

const char* kColumns[] = {"Rank",          "Coordinates",  "Cage",         "Regulariser",
                          "Weight",        "Cage vertices", "CV residual", "Error (offset removed)",
                          "Distortion",    "Folded faces", "Cage self-intersections", "Outside"};

}  // namespace

StudyPanel::StudyPanel(MainWindow* window) : QWidget(window), window_(window) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  coords_ = new QLineEdit("mvc,gc", this);
  cages_ = new QLineEdit("box,joint:20,joint:40", this);
  regularizers_ = new QLineEdit("linear,smoothness", this);
  weights_ = new QLineEdit("0.1", this);
  folder_ = new QLineEdit(QDir::temp().filePath("cage-explorer-study"), this);
  transfer_only_ = new QCheckBox("Transfer stages only (no refinement, detail optimisation or path)", this);
  transfer_only_->setChecked(true);
  coords_->setObjectName("study.coords");
  cages_->setObjectName("study.cages");
  regularizers_->setObjectName("study.regularizers");
  weights_->setObjectName("study.weights");
  folder_->setObjectName("study.folder");
  coords_->setToolTip("mvc, gc, hc (comma-separated)");
  cages_->setToolTip("box, icosahedron, sphere42, sphere162, joint, custom; joint:N / custom:N with N vertices");
  regularizers_->setToolTip("linear, affine, tikhonov, smoothness, none");
  weights_->setToolTip("regularisation weights mu (0: none)");
  form->addRow("Coordinates", coords_);
  form->addRow("Cages", cages_);
  form->addRow("Regularisers", regularizers_);
  form->addRow("Weights", weights_);
  form->addRow("Folder", folder_);
  form->addRow(transfer_only_);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton("Run study", this);
  cancel_ = new QPushButton("Cancel", this);
  progress_ = new QProgressBar(this);
  progress_->setRange(0, 100);
  buttons->addWidget(run_);
  buttons->addWidget(cancel_);
  buttons->addWidget(progress_, 1);
  layout->addLayout(buttons);
  correction_ = new QLabel(this);
  correction_->setObjectName("study.correction");
  correction_->setWordWrap(true);
  correction_->hide();
  layout->addWidget(correction_);
  recommendation_ = new QLabel(this);
  recommendation_->setWordWrap(true);
  recommendation_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(recommendation_);
  table_ = new QTableWidget(0, static_cast<int>(std::size(kColumns)), this);
  table_->setObjectName("study.table");
  QStringList headers;
  for (const char* c : kColumns) headers << c;
  table_->setHorizontalHeaderLabels(headers);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->setToolTip("Click a header to sort; click a row to load that configuration into the views");
  layout->addWidget(table_, 1);
  connect(run_, &QPushButton::clicked, this, [this] { start(folder_->text()); });
  connect(cancel_, &QPushButton::clicked, this, &StudyPanel::cancel);
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) { load_row(row); });
  update_buttons();
}

int StudyPanel::rows() const { return table_->rowCount(); }

QString StudyPanel::correction_note() const {
  const PipelineController* c = window_->controller();
  const std::size_t n = c->cage_correction().size();
  if (n == 0) return {};
  const PipelineParams p = c->params(0);
  QString cage = QString(cagex::to_string(p.cage.kind));
  if (p.cage.kind == CageKind::Joint || p.cage.kind == CageKind::Custom) cage += QString(":%1").arg(p.cage.vertex_budget);
  if (p.cage.kind == CageKind::File) cage = "cage file";
  return QString("The cage correction (%1 vertices moved) was made on the window's %2 cage: the configurations with "
                 "that cage run with it (\"edited\" in the Cage column), the others without it.")
      .arg(n)
      .arg(cage);
}

void StudyPanel::update_buttons() {
  run_->setEnabled(!running());
  cancel_->setEnabled(running());
  progress_->setVisible(running());
}

bool StudyPanel::start(const QString& folder, std::function<void(bool)> done) {
  LogPanel* log = window_->log_panel();
  auto fail = [&](const QString& why) {
    log->append(2, "study: " + why);
    if (done) done(false);
    return false;
  };
  if (running()) return fail("a study is running already");
  if (!window_->controller()->inputs_complete()) return fail("S0, S1 and T0 are needed");
  const QString program = cagex_program();
  if (program.isEmpty()) return fail("the command line program cagex was not found beside the window's or on PATH");
  QDir dir(folder);
  if (!dir.mkpath(".")) return fail(folder + ": cannot create the folder");
  const QString base = dir.filePath("base.json");
  if (!SaveProjectReaction::save(*window_, base)) return fail("the current project could not be saved");
  study_dir_ = dir.filePath("study");
  if (QFileInfo(study_dir_).exists() && !QFileInfo(study_dir_ + "/study.json").exists())
    return fail(study_dir_ + ": exists and is not an earlier study's folder");
  QStringList args{"study", base, "--out", study_dir_, "--json-progress", "--quiet"};
  args << "--coords" << coords_->text().simplified().remove(' ') << "--cage" << cages_->text().simplified().remove(' ')
       << "--regularizer" << regularizers_->text().simplified().remove(' ') << "--regularize"
       << weights_->text().simplified().remove(' ');
  if (transfer_only_->isChecked()) args << "--no-refine" << "--no-optimize" << "--frames" << "0";
  process_ = new QProcess(this);
  process_->setProcessChannelMode(QProcess::SeparateChannels);
  process_->setReadChannel(QProcess::StandardError);
  auto last_error = std::make_shared<QString>();
  connect(process_, &QProcess::readyReadStandardError, this, [this, last_error] {
    while (process_->canReadLine()) {
      const QByteArray line = process_->readLine().trimmed();
      const QJsonDocument j = QJsonDocument::fromJson(line);
      if (j.isObject()) progress_->setValue(static_cast<int>(100 * j.object().value("fraction").toDouble()));
      else if (!line.isEmpty()) *last_error = QString::fromLocal8Bit(line);
    }
  });
  connect(process_, qOverload<int, QProcess::ExitStatus>(&QProcess::finished), this,
          [this, log, last_error, done](int code, QProcess::ExitStatus status) {
            // Exit 3 with a study.json (cagex study removes an earlier one
            // first): the study finished, some configurations failed; they are
            // in the table, ranked last.
            const bool partial = status == QProcess::NormalExit && code == 3 &&
                                 QFileInfo::exists(study_dir_ + "/study.json");
            const bool ok = (status == QProcess::NormalExit && code == 0) || partial;
            process_->deleteLater();
            process_ = nullptr;
            update_buttons();
            if (ok) {
              fill_table();
              // Show the ranking (the panel shares its dock area with the log).
              if (auto* dock = qobject_cast<QDockWidget*>(parentWidget())) dock->raise();
              if (partial) log->append(1, "study: " + *last_error);
              log->append(0, "study: " + recommendation_->text());
            } else {
              log->append(2, "study: " + (last_error->isEmpty() ? QString("cagex study stopped") : *last_error));
            }
            if (done) done(ok);
          });
  log->append(0, "study: " + program + " " + args.join(' '));
  const QString note = correction_note();
  correction_->setText(note);
  correction_->setVisible(!note.isEmpty());
  if (!note.isEmpty()) log->append(1, "study: " + note);
  progress_->setValue(0);
  table_->setRowCount(0);
  recommendation_->clear();
  process_->start(program, args);
  update_buttons();
  return true;
}

void StudyPanel::cancel() {
  if (!process_) return;
  window_->log_panel()->append(1, "study: cancelled (the run folders written so far stay in " + study_dir_ + ")");
  process_->kill();
}

void StudyPanel::fill_table() {
  QFile f(study_dir_ + "/study.json");
  if (!f.open(QIODevice::ReadOnly)) return;
  const QJsonObject j = QJsonDocument::fromJson(f.readAll()).object();
  recommendation_->setText(j.value("recommendation").toString());
  const QJsonArray configs = j.value("configurations").toArray();
  table_->setSortingEnabled(false);
  table_->setRowCount(configs.size());
  for (int r = 0; r < configs.size(); ++r) {
    const QJsonObject c = configs[r].toObject();
    auto text = [&](int col, const char* key) {
      auto* item = new QTableWidgetItem(c.value(key).toString());
      table_->setItem(r, col, item);
      return item;
    };
    auto number = [&](int col, const char* key) {
      const QJsonValue v = c.value(key);
      table_->setItem(r, col, v.isDouble() ? new NumberItem(v.toDouble()) : new QTableWidgetItem("—"));
    };
    number(0, "rank");
    text(1, "coords")->setData(Qt::UserRole + 1, c.value("name").toString());
    QTableWidgetItem* cage = text(2, "cage");
    if (c.value("cage_correction").toBool()) {
      cage->setText(cage->text() + " (edited)");
      cage->setToolTip("Run with the window's cage correction (it was made on this cage)");
    }
    text(3, "regularizer");
    number(4, "regularize");
    number(5, "cage_vertices");
    if (c.value("status").toString() == "failed") {
      // The error in the residual's cell (and its tooltip); the measures are "—".
      for (int col = 5; col < table_->columnCount(); ++col) table_->setItem(r, col, new QTableWidgetItem("—"));
      auto* item = new QTableWidgetItem("failed");
      item->setToolTip(c.value("error").toString());
      item->setForeground(QColor(155, 28, 28));
      table_->setItem(r, 6, item);
      continue;
    }
    number(6, "cv_residual_relative");
    number(7, "error_rms_offset_removed");
    number(8, "conformal_distortion_mean");
    number(9, "inverted_faces");
    number(10, "deformed_cage_self_intersections");
    number(11, "outside_points");
  }
  table_->setSortingEnabled(true);
  table_->sortByColumn(0, Qt::AscendingOrder);
  table_->resizeColumnsToContents();
}

bool StudyPanel::load_row(int row) {
  if (row < 0 || row >= table_->rowCount() || !table_->item(row, 1)) return false;
  const QString name = table_->item(row, 1)->data(Qt::UserRole + 1).toString();
  const QString project = study_dir_ + "/projects/" + name + ".json";
  window_->log_panel()->append(0, "study: loading " + name + " (" + project + ")");
  return OpenProjectReaction::open(*window_, project);
}

}  // namespace cagex::ui
