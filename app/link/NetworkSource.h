// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A network source for a companion computer or a telemetry bridge that
// forwards the cube's byte stream (Qt Network). The bytes are the same as on
// the serial link, so everything after the source is the same pipeline.
//
//   tcp://HOST:PORT  connects to a TCP server on HOST:PORT and reads the
//                    stream; commands (write) go back over the connection.
//                    When the server goes away the source says so once and,
//                    with SourceSpec::reconnect, connects again every 0.5 s.
//   udp://HOST:PORT  binds HOST:PORT (0.0.0.0 or :: for every interface)
//                    and takes every datagram's payload as stream bytes, in
//                    arrival order (a lost datagram is a gap the decoder
//                    counts, as on a noisy serial line). Commands go to the
//                    peer the last datagram came from (none before the first).
#include <QHostAddress>
#include <QTcpSocket>
#include <QTimer>
#include <QUdpSocket>

#include "common/Result.h"
#include "link/Source.h"

namespace rimu::link {

struct NetworkAddress {
  enum Protocol { Tcp, Udp } protocol = Tcp;
  QString host;
  quint16 port = 0;
};
// "tcp://127.0.0.1:5760", "udp://0.0.0.0:14550", "tcp://[::1]:5760"; an Error
// names the text and what was expected.
Result<NetworkAddress> parseNetworkAddress(const QString& url);
bool isNetworkUrl(const QString& text);  // starts with tcp:// or udp://

class NetworkSource final : public Source {
  Q_OBJECT
 public:
  // spec.path holds the URL.
  explicit NetworkSource(const SourceSpec& spec, QObject* parent = nullptr);
  void open() override;
  void close() override;
  QString describe() const override;
  void write(const QByteArray& bytes) override;
  // TCP connection attempts since the source opened (the first included).
  int connectAttempts() const { return attempts_; }

 private:
  void deliver(const QByteArray& b);
  void onTcpError(QAbstractSocket::SocketError e);
  SourceSpec spec_;
  NetworkAddress addr_;
  QString parseError_;
  QTcpSocket tcp_;
  QUdpSocket udp_;
  QTimer retry_;
  bool announced_ = false;  // tcp: reconnecting() was emitted for this outage
  bool closing_ = false;
  int attempts_ = 0;
  QHostAddress peer_;
  quint16 peerPort_ = 0;
};

}  // namespace rimu::link
