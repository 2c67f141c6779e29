// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A host on a device's pty or serial port through Qt SerialPort, as the
// station uses it: reads and decodes until a condition holds, sends commands
// and waits for their ACK. Used by the e2e tests of the virtual device and of
// the emulated firmware.
#include <QElapsedTimer>
#include <QSerialPort>
#include <QString>

#include <algorithm>
#include <functional>
#include <vector>

#include "CollectingSink.h"
#include "protocol/RimuDecoder.h"

namespace rimu::test {

template <class Sink = CollectingSink>
class PtyClient {
 public:
  // dropStale: discard what the port already holds from before (e.g. bytes an
  // emulator wrote after the last reader went away: not this reader's stream).
  explicit PtyClient(const QString& path, bool dropStale = false) {
    port_.setPortName(path);
    ok_ = port_.open(QIODevice::ReadWrite);
    if (ok_) port_.setBaudRate(QSerialPort::Baud115200);
    if (ok_ && dropStale) port_.clear(QSerialPort::Input);
  }
  bool ok() const { return ok_; }
  QString error() const { return port_.errorString(); }

  // Reads and decodes until `done` holds; the time-out only stops a broken
  // test (the device is waited for, never timed).
  bool pumpUntil(const std::function<bool()>& done, int timeout_ms = 30000) {
    QElapsedTimer t;
    t.start();
    while (!done()) {
      if (t.elapsed() > timeout_ms) return false;
      if (port_.waitForReadyRead(20)) {
        const QByteArray b = port_.readAll();
        dec_.feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), sink_);
      }
    }
    return true;
  }
  // Sends a command and waits for its ACK.
  const Ack* command(uint8_t type, const std::vector<uint8_t>& args = {}) {
    uint8_t pkt[RIMU_MAX_PACKET], wire[RIMU_MAX_WIRE];
    const uint32_t seq = seq_++;
    const size_t n = rimu_build_command(pkt, sizeof pkt, seq, 0, type, args.data(), args.size());
    const size_t w = rimu_frame_packet(pkt, n, wire, sizeof wire);
    port_.write(reinterpret_cast<const char*>(wire), qint64(w));
    port_.waitForBytesWritten(1000);
    const Ack* found = nullptr;
    pumpUntil([&] {
      for (const Ack& a : sink_.acks)
        if (a.cmd_seq == seq && a.cmd_type == type) found = &a;
      return found != nullptr;
    });
    return found;
  }
  // Packets of a kind sent after device packet `seq` (the device has one
  // counter for everything it sends: docs/protocol.md section 1).
  template <class T>
  static size_t after(const std::vector<T>& v, uint32_t seq) {
    return size_t(std::count_if(v.begin(), v.end(), [&](const T& x) { return x.seq > seq; }));
  }
  Sink sink_;
  RimuDecoder dec_;

 private:
  QSerialPort port_;
  bool ok_ = false;
  uint32_t seq_ = 100;
};

}  // namespace rimu::test
