// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// The station's command channel to the device: link::Commander (rec's
// command layer: packet building, ACK matching, timeouts, weight upload with
// CRC check and read-back) on the UI thread, its bytes through the session's
// source (Session::write), the ACKs from a tap on the pipeline queued back
// to the UI thread, a 100 ms timer for the timeouts.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <memory>

#include "link/Commander.h"

namespace rimu::session {
class Session;
}

namespace rimu::station {

class DeviceCommands final : public QObject {
  Q_OBJECT
 public:
  explicit DeviceCommands(session::Session& session, QObject* parent = nullptr);
  ~DeviceCommands() override;
  // UPLOAD_WEIGHTS, CRC, READ_WEIGHTS, comparison; uploadDone() follows.
  void uploadWeights(const QByteArray& blob);
  // READ_WEIGHTS: the blob the device holds; weightsRead() follows (ok
  // false with the reason: no answer, unsupported, ...).
  void readWeights();
  size_t pending() const { return commander_.pending(); }

 signals:
  void uploadDone(bool ok, const QString& message);
  void weightsRead(bool ok, const QByteArray& blob, const QString& message);

 private:
  class Tap;
  double now_s() const { return double(clock_.nsecsElapsed()) * 1e-9; }
  session::Session& session_;
  link::Commander commander_;
  std::unique_ptr<Tap> tap_;
  QTimer poll_;
  QElapsedTimer clock_;
};

}  // namespace rimu::station
