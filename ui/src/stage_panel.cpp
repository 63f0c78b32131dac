#include "cagex/ui/stage_panel.h"

#include "cagex/ui/edit_history.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>

#include <vtkCellArray.h>
#include <vtkPolyData.h>
#include <QFileDialog>
#include <QFileInfo>

namespace cagex::ui {

StagePanel::StagePanel(PipelineController* controller, StageId stage, QWidget* parent)
    : QWidget(parent), controller_(controller), stage_(stage) {
  auto* outer = new QVBoxLayout(this);
  auto* heading = new QLabel(QString("<b>%1</b>").arg(stage_name(stage)), this);
  outer->addWidget(heading);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  outer->addWidget(status_);
  auto* form = new QFormLayout;
  form->setRowWrapPolicy(QFormLayout::WrapLongRows);  // a narrow dock puts long labels above their field
  outer->addLayout(form);
  for (const ParameterSpec& spec : controller->parameters(stage)) {
    QWidget* editor = nullptr;
    const QString key = spec.key;
    switch (spec.kind) {
      case ParameterSpec::Double: {
        auto* box = new QDoubleSpinBox(this);
        box->setRange(spec.minimum, spec.maximum);
        box->setDecimals(4);
        box->setSingleStep(spec.step > 0 ? spec.step : (spec.maximum - spec.minimum) / 100.0);
        connect(box, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
                [this, key](double v) { edited(key, v); });
        editor = box;
        break;
      }
      case ParameterSpec::Int: {
        auto* box = new QSpinBox(this);
        box->setRange(int(spec.minimum), int(spec.maximum));
        connect(box, QOverload<int>::of(&QSpinBox::valueChanged), this,
                [this, key](int v) { edited(key, v); });
        editor = box;
        break;
      }
      case ParameterSpec::Choice: {
        auto* box = new QComboBox(this);
        box->addItems(spec.choices);
        box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
        box->setMinimumContentsLength(8);
        connect(box, &QComboBox::currentTextChanged, this,
                [this, key](const QString& v) { edited(key, v); });
        editor = box;
        break;
      }
      case ParameterSpec::Bool: {
        auto* box = new QCheckBox(this);
        connect(box, &QCheckBox::toggled, this, [this, key](bool v) { edited(key, v); });
        editor = box;
        break;
      }
      case ParameterSpec::Path: {
        auto* line = new QLineEdit(this);
        connect(line, &QLineEdit::editingFinished, this,
                [this, key, line] { edited(key, line->text()); });
        editor = line;
        if (spec.is_file) {
          // The field and a browse button; the field stays the editor.
          auto* row = new QWidget(this);
          auto* h = new QHBoxLayout(row);
          h->setContentsMargins(0, 0, 0, 0);
          line->setParent(row);
          h->addWidget(line, 1);
          auto* browse = new QToolButton(row);
          browse->setText("...");
          browse->setObjectName(QString("%1.%2.browse").arg(stage_key(stage), key));
          browse->setToolTip("Choose the file");
          connect(browse, &QToolButton::clicked, this, [this, key, line, label = spec.label] {
            const QString path = QFileDialog::getOpenFileName(
                this, label, QFileInfo(line->text()).absolutePath(),
                "Cage or mesh files (*.obj *.off *.ply *.stl *.om *.vtp);;All files (*)");
            if (path.isEmpty()) return;
            line->setText(path);
            edited(key, path);
          });
          h->addWidget(browse);
          line->setToolTip(spec.tooltip);
          line->setObjectName(QString("%1.%2").arg(stage_key(stage), key));
          form->addRow(spec.label, row);
          editors_[key] = editor;
          continue;
        }
        break;
      }
    }
    editor->setToolTip(spec.tooltip);
    editor->setObjectName(QString("%1.%2").arg(stage_key(stage), key));
    form->addRow(spec.label, editor);
    editors_[key] = editor;
  }
  if (stage == StageId::Inputs) {
    // The loaded files: path, counts and face types of each.
    inputs_ = new QLabel(this);
    inputs_->setObjectName("inputs.files");
    inputs_->setWordWrap(true);
    inputs_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    inputs_->setTextFormat(Qt::RichText);
    outer->addWidget(inputs_);
    connect(controller, &PipelineController::inputs_changed, this, &StagePanel::update_inputs);
    update_inputs();
  }
  if (controller->parameters(stage).empty()) {
    auto* note = new QLabel(stage == StageId::Inputs ? "Open S0, S1 and T0 from the File menu "
                                                       "or drop mesh files on the window."
                                                     : "No parameters.",
                            this);
    note->setWordWrap(true);  // else its one line sets the dock's width
    outer->addWidget(note);
  }
  auto* buttons = new QHBoxLayout;
  auto* apply = new QPushButton("Apply", this);
  apply->setObjectName(QString("%1.apply").arg(stage_key(stage)));
  apply->setToolTip("Run every stage that is out of date");
  connect(apply, &QPushButton::clicked, this, &StagePanel::apply_requested);
  auto_apply_ = new QCheckBox("Auto-apply", this);
  auto_apply_->setToolTip("Run after every edit");
  buttons->addWidget(apply);
  buttons->addWidget(auto_apply_);
  buttons->addStretch();
  outer->addLayout(buttons);
  outer->addStretch();
  connect(controller, &PipelineController::status_changed, this, [this](StageId s) {
    if (s == stage_) update_status();
  });
  connect(controller, &PipelineController::run_started, this, [this] { setEnabled(false); });
  connect(controller, &PipelineController::run_finished, this, [this] {
    setEnabled(true);
    update_widget_from_filter();
  });
  update_widget_from_filter();
}

QWidget* StagePanel::editor(const QString& key) const {
  auto it = editors_.find(key);
  return it == editors_.end() ? nullptr : it->second;
}

bool StagePanel::auto_apply() const { return auto_apply_->isChecked(); }
void StagePanel::set_auto_apply(bool on) { auto_apply_->setChecked(on); }

void StagePanel::update_widget_from_filter() {
  updating_ = true;
  for (const ParameterSpec& spec : controller_->parameters(stage_)) {
    QWidget* w = editors_[spec.key];
    const QVariant v = spec.get();
    if (auto* d = qobject_cast<QDoubleSpinBox*>(w)) d->setValue(v.toDouble());
    else if (auto* i = qobject_cast<QSpinBox*>(w)) i->setValue(v.toInt());
    else if (auto* c = qobject_cast<QComboBox*>(w)) c->setCurrentText(v.toString());
    else if (auto* b = qobject_cast<QCheckBox*>(w)) b->setChecked(v.toBool());
    else if (auto* l = qobject_cast<QLineEdit*>(w)) l->setText(v.toString());
  }
  updating_ = false;
  update_status();
}

void StagePanel::edited(const QString& key, const QVariant& value) {
  if (updating_) return;
  const bool taken = history_ ? history_->set_parameter(stage_, key, value) : controller_->set_parameter(stage_, key, value);
  if (!taken) {
    update_widget_from_filter();  // refused (running): show the filter's value again
    return;
  }
  if (auto_apply()) emit apply_requested();
}

void StagePanel::update_inputs() {
  if (!inputs_) return;
  QString html;
  for (int i = 0; i < kInputCount; ++i) {
    const InputSlot slot = InputSlot(i);
    const QString path = controller_->input_path(slot);
    vtkPolyData* mesh = controller_->input_mesh(slot);
    html += QString("<p><b>%1</b>: ").arg(input_name(slot));
    if (!mesh || path.isEmpty()) {
      html += "<i>not loaded</i></p>";
      continue;
    }
    // Faces by their corner count: triangles, quads, larger polygons.
    long triangles = 0, quads = 0, polygons = 0;
    vtkCellArray* polys = mesh->GetPolys();
    const vtkIdType* ids = nullptr;
    vtkIdType n = 0;
    for (polys->InitTraversal(); polys->GetNextCell(n, ids);) {
      if (n == 3) ++triangles;
      else if (n == 4) ++quads;
      else ++polygons;
    }
    QStringList kinds;
    if (triangles) kinds << QString("%1 triangles").arg(triangles);
    if (quads) kinds << QString("%1 quads").arg(quads);
    if (polygons) kinds << QString("%1 larger polygons").arg(polygons);
    html += QString("%1<br>%2 vertices, %3 faces (%4)<br><small>%5</small></p>")
                .arg(QFileInfo(path).fileName().toHtmlEscaped())
                .arg(mesh->GetNumberOfPoints())
                .arg(mesh->GetNumberOfPolys())
                .arg(kinds.join(", "))
                .arg(QFileInfo(path).absolutePath().toHtmlEscaped());
  }
  inputs_->setText(html);
}

void StagePanel::update_status() {
  const NodeStatus& s = controller_->status(stage_);
  QString text = QString("State: %1").arg(to_string(s.state));
  if (s.last_seconds >= 0) text += QString(", last run %1 s").arg(s.last_seconds, 0, 'f', 3);
  if (!s.message.isEmpty()) text += "\n" + s.message;
  status_->setText(text);
}

}  // namespace cagex::ui
