// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDesktopServices>
#include <QDockWidget>
#include <QInputDialog>
#include <QLabel>
#include <QMenuBar>
#include <QProgressDialog>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QUrl>

#include <QTabWidget>

#include "allan/CharacterizationView.h"
#include "attitude/AttitudeView.h"
#include "fusion/Mounting.h"
#include "fusion/WeightFiles.h"
#include "live/LiveView.h"
#include "magcal/MagCalView.h"
#include "psd/PsdView.h"
#include "session/Session.h"
#include "station/AttitudeRunner.h"
#include "station/CatalogView.h"
#include "station/CharacterizationRunner.h"
#include "station/DeviceCommands.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/Log.h"
#include "station/MagCalCollector.h"
#include "station/MountingWizard.h"
#include "station/SampleRing.h"
#include "station/SessionControls.h"
#include "station/Views.h"
#include "weights/WeightsView.h"

namespace rimu::station {

namespace {
// Bumped when the dock layout changes incompatibly: restoreState() then
// ignores an old saved state instead of misplacing docks.
constexpr int kLayoutVersion = 1;
}  // namespace

MainWindow::MainWindow(QSettings& settings, QWidget* parent)
    : QMainWindow(parent), settings_(settings), session_(std::make_unique<session::Session>()) {
  setWindowTitle(tr("RIMU Station"));
  setObjectName("RimuStation");

  runner_ = std::make_unique<CharacterizationRunner>(*session_);
  attitude_ = std::make_unique<AttitudeRunner>(*session_);
  commands_ = std::make_unique<DeviceCommands>(*session_);
  samples_ = std::make_unique<SampleRing>();
  session_->addTap(samples_.get());
  tabs_ = new QTabWidget;
  tabs_->setObjectName("views");
  tabs_->setDocumentMode(true);
  // The views, in tab order (station/Views.cpp); a new view is one line there.
  for (const StationView& v : stationViews()) addView(v.name, v.create(&settings_), tr(v.title));
  live_ = viewAs<widgets::LiveView>("live");
  charView_ = viewAs<widgets::CharacterizationView>("characterization");
  weightsView_ = viewAs<widgets::WeightsView>("weights");
  psdView_ = viewAs<widgets::PsdView>("psd");
  attitudeView_ = viewAs<widgets::AttitudeView>("attitude");
  catalogView_ = viewAs<CatalogView>("catalog");
  magView_ = viewAs<widgets::MagCalView>("magcal");
  live_->setData(&session_->store());
  psdView_->setSource(samples_.get());
  magcal_ = std::make_unique<MagCalCollector>();
  session_->addTap(magcal_.get());
  connect(magView_, &widgets::MagCalView::fitRequested, magcal_.get(), &MagCalCollector::requestFit);
  connect(magView_, &widgets::MagCalView::clearRequested, magcal_.get(), &MagCalCollector::clear);
  attitude_->attach(attitudeView_);
  catalogView_->setCharacterization(runner_.get());
  catalogView_->setDeviceInfoSource([this]() -> std::optional<DeviceInfo> {
    const session::HealthSnapshot h = session_->health();
    return h.have_info ? std::optional<DeviceInfo>(h.info) : std::nullopt;
  });
  connect(catalogView_, &CatalogView::status, this, &MainWindow::showStatus);
  // The catalog's outlier offer: the batch's weights without that board, in the Weights view.
  connect(catalogView_, &CatalogView::excludeOffered, this,
          [this](const CatalogWeights& w, const QString& what) {
            weightsView_->setTable(w.table);
            weightsView_->showNote(what);
            showView(QStringLiteral("weights"));
          });
  connect(charView_, &widgets::CharacterizationView::weightsRequested, this,
          &MainWindow::computeWeights);
  connect(runner_.get(), &CharacterizationRunner::allanJsonReady, this, &MainWindow::onAllanJson);
  connect(runner_.get(), &CharacterizationRunner::allanJsonProgress, this,
          &MainWindow::onAllanJsonProgress);
  connect(weightsView_, &widgets::WeightsView::uploadRequested, this, [this](const QByteArray& b) {
    if (!device_->connected()) {
      weightsView_->showUploadResult(false, tr("not connected to a device"));
      return;
    }
    commands_->uploadWeights(b);
  });
  connect(commands_.get(), &DeviceCommands::uploadDone, this, [this](bool ok, const QString& m) {
    weightsView_->showUploadResult(ok, m);
    showStatus(ok ? tr("Weights uploaded and verified.") : tr("Weight upload failed: %1").arg(m),
               !ok);
  });
  connect(weightsView_, &widgets::WeightsView::compareDeviceRequested, this, [this] {
    if (!device_->connected()) {
      weightsView_->showCompareError(tr("Compare with device: not connected to a device."));
      return;
    }
    commands_->readWeights();
  });
  connect(commands_.get(), &DeviceCommands::weightsRead, this, &MainWindow::onDeviceWeights);
  connect(weightsView_, &widgets::WeightsView::compareCatalogRequested, this,
          [this] { compareWithCatalog(); });
  setCentralWidget(tabs_);
  connect(tabs_, &QTabWidget::currentChanged, this, &MainWindow::showCurrentView);
  connect(charView_, &widgets::CharacterizationView::startRequested, this,
          &MainWindow::startCharacterization);
  connect(charView_, &widgets::CharacterizationView::stopRequested, this, [this] {
    runner_->stop();
    showStatus(tr("Characterization stopped."), false);
  });

  device_ = new DevicePanel;
  auto* deviceDock = new QDockWidget(tr("Device"), this);
  deviceDock->setObjectName("deviceDock");
  // In a scroll area: a short dock scrolls instead of squeezing the labels
  // (the Boards line was cut after b3).
  auto* deviceScroll = new QScrollArea;
  deviceScroll->setObjectName("deviceScroll");
  deviceScroll->setWidgetResizable(true);
  deviceScroll->setFrameShape(QFrame::NoFrame);
  deviceScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  deviceScroll->setWidget(device_);
  // As wide as the panel needs (a scroll area does not pass its content's
  // minimum on), with room for the vertical scroll bar.
  deviceScroll->setMinimumWidth(device_->minimumSizeHint().width() +
                                deviceScroll->verticalScrollBar()->sizeHint().width());
  deviceDock->setWidget(deviceScroll);
  addDockWidget(Qt::LeftDockWidgetArea, deviceDock);
  health_ = new HealthPanel;
  auto* healthDock = new QDockWidget(tr("Health"), this);
  healthDock->setObjectName("healthDock");
  healthDock->setWidget(health_);
  addDockWidget(Qt::LeftDockWidgetArea, healthDock);

  status_ = new QLabel(tr("Not connected. Choose a source in the device panel."));
  status_->setObjectName("status");
  statusBar()->addWidget(status_, 1);

  // Actions and shortcuts.
  QMenu* file = menuBar()->addMenu(tr("&File"));
  connectAction_ = file->addAction(tr("&Connect / disconnect"));
  connectAction_->setObjectName("actionConnect");
  connectAction_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_K));
  connect(connectAction_, &QAction::triggered, this, [this] {
    if (device_->connected())
      disconnectSource();
    else
      connectTo(device_->spec());
  });
  // Record, calibration (File menu), flight notes, replay (device panel).
  controls_ = new SessionControls(*this, *session_, settings_, live_, weightsView_, device_);
  file->addActions(controls_->fileActions());
  connect(controls_, &SessionControls::status, this, &MainWindow::showStatus);
  // One weight table for the live fusion and the attitude view's fused ESKF.
  connect(controls_, &SessionControls::weightTableHanded, attitude_.get(),
          &AttitudeRunner::setWeightTable);
  QAction* openLog = file->addAction(tr("Open &log"));
  openLog->setObjectName("actionOpenLog");
  openLog->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
  connect(openLog, &QAction::triggered, this, &MainWindow::openLog);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"));
  quit->setObjectName("actionQuit");
  quit->setShortcut(QKeySequence::Quit);
  connect(quit, &QAction::triggered, this, &QWidget::close);
  QMenu* view = menuBar()->addMenu(tr("&View"));
  QAction* pause = view->addAction(tr("&Pause live view"));
  pause->setObjectName("actionPause");
  pause->setCheckable(true);
  pause->setShortcut(QKeySequence(Qt::Key_Space));
  connect(pause, &QAction::toggled, live_, &widgets::LiveView::setPaused);
  connect(live_, &widgets::LiveView::pausedChanged, pause, &QAction::setChecked);
  QMenu* plot = view->addMenu(tr("Live &plots"));
  plot->addActions(live_->viewActions());
  view->addSeparator();
  for (int i = 0; i < tabs_->count(); ++i) {
    QAction* a = view->addAction(tabs_->tabText(i).remove('&'));
    a->setObjectName(QStringLiteral("actionTab%1").arg(i + 1));
    a->setShortcut(QKeySequence(Qt::CTRL | Qt::Key(Qt::Key_1 + i)));
    connect(a, &QAction::triggered, this, [this, i] { tabs_->setCurrentIndex(i); });
  }
  view->addSeparator();
  view->addAction(deviceDock->toggleViewAction());
  view->addAction(healthDock->toggleViewAction());
  // A closed Annotations dock comes back from here too.
  QAction* notes = controls_->annotationsDock()->toggleViewAction();
  notes->setObjectName("actionAnnotationsDock");
  view->addAction(notes);
  QMenu* tools = menuBar()->addMenu(tr("&Tools"));
  QAction* mounting = tools->addAction(tr("Check &mounting and axis signs…"));
  mounting->setObjectName("actionCheckMounting");
  connect(mounting, &QAction::triggered, this, &MainWindow::openMountingWizard);

  connect(device_, &DevicePanel::connectRequested, this, &MainWindow::connectTo);
  connect(device_, &DevicePanel::disconnectRequested, this, &MainWindow::disconnectSource);
  connect(session_.get(), &session::Session::stateChanged, this, &MainWindow::onState);

  resize(1400, 900);
  // Never larger than the screen (at 150 or 200 % scaling 1400x900 logical
  // pixels can exceed it): the frame stays on screen, the layouts shrink.
  if (QScreen* sc = screen()) resize(size().boundedTo(sc->availableGeometry().size() * 0.95));
  resizeDocks({deviceDock, healthDock}, {360, 360}, Qt::Horizontal);
  // The device panel's labels (boards, fusion) need their lines; the
  // health table six rows; the notes a few.
  resizeDocks({deviceDock, healthDock, controls_->annotationsDock()}, {390, 330, 120},
              Qt::Vertical);
  restoreLayout();
  tick_.setTimerType(Qt::PreciseTimer);
  tick_.setInterval(kTickMs);
  connect(&tick_, &QTimer::timeout, this, &MainWindow::tick);
  tick_.start();
}

MainWindow::~MainWindow() {
  if (!saved_) saveLayout();
  session_->removeTap(samples_.get());
  delete wizard_;  // its tap leaves the session before the session goes
  session_->removeTap(magcal_.get());
}

MountingWizard* MainWindow::openMountingWizard() {
  if (!wizard_) {
    wizard_ = new MountingWizard(session_.get(), this);
    wizard_->setAttribute(Qt::WA_DeleteOnClose);
    // The faces the device reported so far (it repeats DEVICE_INFO every second).
    const session::HealthSnapshot h = session_->health();
    if (h.have_info) wizard_->sink()->onDeviceInfo(h.info);
  }
  wizard_->show();
  wizard_->raise();
  wizard_->activateWindow();
  return wizard_;
}

void MainWindow::connectTo(const link::SourceSpec& spec) {
  qCInfo(lcStation, "connect: kind %d, path '%s', speed %g", int(spec.kind), qPrintable(spec.path),
         spec.speed);
  device_->setSpec(spec);
  attitude_->setReplayFile(spec.kind == link::SourceSpec::Replay ? spec.path : QString());
  session_->connectTo(spec);
}

void MainWindow::disconnectSource() { session_->disconnect(); }

void MainWindow::addView(const char* name, QWidget* view, const QString& title) {
  views_.push_back({QString::fromLatin1(name), view});
  tabs_->addTab(view, title);
}

template <class View>
View* MainWindow::viewAs(const char* name) const {
  for (const auto& v : views_)
    if (v.first == QLatin1String(name))
      if (auto* w = qobject_cast<View*>(v.second)) return w;
  qFatal("MainWindow: stationViews() has no view '%s' of the type MainWindow wires", name);
}

QStringList MainWindow::viewNames() const {
  QStringList names;
  for (const auto& v : views_) names << v.first;
  return names;
}

bool MainWindow::showView(const QString& name) {
  for (const auto& v : views_)
    if (v.first == name) {
      tabs_->setCurrentWidget(v.second);
      return true;
    }
  return false;
}

void MainWindow::computeWeights() {
  if (computingWeights_) {  // one at a time: show the one running
    if (weightsProgress_) weightsProgress_->raise();
    return;
  }
  computingWeights_ = true;
  showStatus(tr("Computing the noise parameters of the session…"), false);
  auto* d = new QProgressDialog(tr("Computing the noise parameters of the session…"), tr("Cancel"),
                                0, 0, this);
  d->setObjectName("weightsProgress");
  d->setWindowTitle(tr("Compute weights"));
  // Not modal: a modal QProgressDialog runs the event loop inside setValue(),
  // so the answer (onAllanJson, which closes and deletes the dialog) could
  // arrive in the middle of a progress report and delete the dialog under
  // its own setValue() (SIGSEGV in QProgressBar::maximum(), 2 of 2 tries
  // with a running session). The work is on the runner's thread: the window
  // stays responsive, and a second "Compute weights" raises this dialog.
  d->setWindowModality(Qt::NonModal);
  d->setAutoClose(false);
  d->setAutoReset(false);
  d->setMinimumDuration(0);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &QProgressDialog::canceled, this, &MainWindow::cancelComputeWeights);
  weightsProgress_ = d;
  d->show();
  runner_->requestAllanJson();
}

void MainWindow::cancelComputeWeights() {
  if (!computingWeights_) return;
  computingWeights_ = false;
  runner_->cancelAllanJson();
  if (weightsProgress_) weightsProgress_->close();
  // Nothing is applied: whatever the worker still sends is ignored.
  const QString text = tr("Computing weights was cancelled; the weight table is unchanged.");
  weightsView_->showNote(text);
  showStatus(text, false);
}

void MainWindow::onAllanJsonProgress(int done, int total) {
  if (!computingWeights_ || !weightsProgress_) return;
  weightsProgress_->setMaximum(total);
  weightsProgress_->setValue(done);
  weightsProgress_->setLabelText(
      tr("Computing the noise parameters of the session: channel %1 of %2…").arg(done).arg(total));
}

void MainWindow::onAllanJson(bool ok, const QString& text) {
  if (!computingWeights_) return;  // cancelled: late results are dropped
  computingWeights_ = false;
  if (weightsProgress_) weightsProgress_->close();
  if (!ok) {
    showStatus(tr("Cannot compute weights: %1").arg(text), true);
    return;
  }
  auto noise = fusion::parseAllanJson(text.toStdString(), "station characterization");
  if (!noise) {
    showStatus(tr("Cannot compute weights: %1").arg(QString::fromStdString(noise.error().message)),
               true);
    return;
  }
  const session::HealthSnapshot h = session_->health();
  fusion::Mounting m = fusion::Mounting::defaultCube(int(noise->boards.size()));
  if (h.have_info)
    if (auto fromDevice = fusion::Mounting::fromDeviceInfo(h.info)) m = *fromDevice;
  weightsView_->setNoise(*noise, m);
  qCInfo(lcStation, "weights computed from %d boards", int(noise->boards.size()));
  tabs_->setCurrentWidget(weightsView_);
  showStatus(tr("Weights computed from %1 boards.").arg(noise->boards.size()), false);
}

void MainWindow::startCharacterization(const widgets::CharacterizationRequest& r) {
  const Status st = runner_->start(r);
  if (!st) {
    showStatus(
        tr("Cannot start the characterization: %1").arg(QString::fromStdString(st.error().message)),
        true);
    return;
  }
  charView_->showRequest(r);  // --characterize: the Duration box says what runs
  showStatus(tr("Characterization started: %1 h of Allan data after warm-up.")
                 .arg(r.duration_s / 3600.0, 0, 'g', 3),
             false);
  if (!device_->connected()) connectTo(device_->spec());
}

QString MainWindow::statusText() const { return status_->text(); }

void MainWindow::openLog() {
  const QString path = logFilePath();
  if (path.isEmpty()) {
    showStatus(tr("No log file: messages go to standard error only."), true);
    return;
  }
  if (!QDesktopServices::openUrl(QUrl::fromLocalFile(path)))
    showStatus(tr("Cannot open the log with a desktop program; it is %1").arg(path), true);
  else
    showStatus(tr("Log: %1").arg(path), false);
}

void MainWindow::showStatus(const QString& text, bool error) {
  if (error) qCWarning(lcStation, "%s", qPrintable(text));  // every error shown is logged
  status_->setText(text);
  status_->setStyleSheet(error ? QStringLiteral("color: #b00000") : QString());
}

void MainWindow::onState(int state, const QString& message) {
  showStatus(message, state == session::HealthSnapshot::Failed);
  device_->showHealth(session_->health());
}

void MainWindow::onDeviceWeights(bool ok, const QByteArray& blob, const QString& message) {
  if (!ok) {
    weightsView_->showCompareError(tr("Reading the device's weights failed: %1").arg(message));
    return;
  }
  if (blob.isEmpty()) {
    weightsView_->showCompareError(
        tr("The device holds no weight table (READ_WEIGHTS answered 0 bytes): upload one first."));
    return;
  }
  auto t = fusion::parseBlob(reinterpret_cast<const uint8_t*>(blob.constData()), size_t(blob.size()));
  if (!t) {
    weightsView_->showCompareError(tr("The device's weight table (%1 bytes) is not valid: %2")
                                       .arg(blob.size())
                                       .arg(QString::fromStdString(t.error().message)));
    return;
  }
  weightsView_->setReference(*t, tr("the device's table (%1 bytes)").arg(blob.size()));
}

void MainWindow::compareWithCatalog(const QString& batch) {
  weightsView_->showCompareError(tr("Reading the catalog's weight tables…"));
  catalogView_->newestWeightTables(
      this, [this, batch](Result<std::vector<CatalogWeights>> r) {
        if (!r) {
          weightsView_->showCompareError(
              tr("Compare with catalog: %1").arg(QString::fromStdString(r.error().message)));
          return;
        }
        if (r->empty()) {
          weightsView_->showCompareError(
              tr("Compare with catalog: no batch in %1 has a weight table (import one with "
                 "rimu catalog import W.json --batch NAME, or import a session with its "
                 "weights in the Catalog tab).")
                  .arg(catalogView_->location()));
          return;
        }
        QStringList names;
        for (const CatalogWeights& w : *r)
          names << tr("%1 (weight table v%2)").arg(QString::fromStdString(w.batch)).arg(w.version);
        int pick = -1;
        if (!batch.isEmpty()) {
          for (size_t i = 0; i < r->size(); ++i)
            if (QString::fromStdString((*r)[i].batch) == batch) pick = int(i);
          if (pick < 0) {
            weightsView_->showCompareError(
                tr("Compare with catalog: batch %1 has no weight table.").arg(batch));
            return;
          }
        } else if (r->size() == 1) {
          pick = 0;
        } else {
          bool ok = false;
          const QString item = QInputDialog::getItem(this, tr("Compare with catalog"),
                                                     tr("The newest weight table of batch:"),
                                                     names, 0, false, &ok);
          if (!ok) {
            weightsView_->showCompareError(tr("Compare with catalog: nothing chosen."));
            return;
          }
          pick = int(names.indexOf(item));
        }
        const CatalogWeights& w = (*r)[size_t(pick)];
        weightsView_->setReference(w.table, tr("catalog batch %1, weight table v%2")
                                                 .arg(QString::fromStdString(w.batch))
                                                 .arg(w.version));
      });
}

void MainWindow::showCurrentView() {
  const QWidget* shown = tabs_->currentWidget();
  if (shown == charView_) charView_->showSnapshot(runner_->snapshot());
  if (shown == attitudeView_) attitudeView_->showSnapshot(attitude_->snapshot());
  if (shown == magView_) magView_->showSnapshot(magcal_->snapshot());
}

void MainWindow::tick() {
  live_->tick();
  controls_->tick(ticks_);
  // The engines run whatever is shown; only the view on screen is redrawn
  // (a hidden one's Qt Charts plots cost live frames), at ~4 Hz, and a view
  // catches up with the newest snapshot as soon as its tab is opened.
  if (ticks_ % 8 == 4) showCurrentView();
  if (++ticks_ % 8 == 0) {  // panels at ~4 Hz: enough for counters, cheap
    const session::HealthSnapshot h = session_->health();
    device_->showHealth(h);
    health_->showHealth(h);
  }
}

void MainWindow::saveLayout() {
  settings_.setValue("window/geometry", saveGeometry());
  settings_.setValue("window/state", saveState(kLayoutVersion));
  settings_.setValue("live/state", live_->saveState());
  device_->save(settings_);
  settings_.sync();
}

void MainWindow::restoreLayout() {
  if (settings_.contains("window/geometry"))
    restoreGeometry(settings_.value("window/geometry").toByteArray());
  if (settings_.contains("window/state"))
    restoreState(settings_.value("window/state").toByteArray(), kLayoutVersion);
  live_->restoreState(settings_.value("live/state").toMap());
  device_->restore(settings_);
}

void MainWindow::closeEvent(QCloseEvent* e) {
  saveLayout();
  saved_ = true;
  QMainWindow::closeEvent(e);
}

}  // namespace rimu::station
