// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The device panel: which source (demo device, serial port by list or typed
// path, replay file), speed, connect/disconnect, and what the device said
// about itself (firmware, serial, boards, rate, references); the fusion's
// weight table and the calibration in use; replay controls (play/pause,
// speed 0.25x ... 100x or as fast as possible, a seek slider with position
// and duration in device time) while a recording is replayed.
#include <QWidget>
#include <vector>

#include "link/Source.h"
#include "session/Health.h"

class QCheckBox;
class QComboBox;
class QFormLayout;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSettings;
class QSlider;
class QStackedWidget;

namespace rimu::station {

class DevicePanel : public QWidget {
  Q_OBJECT
 public:
  // The link's state in the user's language ("streaming", "connecting", …).
  static QString stateText(int state);
  explicit DevicePanel(QWidget* parent = nullptr);
  link::SourceSpec spec() const;
  void setSpec(const link::SourceSpec& spec);
  void refreshPorts();
  // Called on the UI's tick with the latest health.
  void showHealth(const session::HealthSnapshot& h);
  bool connected() const { return connected_; }
  void showReplay(const session::HealthSnapshot& h);
  void save(QSettings& s) const;
  void restore(QSettings& s);

  // The replay speeds offered (x; 0: as fast as possible).
  static const std::vector<double>& replaySpeeds();
  QWidget* replayControls() const { return replayBox_; }

 signals:
  void connectRequested(const rimu::link::SourceSpec& spec);
  void disconnectRequested();
  void replayPlayRequested();
  void replayPauseRequested();
  void replaySpeedRequested(double x);  // 0: as fast as possible
  void replaySeekRequested(double t_s);  // device time

 private:
  QComboBox* kind_;
  QStackedWidget* pages_;
  QComboBox* port_;
  QCheckBox* reconnect_;
  QLineEdit* replay_;
  QDoubleSpinBox* speed_;
  QFormLayout* form_ = nullptr;
  QComboBox* profile_;  // demo motion
  QPushButton* connect_;
  QLabel *state_, *firmware_, *serial_, *boards_, *rate_, *refs_, *fusion_, *calibration_;
  QWidget* replayBox_;
  QPushButton* playPause_;
  QComboBox* replaySpeed_;
  QSlider* seek_;
  QLabel* position_;
  double replayStart_s_ = 0, replayEnd_s_ = 0;
  bool replayPaused_ = false;
  bool connected_ = false;
  uint32_t infoSeq_ = ~0u;
};

}  // namespace rimu::station
