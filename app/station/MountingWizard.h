// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Tools > Check mounting…: the mounting / axis-sign wizard (issue #8 item 7).
// A thin QWizard over core/calib/MountingCheck: it asks for a turn about
// body +X, +Y and +Z in turn, shows what the check sees while the user turns
// (still / turning / the rotation so far / an ignored turn), moves on by
// itself when a turn counts, and ends with one row per board (gyro,
// accelerometer, magnetometer: OK or what is wrong, e.g. "axis y inverted",
// and the measured rotation matrices). The check runs as a tap on the
// session's pipeline thread behind a mutex (it is a few quaternion products
// per frame); the wizard reads a copy every 100 ms.
#include <QTimer>
#include <QWizard>
#include <memory>
#include <mutex>

#include "calib/MountingCheck.h"

class QLabel;
class QTableWidget;

namespace rimu::session {
class Session;
}

namespace rimu::station {

class MountingWizard : public QWizard {
  Q_OBJECT
 public:
  enum Page { Intro, StepX, StepY, StepZ, Result };
  // With a session the wizard taps its frames while open; without one (tests)
  // frames go to sink() directly.
  explicit MountingWizard(session::Session* session, QWidget* parent = nullptr);
  ~MountingWizard() override;

  FrameSink* sink();
  // A copy of the check's state (any thread).
  calib::MountingCheck check() const;
  QTableWidget* resultTable() const { return table_; }
  QString stepText(int step) const;
  // Shows the check's state and moves on past finished steps (the 100 ms
  // timer calls it; tests call it directly).
  void poll();

 private:
  class Tap;
  class StepPage;
  void showResult();
  session::Session* session_;
  std::unique_ptr<Tap> tap_;
  StepPage* steps_[3];
  QTableWidget* table_;
  QLabel* resultLabel_;
  QTimer poll_;
};

}  // namespace rimu::station
