// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The device panel: which source (demo device, serial port by list or typed
// path, replay file), speed, connect/disconnect, and what the device said
// about itself (firmware, serial, boards, rate, references).
#include <QWidget>

#include "link/Source.h"
#include "session/Health.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSettings;
class QStackedWidget;

namespace rimu::station {

class DevicePanel : public QWidget {
  Q_OBJECT
 public:
  explicit DevicePanel(QWidget* parent = nullptr);
  link::SourceSpec spec() const;
  void setSpec(const link::SourceSpec& spec);
  void refreshPorts();
  // Called on the UI's tick with the latest health.
  void showHealth(const session::HealthSnapshot& h);
  bool connected() const { return connected_; }
  void save(QSettings& s) const;
  void restore(QSettings& s);

 signals:
  void connectRequested(const rimu::link::SourceSpec& spec);
  void disconnectRequested();

 private:
  QComboBox* kind_;
  QStackedWidget* pages_;
  QComboBox* port_;
  QCheckBox* reconnect_;
  QLineEdit* replay_;
  QDoubleSpinBox* speed_;
  QComboBox* profile_;  // demo motion
  QPushButton* connect_;
  QLabel *state_, *firmware_, *serial_, *boards_, *rate_, *refs_;
  bool connected_ = false;
  uint32_t infoSeq_ = ~0u;
};

}  // namespace rimu::station
