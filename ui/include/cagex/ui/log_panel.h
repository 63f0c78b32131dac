// The log panel: every warning and error of loading and running, with its
// severity, so that problems show as text and never as a crash.
#pragma once

#include <QStringList>
#include <QWidget>

class QListWidget;

namespace cagex::ui {

class LogPanel : public QWidget {
  Q_OBJECT
 public:
  explicit LogPanel(QWidget* parent = nullptr);
  int count() const;
  int count(int severity) const;  // 0 info, 1 warning, 2 error
  QStringList entries() const;

 signals:
  void appended(int severity, const QString& text);

 public slots:
  void append(int severity, const QString& text);
  void clear();

 private:
  QListWidget* list_ = nullptr;
};

}  // namespace cagex::ui
