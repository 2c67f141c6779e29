// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RIMU Station's main window: the live view in the middle, the device and
// health panels as docks (layout kept in QSettings), one status message in
// the status bar (never a storm of dialogs). A 30 Hz tick pulls snapshots
// from the session; the window never decodes.
#include <QMainWindow>
#include <QTimer>
#include <memory>

#include "link/Source.h"

class QLabel;
class QSettings;

namespace rimu::session {
class Session;
}
namespace rimu::widgets {
class LiveView;
}

namespace rimu::station {

class DevicePanel;
class HealthPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  // `settings` must outlive the window; the layout is restored from it now
  // and saved to it when the window closes (or on saveLayout()).
  explicit MainWindow(QSettings& settings, QWidget* parent = nullptr);
  ~MainWindow() override;

  void connectTo(const link::SourceSpec& spec);
  void disconnectSource();
  void saveLayout();
  void restoreLayout();

  session::Session& session() { return *session_; }
  widgets::LiveView* liveView() const { return live_; }
  DevicePanel* devicePanel() const { return device_; }
  HealthPanel* healthPanel() const { return health_; }
  QString statusText() const;
  static constexpr int kTickMs = 33;  // ~30 Hz

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void tick();
  void onState(int state, const QString& message);
  void showStatus(const QString& text, bool error);

  QSettings& settings_;
  std::unique_ptr<session::Session> session_;
  widgets::LiveView* live_;
  DevicePanel* device_;
  HealthPanel* health_;
  QLabel* status_;
  QAction* connectAction_;
  QTimer tick_;
  int ticks_ = 0;
  bool saved_ = false;
};

}  // namespace rimu::station
