// SPDX-License-Identifier: GPL-3.0-or-later
// The network source against a local QTcpServer and QUdpSocket: bytes arrive
// unchanged and in order, commands go back, a TCP server that goes away is
// one reconnecting() message and the source is back when the server is.
#include <QNetworkDatagram>
#include <QSignalSpy>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTest>
#include <QUdpSocket>
#include <cmath>
#include <limits>

#include "link/NetworkSource.h"

using namespace rimu::link;

namespace {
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
    QTcpServer server;
    QVERIFY(server.listen(QHostAddress::LocalHost, 0));
    const quint16 port = server.serverPort();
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
    QTest::qWait(1600);  // ~3 refused retries
    QCOMPARE(reconnecting.count(), 1);
    QCOMPARE(failed.count(), 0);
    // Back on the same port: the source picks it up by itself.
    QVERIFY(server.listen(QHostAddress::LocalHost, port));
    QTRY_VERIFY_WITH_TIMEOUT(server.hasPendingConnections(), 5000);  // event loop runs the retries
    peer = server.nextPendingConnection();
    QTRY_COMPARE(opened.count(), 2);
    peer->write("two");
    QTRY_COMPARE(sink.got, QByteArray("onetwo"));
    src->close();
  }

  void tcpWithoutReconnectFailsOnce() {
    QTcpServer server;
    QVERIFY(server.listen(QHostAddress::LocalHost, 0));
    const quint16 port = server.serverPort();
    server.close();  // nobody listens there now
    auto src = makeSource(netSpec(QString("tcp://127.0.0.1:%1").arg(port), false));
    QSignalSpy failed(src.get(), &Source::failed);
    src->open();
    QTRY_COMPARE(failed.count(), 1);
    QVERIFY(failed.at(0).at(0).toString().contains(QString::number(port)));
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
      QTest::qWait(1);  // keep them in order on the loopback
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
