// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/SessionControls.h"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMainWindow>
#include <QPushButton>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "calib/Calibration.h"
#include "live/LiveView.h"
#include "session/Session.h"
#include "station/DevicePanel.h"
#include "weights/WeightsView.h"

namespace rimu::station {

namespace {
QString sizeText(uint64_t bytes) {
  if (bytes < 1024 * 1024) return QStringLiteral("%1 KiB").arg(double(bytes) / 1024.0, 0, 'f', 1);
  return QStringLiteral("%1 MiB").arg(double(bytes) / (1024.0 * 1024.0), 0, 'f', 1);
}

QString clockText(double s) {
  const qint64 t = qint64(std::max(0.0, s));
  return QStringLiteral("%1:%2:%3")
      .arg(t / 3600)
      .arg((t / 60) % 60, 2, 10, QLatin1Char('0'))
      .arg(t % 60, 2, 10, QLatin1Char('0'));
}
}  // namespace

SessionControls::SessionControls(QMainWindow& window, session::Session& session,
                                 QSettings& settings, widgets::LiveView* live,
                                 widgets::WeightsView* weights, DevicePanel* device)
    : QObject(&window),
      window_(window),
      session_(session),
      settings_(settings),
      live_(live),
      weights_(weights),
      device_(device) {
  record_ = new QAction(tr("&Record…"), this);
  record_->setObjectName("actionRecord");
  record_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_R));
  record_->setCheckable(true);
  record_->setToolTip(tr("Record the raw stream to a new session directory (Ctrl+R)"));
  connect(record_, &QAction::triggered, this, [this] {
    record_->setChecked(recording_);  // the pipeline's answer decides
    if (recording_)
      stopRecording();
    else
      recordInteractively();
  });
  loadCal_ = new QAction(tr("Load &calibration…"), this);
  loadCal_->setObjectName("actionLoadCalibration");
  connect(loadCal_, &QAction::triggered, this, &SessionControls::loadCalibrationInteractively);
  removeCal_ = new QAction(tr("Remove calibration"), this);
  removeCal_->setObjectName("actionRemoveCalibration");
  removeCal_->setEnabled(false);
  connect(removeCal_, &QAction::triggered, this, &SessionControls::removeCalibration);

  // The session toolbar: record, and the flight note.
  auto* bar = window.addToolBar(tr("Session"));
  bar->setObjectName("sessionToolBar");
  bar->addAction(record_);
  note_ = new QLineEdit;
  note_->setObjectName("annotationEdit");
  note_->setPlaceholderText(tr("Flight note: type and press Enter to mark (Ctrl+M)"));
  note_->setClearButtonEnabled(true);
  note_->setMaximumWidth(420);
  bar->addWidget(note_);
  connect(note_, &QLineEdit::returnPressed, this, [this] {
    annotate(note_->text());
    note_->clear();
  });
  mark_ = new QAction(tr("&Mark"), this);
  mark_->setObjectName("actionMark");
  mark_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_M));
  mark_->setToolTip(tr("Type a flight note stamped with the device and host time (Ctrl+M)"));
  connect(mark_, &QAction::triggered, this, [this] {
    note_->setFocus(Qt::ShortcutFocusReason);
    note_->selectAll();
  });
  window.addAction(mark_);

  // The annotations dock: the notes, and Edit… / Delete for the selected one.
  list_ = new QListWidget;
  list_->setObjectName("annotations");
  editNote_ = new QPushButton(tr("Edit…"));
  editNote_->setObjectName("editAnnotation");
  editNote_->setToolTip(tr("Change the selected note's text (double click does the same)"));
  deleteNote_ = new QPushButton(tr("Delete"));
  deleteNote_->setObjectName("deleteAnnotation");
  deleteNote_->setToolTip(tr("Remove the selected note (Del)"));
  connect(editNote_, &QPushButton::clicked, this, &SessionControls::editSelectedInteractively);
  connect(list_, &QListWidget::itemDoubleClicked, this,
          &SessionControls::editSelectedInteractively);
  connect(deleteNote_, &QPushButton::clicked, this,
          [this] { deleteAnnotation(list_->currentRow()); });
  auto* del = new QAction(this);
  del->setObjectName("actionDeleteAnnotation");
  del->setShortcut(QKeySequence::Delete);
  del->setShortcutContext(Qt::WidgetShortcut);
  connect(del, &QAction::triggered, this, [this] { deleteAnnotation(list_->currentRow()); });
  list_->addAction(del);
  connect(list_, &QListWidget::currentRowChanged, this, &SessionControls::updateNoteButtons);
  auto* notesBox = new QWidget;
  auto* nv = new QVBoxLayout(notesBox);
  nv->setContentsMargins(0, 0, 0, 0);
  nv->addWidget(list_, 1);
  auto* nb = new QHBoxLayout;
  nb->addWidget(editNote_);
  nb->addWidget(deleteNote_);
  nb->addStretch(1);
  nv->addLayout(nb);
  updateNoteButtons();
  auto* dock = new QDockWidget(tr("Annotations"), &window);
  dock_ = dock;
  dock->setObjectName("annotationsDock");
  dock->setWidget(notesBox);
  window.addDockWidget(Qt::LeftDockWidgetArea, dock);

  recLabel_ = new QLabel;
  recLabel_->setObjectName("recordingStatus");
  window.statusBar()->addPermanentWidget(recLabel_);

  connect(&session_, &session::Session::recordingChanged, this,
          &SessionControls::onRecordingChanged);
  if (device_) {  // the device panel's replay controls
    connect(device_, &DevicePanel::replayPlayRequested, &session_, &session::Session::replayPlay);
    connect(device_, &DevicePanel::replayPauseRequested, &session_,
            &session::Session::replayPause);
    connect(device_, &DevicePanel::replaySpeedRequested, &session_,
            &session::Session::replaySetSpeed);
    connect(device_, &DevicePanel::replaySeekRequested, &session_,
            &session::Session::replaySeek);
  }
}

SessionControls::~SessionControls() = default;

QList<QAction*> SessionControls::fileActions() const { return {record_, loadCal_, removeCal_}; }

void SessionControls::recordInteractively() {
  const QString folder =
      settings_
          .value("record/folder",
                 QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation))
          .toString();
  const QString proposal = QDir(folder).filePath(
      QStringLiteral("rimu-%1").arg(QDateTime::currentDateTime().toString("yyyyMMdd-HHmmss")));
  const QString dir = QFileDialog::getSaveFileName(
      &window_, tr("New session directory"), proposal, QString(), nullptr,
      QFileDialog::DontConfirmOverwrite | QFileDialog::ShowDirsOnly);
  if (dir.isEmpty()) return;
  settings_.setValue("record/folder", QFileInfo(dir).absolutePath());
  startRecording(dir);
}

void SessionControls::startRecording(const QString& dir) { session_.startRecording(dir); }

void SessionControls::stopRecording() { session_.stopRecording(); }

void SessionControls::onRecordingChanged(bool on, const QString& message, bool error) {
  recording_ = on;
  record_->setChecked(on);
  record_->setText(on ? tr("Stop &recording") : tr("&Record…"));
  if (!on) recLabel_->setText(error ? tr("not recording (error)") : QString());
  emit status(message, error);
}

bool SessionControls::loadCalibration(const QString& path, QString* error) {
  QFile f(path);
  QString why;
  if (!f.open(QIODevice::ReadOnly)) {
    why = tr("cannot open %1: %2").arg(path, f.errorString());
  } else {
    auto c = calib::parseCalibration(f.readAll().toStdString());
    if (c) {
      session_.setCalibration(*c, QFileInfo(path).fileName());
      removeCal_->setEnabled(true);
      // Latencies are applied (Pipeline): the live data then lag by the largest.
      double lag_ms = 0;
      for (const calib::BoardCal& b : c->boards)
        if (b.latency_ms) lag_ms = std::max(lag_ms, *b.latency_ms);
      const QString text = tr("Calibration %1 loaded: %2 boards.")
                               .arg(QFileInfo(path).fileName())
                               .arg(c->boards.size());
      emit status(lag_ms > 0 ? text + QLatin1Char(' ') +
                                   tr("Board latencies are applied: the live data lag the "
                                      "device by up to %1 ms.")
                                       .arg(lag_ms, 0, 'f', 1)
                             : text,
                  false);
      return true;
    }
    why = tr("%1: %2").arg(path, QString::fromStdString(c.error().message));
  }
  emit status(tr("Cannot load the calibration: %1").arg(why), true);
  if (error) *error = why;
  return false;
}

void SessionControls::loadCalibrationInteractively() {
  const QString path = QFileDialog::getOpenFileName(
      &window_, tr("Load a board calibration"), settings_.value("calibration/last").toString(),
      tr("Calibrations (*.json);;All files (*)"));
  if (path.isEmpty()) return;
  settings_.setValue("calibration/last", path);
  loadCalibration(path);
}

void SessionControls::removeCalibration() {
  session_.setCalibration(std::nullopt, {});
  removeCal_->setEnabled(false);
  emit status(tr("Calibration removed: raw board values."), false);
}

void SessionControls::annotate(const QString& text) {
  const QString t = text.simplified();
  if (t.isEmpty()) return;
  session_.annotate(t);
}

void SessionControls::refreshAnnotations() {
  const std::vector<session::Annotation> notes = session_.annotations();
  std::vector<widgets::PlotView::Marker> markers;
  // Keep the selection on the same note across the refresh.
  const int row = list_->currentRow();
  const uint64_t selected = row >= 0 && row < int(shown_.size()) ? shown_[size_t(row)].id : 0;
  const bool grew = notes.size() > shown_.size();
  list_->clear();
  int select = -1;
  for (const session::Annotation& a : notes) {
    const QString when = QDateTime::fromMSecsSinceEpoch(qint64(a.host_s * 1e3)).toString("HH:mm:ss");
    const QString dev =
        std::isfinite(a.device_t_s) ? QString::number(a.device_t_s, 'f', 2) : QStringLiteral("-");
    QString tags;
    if (a.edited) tags += tr(" (edited)");
    if (a.from_recording) tags += tr(" (recorded)");
    auto* item = new QListWidgetItem(tr("t = %1 s · %2 · %3%4").arg(dev, when, a.text, tags));
    if (a.from_recording)
      item->setToolTip(tr("A note of the replayed session: it stays as recorded"));
    if (a.id == selected) select = list_->count();
    list_->addItem(item);
    if (std::isfinite(a.device_t_s)) markers.push_back({a.device_t_s, a.text});
  }
  shown_ = notes;
  if (select >= 0) list_->setCurrentRow(select);
  if (grew) list_->scrollToBottom();
  updateNoteButtons();
  if (live_) live_->setMarkers(markers);
}

void SessionControls::updateNoteButtons() {
  const int row = list_->currentRow();
  const bool ok = row >= 0 && row < int(shown_.size()) && !shown_[size_t(row)].from_recording;
  editNote_->setEnabled(ok);
  deleteNote_->setEnabled(ok);
}

void SessionControls::editSelectedInteractively() {
  const int row = list_->currentRow();
  if (row < 0 || row >= int(shown_.size())) return;
  if (shown_[size_t(row)].from_recording) {
    editAnnotation(row, shown_[size_t(row)].text);  // says why not
    return;
  }
  bool ok = false;
  const QString text = QInputDialog::getText(&window_, tr("Edit note"), tr("Note:"),
                                             QLineEdit::Normal, shown_[size_t(row)].text, &ok);
  if (ok) editAnnotation(row, text);
}

bool SessionControls::editAnnotation(int row, const QString& text) {
  if (row < 0 || row >= int(shown_.size())) return false;
  const session::Annotation& a = shown_[size_t(row)];
  if (a.from_recording) {
    emit status(tr("The notes of a replayed session stay as recorded."), true);
    return false;
  }
  const QString t = text.simplified();
  if (t.isEmpty()) return deleteAnnotation(row);
  if (t == a.text) return true;
  session_.editAnnotation(a.id, t);
  emit status(a.event >= 0 ? tr("Note changed; the recording keeps what was typed and the "
                                "correction.")
                           : tr("Note changed on screen (it is in no open recording)."),
              false);
  return true;
}

bool SessionControls::deleteAnnotation(int row) {
  if (row < 0 || row >= int(shown_.size())) return false;
  const session::Annotation& a = shown_[size_t(row)];
  if (a.from_recording) {
    emit status(tr("The notes of a replayed session stay as recorded."), true);
    return false;
  }
  session_.deleteAnnotation(a.id);
  emit status(a.event >= 0 ? tr("Note deleted; the recording keeps it with a deletion record.")
                           : tr("Note deleted (it was in no open recording)."),
              false);
  return true;
}

void SessionControls::tick(int tick) {
  if (const uint64_t g = session_.annotationGeneration(); g != annGen_) {
    annGen_ = g;
    refreshAnnotations();
  }
  if (tick % 8 != 2) return;  // ~4 Hz, between the window's other panels
  const session::HealthSnapshot hs = session_.health();
  const session::HealthSnapshot* h = &hs;
  if (h->recording) {
    const double now_s = double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
    recLabel_->setText(tr("● REC %1 · %2").arg(clockText(now_s - h->record_start_s),
                                                 sizeText(h->record_bytes)));
    recLabel_->setToolTip(h->record_dir);
  }
  // The weights view's table, once computed or loaded, goes to the fuser.
  if (weights_ && weights_->hasTable() && (!handed_ || !(*handed_ == weights_->table()))) {
    handed_ = weights_->table();
    QString name = tr("weights view table (%1)")
                       .arg(QString::fromLatin1(fusion::methodName(handed_->method)));
    if (!handed_->batch.empty())
      name += QStringLiteral(", ") + QString::fromStdString(handed_->batch);
    session_.setWeightTable(handed_, name);
    emit weightTableHanded(handed_, name);
  }
}

}  // namespace rimu::station
