// SPDX-License-Identifier: GPL-3.0-or-later
// The network source against a local QTcpServer and QUdpSocket: bytes arrive
// unchanged and in order, commands go back, a TCP server that goes away is
// one reconnecting() message and the source is back when the server is.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <QNetworkDatagram>
#include <QSignalSpy>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTest>
#include <QUdpSocket>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>

#include "link/NetworkSource.h"

using namespace rimu::link;

namespace {
// A TCP socket on 127.0.0.1 with SO_REUSEPORT, bound (to *port, or to a port
// the kernel chooses when it is 0) but not listening; -1 on error.
int reuseSocket(quint16* port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  const int one = 1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(*port);
  socklen_t len = sizeof a;
  if (::setsockopt(fd, SOL_SOCKET, SO_REUSEPORT, &one, sizeof one) != 0 ||
      ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ::close(fd);
    return -1;
  }
  *port = ntohs(a.sin_port);
  return fd;
}
int reusePortSocket(quint16* port) {
  *port = 0;
  return reuseSocket(port);
}
// `server` listens on `port` (held by a reusePortSocket) through its own socket.
bool listenOn(QTcpServer& server, quint16 port) {
  server.close();
  quint16 p = port;
  const int fd = reuseSocket(&p);
  if (fd < 0 || ::listen(fd, 8) != 0) return false;
  return server.setSocketDescriptor(fd);
}

struct Bytes : ByteSink {
  QByteArray got;
  void onBytes(const uint8_t* p, size_t n) override {
    got.append(reinterpret_cast<const char*>(p), qsizetype(n));
  }
  double deviceTime_s() const override { return std::numeric_limits<double>::quiet_NaN(); }
};
QByteArray pattern(int n, int seed) {
  QByteArray b(n, 0);
  for (int i = 0; i < n; ++i) b[i] = char((i * 131 + seed) & 0xff);
  return b;
}
SourceSpec netSpec(const QString& url, bool reconnect = true) {
  SourceSpec s;
  s.kind = SourceSpec::Network;
  s.path = url;
  s.reconnect = reconnect;
  return s;
}
}  // namespace

class TestNetworkSource : public QObject {
  Q_OBJECT
 private slots:
  void parsesAddresses() {
    auto a = parseNetworkAddress("tcp://127.0.0.1:5760");
    QVERIFY(a.ok());
    QCOMPARE(a->protocol, NetworkAddress::Tcp);
    QCOMPARE(a->host, QString("127.0.0.1"));
    QCOMPARE(a->port, quint16(5760));
    auto u = parseNetworkAddress("udp://[::1]:14550");
    QVERIFY(u.ok());
    QCOMPARE(u->protocol, NetworkAddress::Udp);
    QCOMPARE(u->host, QString("::1"));
    for (const char* bad :
         {"tcp://127.0.0.1", "http://x:1", "tcp://:5", "udp://h:99999", "tcp://h:12/path"}) {
      auto r = parseNetworkAddress(bad);
      QVERIFY2(!r.ok(), bad);
      QVERIFY(QString::fromStdString(r.error().message).contains(bad));
    }
    // The factory makes one; a bad URL fails on open with the reason.
    auto src = makeSource(netSpec("tcp://nowhere"));
    QVERIFY(src);
    QSignalSpy failed(src.get(), &Source::failed);
    src->open();
    QCOMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(0).toString().contains("port"));
  }

  void tcpDeliversBytesInOrderAndSendsCommands() {
    QTcpServer server;
    QVERIFY(server.listen(QHostAddress::LocalHost, 0));
    auto src = makeSource(netSpec(QString("tcp://127.0.0.1:%1").arg(server.serverPort())));
    Bytes sink;
    src->setSink(&sink);
    QSignalSpy opened(src.get(), &Source::opened);
    src->open();
    QVERIFY(server.waitForNewConnection(5000));
    QTcpSocket* peer = server.nextPendingConnection();
    QTRY_COMPARE(opened.count(), 1);
    const QByteArray sent = pattern(200000, 7);
    for (int off = 0; off < sent.size(); off += 1500) peer->write(sent.mid(off, 1500));
    peer->flush();
    QTRY_COMPARE_WITH_TIMEOUT(sink.got.size(), sent.size(), 10000);
    QCOMPARE(sink.got, sent);
    src->write("START\n");
    QTRY_VERIFY(peer->bytesAvailable() >= 6 || peer->waitForReadyRead(100));
    QCOMPARE(peer->readAll(), QByteArray("START\n"));
    QCOMPARE(src->describe(), QString("tcp 127.0.0.1:%1").arg(server.serverPort()));
    src->close();
  }

  void tcpReconnectsAfterTheServerWentAway() {
    // The port stays ours for the whole test (issue 16: nothing re-bound by a
    // race): a bound, never listening socket holds it while the server is
    // away, so connections are refused; both use SO_REUSEPORT.
    quint16 port = 0;
    const int holder = reusePortSocket(&port);
    QVERIFY2(holder >= 0, strerror(errno));
    QTcpServer server;
    QVERIFY(listenOn(server, port));
    auto src = makeSource(netSpec(QString("tcp://127.0.0.1:%1").arg(port)));
    Bytes sink;
    src->setSink(&sink);
    QSignalSpy opened(src.get(), &Source::opened);
    QSignalSpy reconnecting(src.get(), &Source::reconnecting);
    QSignalSpy failed(src.get(), &Source::failed);
    src->open();
    QVERIFY(server.waitForNewConnection(5000));
    QTcpSocket* peer = server.nextPendingConnection();
    QTRY_COMPARE(opened.count(), 1);
    peer->write("one");
    QTRY_COMPARE(sink.got, QByteArray("one"));
    // The bridge quits: one message, then quiet retries every 0.5 s.
    server.close();
    peer->close();
    QTRY_COMPARE(reconnecting.count(), 1);
    // Three refused retries later: still the one message, no failure.
    auto* net = qobject_cast<NetworkSource*>(src.get());
    QVERIFY(net);
    const int attempts = net->connectAttempts();
    QTRY_VERIFY_WITH_TIMEOUT(net->connectAttempts() >= attempts + 3, 20000);
    QCOMPARE(reconnecting.count(), 1);
    QCOMPARE(failed.count(), 0);
    // Back on the same port: the source picks it up by itself.
    QVERIFY(listenOn(server, port));
    QTRY_VERIFY_WITH_TIMEOUT(server.hasPendingConnections(), 5000);  // event loop runs the retries
    peer = server.nextPendingConnection();
    QTRY_COMPARE(opened.count(), 2);
    peer->write("two");
    QTRY_COMPARE(sink.got, QByteArray("onetwo"));
    src->close();
    ::close(holder);
  }

  void tcpWithoutReconnectFailsOnce() {
    quint16 port = 0;
    const int holder = reusePortSocket(&port);  // bound, never listening: refused
    QVERIFY2(holder >= 0, strerror(errno));
    auto src = makeSource(netSpec(QString("tcp://127.0.0.1:%1").arg(port), false));
    QSignalSpy failed(src.get(), &Source::failed);
    src->open();
    QTRY_COMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(0).toString().contains(QString::number(port)));
    ::close(holder);
  }

  void udpTakesDatagramsAndAnswersTheSender() {
    // Find a free port, then let the source bind it.
    quint16 port = 0;
    {
      QUdpSocket probe;
      QVERIFY(probe.bind(QHostAddress::LocalHost, 0));
      port = probe.localPort();
    }
    auto src = makeSource(netSpec(QString("udp://127.0.0.1:%1").arg(port)));
    Bytes sink;
    src->setSink(&sink);
    QSignalSpy opened(src.get(), &Source::opened);
    src->open();
    QCOMPARE(opened.count(), 1);
    QUdpSocket bridge;
    QVERIFY(bridge.bind(QHostAddress::LocalHost, 0));
    QByteArray sent;
    for (int i = 0; i < 50; ++i) {
      const QByteArray d = pattern(400, i);
      sent += d;
      bridge.writeDatagram(d, QHostAddress::LocalHost, port);
      // One at a time (UDP may reorder): the next goes when this one is in.
      QTRY_COMPARE_WITH_TIMEOUT(sink.got.size(), sent.size(), 5000);
    }
    QTRY_COMPARE_WITH_TIMEOUT(sink.got.size(), sent.size(), 5000);
    QCOMPARE(sink.got, sent);
    src->write("STOP\n");
    QTRY_VERIFY(bridge.hasPendingDatagrams());
    QCOMPARE(bridge.receiveDatagram().data(), QByteArray("STOP\n"));
    // A second bind of the same port fails with a clear message.
    auto other = makeSource(netSpec(QString("udp://127.0.0.1:%1").arg(port)));
    QSignalSpy failed(other.get(), &Source::failed);
    other->open();
    QCOMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(0).toString().contains("cannot bind"));
    src->close();
  }
};

QTEST_GUILESS_MAIN(TestNetworkSource)
#include "TestNetworkSource.moc"
