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

#include "live/LiveView.h"
#include "session/Session.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"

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

  live_ = new widgets::LiveView;
  live_->setObjectName("liveView");
  live_->setData(&session_->store());
  setCentralWidget(live_);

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
}

void MainWindow::connectTo(const link::SourceSpec& spec) {
  device_->setSpec(spec);
  session_->connectTo(spec);
}

void MainWindow::disconnectSource() { session_->disconnect(); }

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
