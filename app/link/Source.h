// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Where bytes come from: the in-process demo device, a serial port (or
// pseudo-terminal) by path, a replay file. Replay is just another source
// (QGroundControl's LogReplayLink): everything after it is the same
// pipeline. A source lives on the pipeline thread and hands its bytes,
// synchronously, to a ByteSink there; it reports state with signals.
#include <QObject>
#include <QString>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/Result.h"

namespace rimu::link {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void onBytes(const uint8_t* p, size_t n) = 0;
  // Device time of the newest decoded frame, NaN before the first: replay
  // paces itself on it.
  virtual double deviceTime_s() const = 0;
};

class Source : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  void setSink(ByteSink* sink) { sink_ = sink; }
  // Starts delivering; opened() or failed() follows.
  virtual void open() = 0;
  virtual void close() = 0;
  virtual QString describe() const = 0;  // "demo device", "serial /dev/ttyACM0", ...
  // Bytes to the device (commands); sources that cannot send ignore them.
  virtual void write(const QByteArray&) {}

 signals:
  void opened();
  void failed(const QString& message);    // one line: what, where, why
  void finished(const QString& message);  // a clean end (end of file, end of the demo)
  // The link went away and the source tries to open it again by itself;
  // opened() follows when it is back.
  void reconnecting(const QString& message);

 protected:
  ByteSink* sink_ = nullptr;
};

// What the user chose.
struct SourceSpec {
  enum Kind { Demo, Serial, Replay, Network } kind = Demo;  // Network: path = tcp:// or udp:// URL
  QString path;                                             // serial port path or replay file
  double speed = 1.0;                                       // demo and replay: times real time
  qint32 baud = 115200;
  bool reconnect = true;   // serial: reopen by path after the device went away
  double silence_s = 3.0;  // serial: no byte for this long means the link is dead (the device
                           // sends DEVICE_INFO at least once a second, docs/protocol.md 2)
  double prefill_s = 0;    // demo: device seconds produced at once when opening
  double duration_s = 0;   // demo: device seconds in all (0: 24 h)
  QString profile = QStringLiteral("flight");  // demo motion
  quint64 seed = 1;
  std::vector<std::string> faults;  // demo: as `rimu simulate --fault`
  std::string sim_config_json;      // demo: a simulator configuration (docs/sim-config.md)
                                    // instead of the defaults, e.g. one board mounted wrong
};

std::unique_ptr<Source> makeSource(const SourceSpec& spec);

// What a --port names, for every command and the station: tcp://HOST:PORT or
// udp://HOST:PORT is a network source (NetworkSource.h), anything else a
// serial port or pseudo-terminal by path. A malformed network URL is an Error
// naming it and what is expected.
Result<SourceSpec> portSpec(const QString& text, qint32 baud = 115200);
// The --port help text: what portSpec accepts.
inline constexpr const char* kPortHelp =
    "serial port or pseudo-terminal by path (/dev/ttyACM0, /dev/pts/5, a 'rimu simulate --link' "
    "symlink), or a network stream tcp://HOST:PORT or udp://HOST:PORT";

}  // namespace rimu::link
