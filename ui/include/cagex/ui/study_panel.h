// The Study panel (issue 13): the axes of a study (coordinates, cages,
// regularisers, weights, as `cagex study` takes them), run in the background
// on the window's current inputs and parameters with progress and cancel, the
// ranking as a sortable table, and a click on a row loads that configuration
// into the window (its project file) and runs it. The study itself is the
// command line's (`cagex study`, run as a child process like File > Report),
// so the window computes nothing of it.
//
// A cage correction of the window (Edit > Edit cage vertices) was made on the
// window's cage: the configurations with that cage run with it (their Cage
// cell says "edited"), the others without it, as the panel's note says
// (study_configurations keeps it only where the cage is the project's).
#pragma once

#include <QString>
#include <QWidget>
#include <functional>

class QLabel;
class QLineEdit;
class QCheckBox;
class QProcess;
class QProgressBar;
class QPushButton;
class QTableWidget;

namespace cagex::ui {

class MainWindow;

class StudyPanel : public QWidget {
  Q_OBJECT
 public:
  explicit StudyPanel(MainWindow* window);
  // Starts the study of the window's current project into folder (its base
  // project as folder/base.json, the study in folder/study); done(ok) when
  // it ends. False (and the log says why) when it cannot start.
  bool start(const QString& folder, std::function<void(bool)> done = {});
  void cancel();
  bool running() const { return process_ != nullptr; }
  // Loads the configuration of the table's row (as sorted) into the window.
  bool load_row(int row);
  int rows() const;
  QString study_dir() const { return study_dir_; }
  // What the panel says about the window's cage correction (empty without one).
  QString correction_note() const;

 private:
  void fill_table();
  void update_buttons();

  MainWindow* window_;
  QLineEdit *coords_, *cages_, *regularizers_, *weights_, *folder_;
  QCheckBox* transfer_only_;
  QPushButton *run_, *cancel_;
  QProgressBar* progress_;
  QLabel* recommendation_;
  QLabel* correction_;  // the cage correction's note
  QTableWidget* table_;
  QProcess* process_ = nullptr;
  QString study_dir_;
};

}  // namespace cagex::ui
