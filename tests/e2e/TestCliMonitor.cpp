// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu monitor --port` on a real pseudo-terminal (issue #17 item 9): the
// text table of the simulated cube as it streams, an ALARM line when the
// simulator is killed midway (the link goes away, the data stop), an OK line
// when a new simulator comes up behind the same link, and a board alarm on the
// demo device with a dropout fault. Nothing sleeps: every step waits for the
// monitor's own output.
#include <signal.h>

#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <QTest>

using namespace std::chrono_literals;

namespace {

bool startSim(QProcess& p, const QString& link) {
  p.start(QStringLiteral(RIMU_CLI),
          {"simulate", "--pty", "--link", link, "--profile", "static", "--seed", "4"});
  if (!p.waitForStarted(5000) || !p.waitForReadyRead(10000)) return false;
  return QString::fromUtf8(p.readLine()).trimmed().startsWith("/dev/pts/");
}

// Rows of the table that show data: "   12.0     125     0     0 |  b1 ...".
int dataRows(const QString& out) {
  static const QRegularExpression row(QStringLiteral("^\\s+\\d+\\.\\d\\s+([1-9]\\d*)\\s+\\d+\\s+"
                                                     "\\d+ \\|\\s+b1 "),
                                      QRegularExpression::MultilineOption);
  int n = 0;
  for (auto it = row.globalMatch(out); it.hasNext(); it.next()) ++n;
  return n;
}

}  // namespace

class TestCliMonitor : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void realDeviceTableAndAlarmWhenTheSimulatorDies() {
    QVERIFY(dir_.isValid());
    const QString link = dir_.filePath("cube");
    QProcess sim, mon;
    QVERIFY(startSim(sim, link));
    QString out;
    QObject::connect(&mon, &QProcess::readyReadStandardOutput,
                     [&] { out += QString::fromUtf8(mon.readAllStandardOutput()); });
    mon.start(QStringLiteral(RIMU_CLI), {"monitor", "--port", link});
    QVERIFY(mon.waitForStarted(5000));
    // The table of the real stream: its header with the six boards, then rows with frames.
    QTRY_VERIFY2_WITH_TIMEOUT(dataRows(out) >= 2, qPrintable(out), 30000);
    QVERIFY2(out.contains("link: serial " + link + ": connected"), qPrintable(out));
    QVERIFY2(out.contains(" b6  |w| dps |f| g  T degC"), qPrintable(out));
    QVERIFY(!out.contains("ALARM"));

    // The simulator dies midway: the link's alarm, then the data alarm.
    ::kill(pid_t(sim.processId()), SIGKILL);
    QVERIFY(sim.waitForFinished(30000));
    // As an unplugged USB device's node goes, the dead simulator's link goes:
    // left dangling, it names a /dev/pts number that a test running beside
    // this one may get next, and the monitor would reconnect to that device.
    QFile::remove(link);
    QTRY_VERIFY2_WITH_TIMEOUT(out.contains("ALARM: no data since t = "),
                              qPrintable(out.right(600)), 30000);
    QVERIFY2(out.contains("ALARM: serial " + link + ": "), qPrintable(out));
    QVERIFY2(out.contains(" no data\n"), qPrintable(out));

    // A new simulator behind the same link: the monitor reconnects by itself.
    const int before = dataRows(out);
    QProcess sim2;
    QVERIFY(startSim(sim2, link));
    QTRY_VERIFY2_WITH_TIMEOUT(out.contains("OK: data again at t = "), qPrintable(out), 30000);
    QTRY_VERIFY2_WITH_TIMEOUT(dataRows(out) > before, qPrintable(out), 30000);

    // SIGTERM ends it cleanly with the totals line.
    mon.terminate();
    QVERIFY(mon.waitForFinished(10000));
    out += QString::fromUtf8(mon.readAllStandardOutput());
    QCOMPARE(mon.exitStatus(), QProcess::NormalExit);
    QCOMPARE(mon.exitCode(), 0);
    QVERIFY2(out.contains(QRegularExpression("\nframes=[1-9]\\d* crc_errors=0 ")), qPrintable(out));
    sim2.terminate();
    QVERIFY(sim2.waitForFinished(30000));
  }

  // Issue #17 item 12: --port takes the network specs the README lists. A TCP server that
  // sends a simulated recording is monitored like the pty; one that refuses is an alarm.
  void networkPortSpecs() {
    const QString rec = dir_.filePath("tcp.rimu");
    QProcess sim;
    sim.start(QStringLiteral(RIMU_CLI), {"simulate", "--duration", "20", "--out", rec});
    QVERIFY(sim.waitForFinished(60000) && sim.exitCode() == 0);
    QFile f(rec);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray bytes = f.readAll();
    QTcpServer server;
    QVERIFY(server.listen(QHostAddress::LocalHost));
    QObject::connect(&server, &QTcpServer::newConnection, [&] {
      QTcpSocket* c = server.nextPendingConnection();
      c->write(bytes);  // 20 device seconds at once: the monitor counts them in its first row
    });
    QProcess mon;
    QString out;
    QObject::connect(&mon, &QProcess::readyReadStandardOutput,
                     [&] { out += QString::fromUtf8(mon.readAllStandardOutput()); });
    const QString url = QStringLiteral("tcp://127.0.0.1:%1").arg(server.serverPort());
    mon.start(QStringLiteral(RIMU_CLI), {"monitor", "--port", url, "--no-start"});
    QVERIFY(mon.waitForStarted(5000));
    QTRY_VERIFY2_WITH_TIMEOUT(dataRows(out) >= 1, qPrintable(out), 30000);
    QVERIFY2(out.contains("RIMU monitor: tcp 127.0.0.1:"), qPrintable(out));
    mon.terminate();
    QVERIFY(mon.waitForFinished(10000));
    QCOMPARE(mon.exitCode(), 0);
    // Nobody listening: the link's alarm, not "cannot open" a serial port of that name.
    server.close();
    QProcess none;
    none.start(QStringLiteral(RIMU_CLI), {"monitor", "--port", url, "--duration", "2"});
    QVERIFY(none.waitForFinished(30000));
    const QString o = QString::fromUtf8(none.readAllStandardOutput());
    QCOMPARE(none.exitCode(), 0);
    QVERIFY2(o.contains("ALARM: tcp 127.0.0.1:") && o.contains("reconnecting"), qPrintable(o));
    QVERIFY(!o.contains("cannot open"));
  }

  void portThatCannotOpenIsOneLineAndExit1() {
    QProcess mon;
    mon.start(QStringLiteral(RIMU_CLI), {"monitor", "--port", dir_.filePath("no-such-tty")});
    QVERIFY(mon.waitForFinished(30000));
    QCOMPARE(mon.exitCode(), 1);
    const QString err = QString::fromUtf8(mon.readAllStandardError());
    QVERIFY2(err.contains("rimu monitor: serial " + dir_.filePath("no-such-tty") +
                          ": cannot open"),
             qPrintable(err));
    // Neither a source nor both.
    mon.start(QStringLiteral(RIMU_CLI), {"monitor"});
    QVERIFY(mon.waitForFinished(30000));
    QCOMPARE(mon.exitCode(), 2);
  }

  void boardFailureAlarm() {
    QProcess mon;
    mon.start(QStringLiteral(RIMU_CLI),
              {"monitor", "--demo", "--profile", "static", "--speed", "50", "--duration", "8",
               "--fault", "b3:dropout@2+3"});
    QVERIFY(mon.waitForFinished(60000));
    QCOMPARE(mon.exitCode(), 0);
    const QString out = QString::fromUtf8(mon.readAllStandardOutput());
    QVERIFY2(out.contains("ALARM: b3 failed at t = 3.0 s: no valid sample in 125 frames"),
             qPrintable(out));
    QVERIFY2(out.contains("OK: b3 valid again at t = 6.0 s"), qPrintable(out));
    QVERIFY(!out.contains("ALARM: b1") && !out.contains("ALARM: no data"));
  }
};

QTEST_GUILESS_MAIN(TestCliMonitor)
#include "TestCliMonitor.moc"
