// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/MainWindow.h"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include <QTabWidget>

#include "allan/CharacterizationView.h"
#include "fusion/Mounting.h"
#include "live/LiveView.h"
#include "psd/PsdView.h"
#include "session/Session.h"
#include "station/CharacterizationRunner.h"
#include "station/DeviceCommands.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/SampleRing.h"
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
  commands_ = std::make_unique<DeviceCommands>(*session_);
  samples_ = std::make_unique<SampleRing>();
  session_->addTap(samples_.get());
  tabs_ = new QTabWidget;
  tabs_->setObjectName("views");
  tabs_->setDocumentMode(true);
  live_ = new widgets::LiveView;
  live_->setObjectName("liveView");
  live_->setData(&session_->store());
  tabs_->addTab(live_, tr("&Live"));
  charView_ = new widgets::CharacterizationView;
  charView_->setObjectName("characterizationView");
  tabs_->addTab(charView_, tr("&Characterization"));
  weightsView_ = new widgets::WeightsView;
  weightsView_->setObjectName("weightsView");
  tabs_->addTab(weightsView_, tr("&Weights"));
  psdView_ = new widgets::PsdView;
  psdView_->setObjectName("psdView");
  psdView_->setSource(samples_.get());
  tabs_->addTab(psdView_, tr("&PSD"));
  connect(charView_, &widgets::CharacterizationView::weightsRequested, this,
          &MainWindow::computeWeights);
  connect(runner_.get(), &CharacterizationRunner::allanJsonReady, this, &MainWindow::onAllanJson);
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
  setCentralWidget(tabs_);
  connect(charView_, &widgets::CharacterizationView::startRequested, this,
          &MainWindow::startCharacterization);
  connect(charView_, &widgets::CharacterizationView::stopRequested, this, [this] {
    runner_->stop();
    showStatus(tr("Characterization stopped."), false);
  });

  device_ = new DevicePanel;
  auto* deviceDock = new QDockWidget(tr("Device"), this);
  deviceDock->setObjectName("deviceDock");
  deviceDock->setWidget(device_);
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

  connect(device_, &DevicePanel::connectRequested, this, &MainWindow::connectTo);
  connect(device_, &DevicePanel::disconnectRequested, this, &MainWindow::disconnectSource);
  connect(session_.get(), &session::Session::stateChanged, this, &MainWindow::onState);

  resize(1400, 900);
  resizeDocks({deviceDock, healthDock}, {360, 360}, Qt::Horizontal);
  resizeDocks({deviceDock, healthDock}, {330, 470}, Qt::Vertical);
  restoreLayout();
  tick_.setTimerType(Qt::PreciseTimer);
  tick_.setInterval(kTickMs);
  connect(&tick_, &QTimer::timeout, this, &MainWindow::tick);
  tick_.start();
}

MainWindow::~MainWindow() {
  if (!saved_) saveLayout();
  session_->removeTap(samples_.get());
}

void MainWindow::connectTo(const link::SourceSpec& spec) {
  device_->setSpec(spec);
  session_->connectTo(spec);
}

void MainWindow::disconnectSource() { session_->disconnect(); }

bool MainWindow::showView(const QString& name) {
  QWidget* views[] = {live_, charView_, weightsView_, psdView_};
  const char* names[] = {"live", "characterization", "weights", "psd"};
  for (int i = 0; i < 4; ++i)
    if (name == QLatin1String(names[i])) {
      tabs_->setCurrentWidget(views[i]);
      return true;
    }
  return false;
}

void MainWindow::computeWeights() {
  showStatus(tr("Computing the noise parameters of the session…"), false);
  runner_->requestAllanJson();
}

void MainWindow::onAllanJson(bool ok, const QString& text) {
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
  showStatus(tr("Characterization started: %1 h of Allan data after warm-up.")
                 .arg(r.duration_s / 3600.0, 0, 'g', 3),
             false);
  if (!device_->connected()) connectTo(device_->spec());
}

QString MainWindow::statusText() const { return status_->text(); }

void MainWindow::showStatus(const QString& text, bool error) {
  status_->setText(text);
  status_->setStyleSheet(error ? QStringLiteral("color: #b00000") : QString());
}

void MainWindow::onState(int state, const QString& message) {
  showStatus(message, state == session::HealthSnapshot::Failed);
  device_->showHealth(session_->health());
}

void MainWindow::tick() {
  live_->tick();
  if (ticks_ % 8 == 4) charView_->showSnapshot(runner_->snapshot());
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
