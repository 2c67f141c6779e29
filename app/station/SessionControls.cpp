// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/SessionControls.h"

#include <QAction>
#include <QDateTime>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMainWindow>
#include <QSettings>
#include <QStandardPaths>
#include <QStatusBar>
#include <QToolBar>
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

  // The annotations dock.
  list_ = new QListWidget;
  list_->setObjectName("annotations");
  auto* dock = new QDockWidget(tr("Annotations"), &window);
  dock->setObjectName("annotationsDock");
  dock->setWidget(list_);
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
      emit status(tr("Calibration %1 loaded: %2 boards.")
                      .arg(QFileInfo(path).fileName())
                      .arg(c->boards.size()),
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
  list_->clear();
  for (const session::Annotation& a : notes) {
    const QString when = QDateTime::fromMSecsSinceEpoch(qint64(a.host_s * 1e3)).toString("HH:mm:ss");
    const QString dev =
        std::isfinite(a.device_t_s) ? QString::number(a.device_t_s, 'f', 2) : QStringLiteral("-");
    auto* item = new QListWidgetItem(
        tr("t = %1 s · %2 · %3%4")
            .arg(dev, when, a.text, a.from_recording ? tr(" (recorded)") : QString()));
    list_->addItem(item);
    if (std::isfinite(a.device_t_s)) markers.push_back({a.device_t_s, a.text});
  }
  list_->scrollToBottom();
  if (live_) live_->setMarkers(markers);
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
  }
}

}  // namespace rimu::station
