// The log panel: every warning and error of loading and running, with its
// severity, so that problems show as text and never as a crash.
#pragma once

#include <QStringList>
#include <QWidget>

class QListWidget;

namespace cagex::ui {

// A message as the user reads it: VTK's "ERROR: In /src/x.cxx, line 23
// vtkFilter (0x55d0...): text" becomes "vtkFilter: text"; no source file and
// line, no object address, whatever produced it. Paths of the user's files
// stay.
QString user_message(const QString& text);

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
  // Through user_message(): the panel, its signal and the status bar never
  // show source paths or pointers.
  void append(int severity, const QString& text);
  void clear();

 private:
  QListWidget* list_ = nullptr;
};

}  // namespace cagex::ui
