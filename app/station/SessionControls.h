// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's session features (issue 8 items 1, 2 and 7; docs/station.md
// "Session features"), on top of the main window:
//   * Record / Stop recording (File menu, toolbar, Ctrl+R): a new session
//     directory (default folder in QSettings "record/folder") written by
//     app/session/Recorder on the pipeline thread from the raw bytes;
//     recording time and size in the status bar; a failure is one visible
//     error.
//   * Flight annotations: a line edit (Ctrl+M) whose note is stamped with
//     the device and host time, stored in the recording's manifest, drawn
//     as a marker on the live plots and listed in the Annotations dock;
//     the notes of a replayed session directory are shown again.
//   * Load / Remove calibration (File menu, --calibration): core/calib's
//     reader, applied on the pipeline thread before everything else.
//   * The weights view's table handed to the pipeline's fuser (else equal
//     weights); the device panel says which.
// It runs nothing itself: it queues requests to the Session and shows its
// snapshots on the window's tick.
#include <QObject>
#include <QString>
#include <cstdint>
#include <optional>
#include <vector>

#include "fusion/WeightTable.h"
#include "session/Health.h"

class QAction;
class QDockWidget;
class QLabel;
class QLineEdit;
class QPushButton;
class QListWidget;
class QMainWindow;
class QSettings;

namespace rimu::session {
class Session;
struct HealthSnapshot;
}  // namespace rimu::session

namespace rimu::widgets {
class LiveView;
class WeightsView;
}  // namespace rimu::widgets

namespace rimu::station {

class DevicePanel;

class SessionControls : public QObject {
  Q_OBJECT
 public:
  SessionControls(QMainWindow& window, session::Session& session, QSettings& settings,
                  widgets::LiveView* live, widgets::WeightsView* weights, DevicePanel* device);
  ~SessionControls() override;

  // For the File menu: record, load calibration, remove calibration.
  QList<QAction*> fileActions() const;
  QAction* recordAction() const { return record_; }
  QAction* markAction() const { return mark_; }
  QLineEdit* noteEdit() const { return note_; }
  QListWidget* annotationList() const { return list_; }
  QLabel* recordingLabel() const { return recLabel_; }

  // Without dialogs (tests, --calibration): false and a visible error on failure.
  void startRecording(const QString& dir);
  void stopRecording();
  bool recording() const { return recording_; }
  bool loadCalibration(const QString& path, QString* error = nullptr);
  void removeCalibration();
  void annotate(const QString& text);
  // Note `row` of the Annotations dock changed / removed. A note typed while
  // recording gets an append-only correction in the manifest; a replayed
  // session's notes cannot be changed (false, and a status line says why).
  bool editAnnotation(int row, const QString& text);
  bool deleteAnnotation(int row);

  // The window's tick (~30 Hz, its counter): markers and list when the
  // notes change; every 8th tick the recording label and the weight table.
  void tick(int tick);

  // The Annotations dock (the window's View menu shows and hides it).
  QDockWidget* annotationsDock() const { return dock_; }

 signals:
  // One line for the status bar; error: shown in red.
  void status(const QString& text, bool error);
  // The weights view's table went to the pipeline's fuser under this name
  // (the device panel's "Fusion" row): the attitude engine takes the same.
  void weightTableHanded(const std::optional<rimu::fusion::WeightTable>& table,
                         const QString& name);

 private:
  void recordInteractively();
  void loadCalibrationInteractively();
  void refreshAnnotations();
  void editSelectedInteractively();
  void updateNoteButtons();
  void onRecordingChanged(bool on, const QString& message, bool error);

  QMainWindow& window_;
  session::Session& session_;
  QSettings& settings_;
  widgets::LiveView* live_;
  widgets::WeightsView* weights_;
  DevicePanel* device_;
  QAction *record_, *mark_, *loadCal_, *removeCal_;
  QLineEdit* note_;
  QListWidget* list_;
  QPushButton *editNote_, *deleteNote_;
  std::vector<session::Annotation> shown_;  // the notes listed, row order
  QLabel* recLabel_;
  bool recording_ = false;
  uint64_t annGen_ = ~uint64_t(0);
  std::optional<fusion::WeightTable> handed_;  // the table the pipeline has
  QDockWidget* dock_ = nullptr;
};

}  // namespace rimu::station
