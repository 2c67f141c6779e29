// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RIMU Station's main window: the live view in the middle, the device and
// health panels as docks (layout kept in QSettings), one status message in
// the status bar (never a storm of dialogs). A 30 Hz tick pulls snapshots
// from the session; the window never decodes.
#include <QMainWindow>
#include <QPointer>
#include <QTimer>
#include <memory>

#include "link/Source.h"

class QLabel;
class QProgressDialog;
class QSettings;

namespace rimu::session {
class Session;
}
class QTabWidget;

namespace rimu::widgets {
class LiveView;
class CharacterizationView;
class WeightsView;
class PsdView;
class MagCalView;
class AttitudeView;
struct CharacterizationRequest;
}  // namespace rimu::widgets

namespace rimu::station {

class DevicePanel;
class HealthPanel;
class CharacterizationRunner;
class AttitudeRunner;
class DeviceCommands;
class SampleRing;
class MagCalCollector;
class MountingWizard;
class SessionControls;
class CatalogView;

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
  widgets::CharacterizationView* characterizationView() const { return charView_; }
  CharacterizationRunner& characterization() { return *runner_; }
  widgets::WeightsView* weightsView() const { return weightsView_; }
  DeviceCommands& commands() { return *commands_; }
  widgets::PsdView* psdView() const { return psdView_; }
  widgets::MagCalView* magCalView() const { return magView_; }
  MagCalCollector& magCal() { return *magcal_; }
  // Tools > Check mounting: shows the mounting wizard (one, non-modal).
  MountingWizard* openMountingWizard();
  // The weights view's "Compare with catalog…": the newest table of `batch`
  // (empty: the only batch with one, else the user chooses).
  void compareWithCatalog(const QString& batch = {});
  widgets::AttitudeView* attitudeView() const { return attitudeView_; }
  CatalogView* catalogView() const { return catalogView_; }
  AttitudeRunner& attitude() { return *attitude_; }
  // Computes the weights from the characterization's parameters (on its
  // worker) and shows them in the weights view. A progress dialog
  // ("weightsProgress") counts the channels; its Cancel (or
  // cancelComputeWeights()) stops the work: the weights view keeps its table
  // and says the computation was cancelled.
  void computeWeights();
  void cancelComputeWeights();
  bool computingWeights() const { return computingWeights_; }
  // Opens a view by name (viewNames(): live, characterization, weights,
  // psd, …); false if unknown.
  bool showView(const QString& name);
  QStringList viewNames() const;
  void startCharacterization(const widgets::CharacterizationRequest& r);
  QTabWidget* tabs() const { return tabs_; }
  DevicePanel* devicePanel() const { return device_; }
  HealthPanel* healthPanel() const { return health_; }
  QString statusText() const;
  // Record, annotations, calibration (app/station/SessionControls).
  SessionControls* sessionControls() const { return controls_; }
  // File > Open log: the log file (station/Log.h) in the desktop's viewer.
  void openLog();
  static constexpr int kTickMs = 33;  // ~30 Hz

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void tick();
  // Hands the newest snapshot to the view whose tab was just opened (hidden
  // views are not redrawn on the tick).
  void showCurrentView();
  void onDeviceWeights(bool ok, const QByteArray& blob, const QString& message);
  // Adds a tab and registers it under `name` for showView() and --view.
  void addView(const char* name, QWidget* view, const QString& title);
  // The view added as `name` (stationViews()), of the type the window wires.
  template <class View>
  View* viewAs(const char* name) const;
  void onState(int state, const QString& message);
  void showStatus(const QString& text, bool error);
  void onAllanJson(bool ok, const QString& text);
  void onAllanJsonProgress(int done, int total);

  QSettings& settings_;
  std::unique_ptr<session::Session> session_;
  std::unique_ptr<CharacterizationRunner> runner_;
  std::unique_ptr<AttitudeRunner> attitude_;
  std::unique_ptr<DeviceCommands> commands_;
  std::unique_ptr<SampleRing> samples_;
  std::unique_ptr<MagCalCollector> magcal_;
  QTabWidget* tabs_;
  QList<QPair<QString, QWidget*>> views_;
  widgets::LiveView* live_;
  widgets::CharacterizationView* charView_;
  widgets::WeightsView* weightsView_;
  widgets::PsdView* psdView_;
  widgets::AttitudeView* attitudeView_;
  CatalogView* catalogView_;
  widgets::MagCalView* magView_;
  QPointer<MountingWizard> wizard_;
  QPointer<QProgressDialog> weightsProgress_;
  bool computingWeights_ = false;  // a result is awaited (a cancelled one is ignored)
  DevicePanel* device_;
  HealthPanel* health_;
  QLabel* status_;
  QAction* connectAction_;
  SessionControls* controls_ = nullptr;
  QTimer tick_;
  int ticks_ = 0;
  bool saved_ = false;
};

}  // namespace rimu::station
