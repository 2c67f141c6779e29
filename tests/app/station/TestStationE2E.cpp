// SPDX-License-Identifier: GPL-3.0-or-later
// End to end: `rimu simulate --pty --link PATH` on a real pseudo-terminal,
// the station's serial source connects by the typed path (QSerialPortInfo
// does not list ptys), frames arrive and are drawn; when the simulator goes
// away the station says so in one status line and, when a new simulator
// takes the same link, reconnects by itself.
#include <QFile>
#include <QProcess>
#include <QSettings>
#include <QTemporaryDir>
#include <QTest>

#include "live/LiveView.h"
#include "session/Session.h"
#include "station/HealthPanel.h"
#include "StationOnPort.h"
#include "station/MainWindow.h"

using namespace rimu;

class TestStationE2E : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  static bool startSim(QProcess& sim, const QString& link, const QStringList& extra = {}) {
    sim.start(QStringLiteral(RIMU_CLI),
              QStringList{"simulate", "--pty", "--link", link, "--profile", "static", "--seed", "5"} +
                  extra);
    return sim.waitForStarted(5000) && sim.waitForReadyRead(10000) &&
           QString::fromUtf8(sim.readLine()).startsWith("/dev/pts/");
  }

 private slots:
  void connectsToASimulatorByTypedPath() {
    const QString link = dir_.filePath("cube");
    QProcess sim;
    QVERIFY(startSim(sim, link));

    QSettings settings(dir_.filePath("e2e.ini"), QSettings::IniFormat);
    station::MainWindow w(settings);
    QVERIFY(test::showAndConnect(w, link));
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > 150, 20000);
    QCOMPARE(w.statusText(), "connected to serial " + link);
    const session::HealthSnapshot h = w.session().health();
    QCOMPARE(h.n_boards, 6);
    QCOMPARE(h.info.boards.size(), size_t(6));
    QCOMPARE(h.stats.crc_errors, uint64_t(0));
    QVERIFY(h.stim_samples > 0);
    QTRY_VERIFY_WITH_TIMEOUT(w.liveView()->visibleSeries() > 60, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(w.liveView()->plotFor("acc")->paintCount() > 0, 20000);

    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
    QTRY_VERIFY_WITH_TIMEOUT(w.statusText().startsWith("serial " + link + ": "), 10000);
    // One status line saying what happened and that it retries by itself.
    QVERIFY2(w.statusText().contains("; reconnecting every 0.5 s"), qPrintable(w.statusText()));
    QVERIFY(!w.statusText().contains('\n'));
    QCOMPARE(w.session().health().state, session::HealthSnapshot::Connecting);

    // A new simulator behind the same link: the station picks it up.
    const uint64_t before = w.session().health().stats.frames;
    QProcess sim2;
    QVERIFY(startSim(sim2, link));
    QTRY_COMPARE_WITH_TIMEOUT(w.statusText(), "connected to serial " + link, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > before + 100, 10000);
    QCOMPARE(w.session().health().state, session::HealthSnapshot::Streaming);
    w.disconnectSource();
    QTRY_COMPARE(w.session().health().state, session::HealthSnapshot::Idle);
    sim2.terminate();
    QVERIFY(sim2.waitForFinished(30000));
  }

  // Issue 17 items 2 and 3 on a real pty: the simulator is killed while
  // connected, then started again behind the same link (a new power-on: its
  // clock from 0, the boards cold again).
  //  - While it is away every board shows 0 Hz and "no data", and the panel
  //    says since when (the rates stood at 125 Hz, "ok", for ever).
  //  - After the automatic reconnect the fault detector learns the new
  //    stream: no healthy board of the static cube is isolated (with the old
  //    relative biases, learned on a warm cube, acc axes were taken out).
  void killedAndRestartedSimulator() {
    const QString link = dir_.filePath("cube2");
    QProcess sim;
    QVERIFY(startSim(sim, link, {"--speed", "50"}));
    QSettings settings(dir_.filePath("e2e2.ini"), QSettings::IniFormat);
    station::MainWindow w(settings);
    QVERIFY(test::showAndConnect(w, link, {1400, 900}));
    // Five minutes of device time: the boards warm up by several degrees.
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 300, 60000);
    station::HealthPanel* hp = w.healthPanel();
    QTRY_COMPARE_WITH_TIMEOUT(hp->cell(0, 4), QString("ok"), 5000);
    QCOMPARE(hp->silenceText(), QString());
    QCOMPARE(w.session().health().isolation_events, uint64_t(0));

    sim.kill();
    QVERIFY(sim.waitForFinished(30000));
    // The device's node goes, as on an unplug: the dead pty's number may be
    // handed to a test running beside this one (the link would follow it).
    QFile::remove(link);
    QTRY_COMPARE_WITH_TIMEOUT(w.session().health().state, session::HealthSnapshot::Connecting,
                              10000);
    QTRY_VERIFY_WITH_TIMEOUT(hp->silenceText().startsWith("No data since "), 10000);
    QVERIFY2(hp->silenceText().endsWith(": connecting"), qPrintable(hp->silenceText()));
    for (int b = 0; b < 6; ++b) {
      QCOMPARE(hp->cell(b, 0), QString("0.0"));
      QCOMPARE(hp->cell(b, 4), QString("no data"));
    }

    QProcess sim2;
    QVERIFY(startSim(sim2, link, {"--speed", "50"}));
    QTRY_COMPARE_WITH_TIMEOUT(w.session().health().state, session::HealthSnapshot::Streaming,
                              10000);
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 5 &&
                                 w.session().health().device_t_s < 250,
                             20000);
    // A minute of the new stream.
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 60, 30000);
    const session::HealthSnapshot h = w.session().health();
    QCOMPARE(h.state, session::HealthSnapshot::Streaming);
    for (int b = 0; b < 6; ++b)
      QVERIFY2(h.boards[size_t(b)].isolations == 0,
               qPrintable(QString("b%1: %2").arg(b + 1).arg(h.boards[size_t(b)].last_isolation)));
    QCOMPARE(h.isolation_events, uint64_t(0));
    QTRY_COMPARE_WITH_TIMEOUT(hp->cell(0, 4), QString("ok"), 5000);
    QCOMPARE(hp->silenceText(), QString());
    QCOMPARE(hp->isolationText(), QString());
    w.disconnectSource();
    QTRY_COMPARE(w.session().health().state, session::HealthSnapshot::Idle);
    sim2.terminate();
    QVERIFY(sim2.waitForFinished(30000));
  }

  void withoutReconnectALostLinkFails() {
    const QString link = dir_.filePath("cube3");
    QProcess sim;
    QVERIFY(startSim(sim, link));
    session::Session s;
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Serial;
    spec.path = link;
    spec.reconnect = false;
    s.connectTo(spec);
    QTRY_VERIFY_WITH_TIMEOUT(s.health().stats.frames > 50, 20000);
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
    QTRY_COMPARE_WITH_TIMEOUT(s.health().state, session::HealthSnapshot::Failed, 10000);
    QCOMPARE(s.health().message, "serial " + link + ": the device went away (unplugged?)");
  }
};

QTEST_MAIN(TestStationE2E)
#include "TestStationE2E.moc"
