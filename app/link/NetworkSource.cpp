// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/NetworkSource.h"

#include <QLoggingCategory>
#include <QNetworkDatagram>
#include <QUrl>

namespace rimu::link {

namespace {
Q_LOGGING_CATEGORY(lcNetwork, "rimu.link.network", QtWarningMsg)

// Reconnect attempts after a TCP server went away: issue #7 asks for about
// every 0.5 s, as for the serial link.
constexpr int kRetryMs = 500;
}  // namespace

bool isNetworkUrl(const QString& text) {
  return text.startsWith(QLatin1String("tcp://")) || text.startsWith(QLatin1String("udp://"));
}

Result<NetworkAddress> parseNetworkAddress(const QString& url) {
  const std::string what = "network address '" + url.toStdString() + "'";
  if (!isNetworkUrl(url)) return Error{what + ": expected tcp://HOST:PORT or udp://HOST:PORT"};
  const QUrl u(url, QUrl::StrictMode);
  if (!u.isValid() || u.host().isEmpty())
    return Error{what + ": expected a host, e.g. tcp://127.0.0.1:5760"};
  if (u.port() <= 0)
    return Error{what + ": expected a port 1..65535 after the host, e.g. udp://0.0.0.0:14550"};
  if (!u.path().isEmpty() && u.path() != QLatin1String("/"))
    return Error{what + ": unexpected path '" + u.path().toStdString() + "'"};
  NetworkAddress a;
  a.protocol = u.scheme() == QLatin1String("udp") ? NetworkAddress::Udp : NetworkAddress::Tcp;
  a.host = u.host();
  a.port = quint16(u.port());
  return a;
}

NetworkSource::NetworkSource(const SourceSpec& spec, QObject* parent)
    : Source(parent), spec_(spec), tcp_(this), udp_(this) {
  auto a = parseNetworkAddress(spec.path);
  if (a)
    addr_ = *a;
  else
    parseError_ = QString::fromStdString(a.error().message);

  connect(&tcp_, &QTcpSocket::readyRead, this, [this] { deliver(tcp_.readAll()); });
  connect(&tcp_, &QTcpSocket::connected, this, [this] {
    retry_.stop();
    announced_ = false;
    qCInfo(lcNetwork, "%s: connected", qPrintable(describe()));
    emit opened();
  });
  connect(&tcp_, &QTcpSocket::errorOccurred, this, &NetworkSource::onTcpError);
  connect(&udp_, &QUdpSocket::readyRead, this, [this] {
    while (udp_.hasPendingDatagrams()) {
      const QNetworkDatagram d = udp_.receiveDatagram();
      peer_ = d.senderAddress();
      peerPort_ = quint16(d.senderPort());
      deliver(d.data());
    }
  });
  retry_.setInterval(kRetryMs);
  retry_.setSingleShot(true);
  connect(&retry_, &QTimer::timeout, this, [this] {
    tcp_.abort();
    ++attempts_;
    tcp_.connectToHost(addr_.host, addr_.port);
  });
}

QString NetworkSource::describe() const {
  return addr_.protocol == NetworkAddress::Udp ? tr("udp %1:%2").arg(addr_.host).arg(addr_.port)
                                               : tr("tcp %1:%2").arg(addr_.host).arg(addr_.port);
}

void NetworkSource::deliver(const QByteArray& b) {
  if (sink_ && !b.isEmpty())
    sink_->onBytes(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()));
}

void NetworkSource::open() {
  closing_ = false;
  if (!parseError_.isEmpty()) {
    emit failed(parseError_);
    return;
  }
  if (addr_.protocol == NetworkAddress::Udp) {
    QHostAddress host;
    if (!host.setAddress(addr_.host)) {
      emit failed(tr("%1: udp needs a numeric local address to bind (0.0.0.0 for every "
                     "interface), not '%2'")
                      .arg(describe(), addr_.host));
      return;
    }
    if (!udp_.bind(host, addr_.port)) {
      emit failed(tr("%1: cannot bind: %2").arg(describe(), udp_.errorString()));
      return;
    }
    emit opened();
    return;
  }
  announced_ = false;
  ++attempts_;
  tcp_.connectToHost(addr_.host, addr_.port);  // connected() or errorOccurred() follows
}

void NetworkSource::close() {
  closing_ = true;
  retry_.stop();
  tcp_.abort();
  udp_.close();
}

void NetworkSource::write(const QByteArray& bytes) {
  if (addr_.protocol == NetworkAddress::Tcp) {
    if (tcp_.state() == QAbstractSocket::ConnectedState) tcp_.write(bytes);
  } else if (peerPort_ != 0) {
    udp_.writeDatagram(bytes, peer_, peerPort_);
  }
}

void NetworkSource::onTcpError(QAbstractSocket::SocketError) {
  if (closing_) return;
  const QString why = tcp_.errorString();
  qCInfo(lcNetwork, "%s: %s", qPrintable(describe()), qPrintable(why));
  if (!spec_.reconnect) {
    emit failed(tr("%1: %2").arg(describe(), why));
    return;
  }
  // One message per outage (the first refused connection or the loss of an
  // open one); quiet retries follow until connected() says it is back.
  if (!announced_) {
    announced_ = true;
    emit reconnecting(tr("%1: %2; reconnecting").arg(describe(), why));
  }
  if (!retry_.isActive()) retry_.start();
}

}  // namespace rimu::link
