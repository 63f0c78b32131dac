#include "cagex/ui/log_panel.h"

#include <QDateTime>
#include <QListWidget>
#include <QRegularExpression>
#include <QStyle>
#include <QVBoxLayout>

namespace cagex::ui {

QString user_message(const QString& text) {
  QString out = text;
  // "ERROR: In /path/file.cxx, line 23" and "Warning: In ...": the location.
  static const QRegularExpression location(
      R"((ERROR|Error|Warning|WARNING|Generic Warning):\s*In\s+\S+\.(cxx|cpp|cc|c|h|hxx|hpp|txx),\s*line\s+\d+\s*)");
  out.replace(location, QString());
  static const QRegularExpression source_line(R"(\S+\.(cxx|cpp|cc|hxx|hpp|txx|h),\s*line\s+\d+:?\s*)");
  out.replace(source_line, QString());
  // "vtkFilter (0x55d0c3a4e2b0): " -> "vtkFilter: "; any other address.
  static const QRegularExpression object(R"(\s*\(0x[0-9a-fA-F]+\))");
  out.replace(object, QString());
  static const QRegularExpression address(R"(\b0x[0-9a-fA-F]{6,}\b)");
  out.replace(address, "(address)");
  out.replace(QRegularExpression(R"(\s*\n\s*)"), " ");
  return out.trimmed();
}

LogPanel::LogPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  list_ = new QListWidget(this);
  list_->setObjectName("log.list");
  layout->addWidget(list_);
}

int LogPanel::count() const { return list_->count(); }

int LogPanel::count(int severity) const {
  int n = 0;
  for (int i = 0; i < list_->count(); ++i) n += list_->item(i)->data(Qt::UserRole).toInt() == severity;
  return n;
}

QStringList LogPanel::entries() const {
  QStringList out;
  for (int i = 0; i < list_->count(); ++i) out << list_->item(i)->text();
  return out;
}

void LogPanel::append(int severity, const QString& raw) {
  const QString text = user_message(raw);
  static const QStyle::StandardPixmap icons[] = {QStyle::SP_MessageBoxInformation,
                                                 QStyle::SP_MessageBoxWarning,
                                                 QStyle::SP_MessageBoxCritical};
  static const char* names[] = {"info", "warning", "error"};
  severity = std::clamp(severity, 0, 2);
  auto* item = new QListWidgetItem(
      style()->standardIcon(icons[severity]),
      QString("%1  %2: %3").arg(QTime::currentTime().toString("HH:mm:ss"), names[severity], text));
  item->setData(Qt::UserRole, severity);
  list_->addItem(item);
  list_->scrollToBottom();
  emit appended(severity, text);
}

void LogPanel::clear() { list_->clear(); }

}  // namespace cagex::ui
