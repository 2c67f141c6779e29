// SPDX-License-Identifier: GPL-3.0-or-later
// rimu-station's command line: every option, every refusal as one line,
// and the executable's exit codes.
#include <QProcess>
#include <QTest>

#include "station/StationOptions.h"

using namespace rimu::station;

class TestStationOptions : public QObject {
  Q_OBJECT

  static QString errorOf(const QStringList& a) {
    auto r = parseStationOptions(a);
    return r ? QString() : QString::fromStdString(r.error().message);
  }

 private slots:
  void parsesEveryOption() {
    auto r = parseStationOptions({"--replay", "/tmp/x.bin", "--speed", "4", "--settings", "s.ini"});
    QVERIFY(r);
    QCOMPARE(int(r->start), int(StationOptions::Start::Replay));
    QCOMPARE(r->path, QString("/tmp/x.bin"));
    QCOMPARE(r->speed, 4.0);
    QCOMPARE(r->settings, QString("s.ini"));
    r = parseStationOptions({"--port", "/dev/pts/3"});
    QVERIFY(r && r->start == StationOptions::Start::Port && r->path == "/dev/pts/3");
    r = parseStationOptions({"--benchmark-live", "20"});
    QVERIFY(r && r->benchmark_s == 20.0);
    r = parseStationOptions({"--demo", "-platform", "offscreen", "-style", "fusion"});
    QVERIFY(r && r->start == StationOptions::Start::Demo);  // Qt's options are Qt's
    r = parseStationOptions({});
    QVERIFY(r && r->start == StationOptions::Start::None && r->speed == 1.0);
    QVERIFY(r->profile.isEmpty());
    r = parseStationOptions({"--demo", "--profile", "static"});
    QVERIFY(r && r->profile == "static");
    r = parseStationOptions({"--demo", "--sim-config", "flipped.json"});
    QVERIFY(r && r->sim_config == "flipped.json");
    QVERIFY(stationUsage().contains("--sim-config FILE"));
    r = parseStationOptions({"--demo", "--no-opengl"});
    QVERIFY(r && r->no_opengl && r->start == StationOptions::Start::Demo);
    QVERIFY(!parseStationOptions({"--demo"})->no_opengl);
    QVERIFY(stationUsage().contains("--no-opengl"));
    QVERIFY(stationUsage().contains("never uses OpenGL"));
    r = parseStationOptions({"--demo", "--tool", "mounting"});
    QVERIFY(r && r->tool == "mounting");
    QVERIFY(stationUsage().contains("--tool NAME"));
    r = parseStationOptions({"--weights", "w.json"});
    QVERIFY(r && r->weights == "w.json");
    QCOMPARE(errorOf({"--weights"}),
             QString("rimu-station: --weights needs a file (a weight table: json, C header or "
                     "blob) (see rimu-station --help)"));
  }

  void refusesBadOptionsWithOneLine() {
    const QString tail = " (see rimu-station --help)";
    QCOMPARE(errorOf({"--bogus"}), "rimu-station: unknown option '--bogus'" + tail);
    QCOMPARE(errorOf({"extra"}), "rimu-station: unexpected argument 'extra'" + tail);
    QCOMPARE(errorOf({"--port"}), "rimu-station: --port needs a path" + tail);
    QCOMPARE(errorOf({"--speed", "fast"}),
             "rimu-station: --speed: expected a number from 0.01 to 1000, got 'fast'" + tail);
    QCOMPARE(errorOf({"--speed", "0"}),
             "rimu-station: --speed: expected a number from 0.01 to 1000, got '0'" + tail);
    QCOMPARE(errorOf({"--speed"}), "rimu-station: --speed needs a value" + tail);
    QCOMPARE(errorOf({"--demo", "--port", "/dev/ttyACM0"}),
             "rimu-station: give only one of --demo, --port and --replay" + tail);
    QCOMPARE(errorOf({"--benchmark-live", "5", "--replay", "f"}),
             "rimu-station: --benchmark-live runs on the demo device; drop --port/--replay" + tail);
    QCOMPARE(errorOf({"--demo", "--profile", "walk"}),
             "rimu-station: --profile: expected static, turntable, tumble or flight" + tail);
    QCOMPARE(errorOf({"--replay", "f", "--profile", "static"}),
             "rimu-station: --profile applies to --demo only" + tail);
    QCOMPARE(errorOf({"--port", "/dev/ttyACM0", "--sim-config", "c.json"}),
             "rimu-station: --sim-config applies to --demo only" + tail);
    QCOMPARE(errorOf({"--demo", "--sim-config"}),
             "rimu-station: --sim-config needs a file (a simulator configuration JSON)" + tail);
    QCOMPARE(errorOf({"--demo", "--tool", "psd"}),
             "rimu-station: --tool: expected mounting (the mounting and axis-sign check wizard)" +
                 tail);
    QCOMPARE(errorOf({"--port", "/dev/ttyACM0", "--speed", "2"}),
             "rimu-station: --speed applies to --demo and --replay, not to a serial port" + tail);
  }

  void executableExitCodes() {
    QProcess p;
    p.start(QStringLiteral(RIMU_STATION), {"--speed", "-3"});
    QVERIFY(p.waitForFinished(30000));
    QCOMPARE(p.exitCode(), 2);
    const QString err = QString::fromUtf8(p.readAllStandardError());
    QCOMPARE(err, QString("rimu-station: --speed: expected a number from 0.01 to 1000, got '-3' "
                          "(see rimu-station --help)\n"));
    p.start(QStringLiteral(RIMU_STATION), {"--version"});
    QVERIFY(p.waitForFinished(30000));
    QCOMPARE(p.exitCode(), 0);
    QCOMPARE(QString::fromUtf8(p.readAllStandardOutput()),
             QString("rimu-station " RIMU_VERSION "\n"));
    p.start(QStringLiteral(RIMU_STATION), {"--help"});
    QVERIFY(p.waitForFinished(30000));
    QCOMPARE(p.exitCode(), 0);
    QVERIFY(QString::fromUtf8(p.readAllStandardOutput()).contains("--benchmark-live S"));
  }

  void calibrationOption() {
    auto r = parseStationOptions({"--demo", "--calibration", "cube7.json"});
    QVERIFY(r);
    QCOMPARE(r->calibration, QString("cube7.json"));
    QVERIFY(errorOf({"--calibration"}).startsWith(
        "rimu-station: --calibration needs a file (CAL.json from rimu calibrate)"));
    QVERIFY(stationUsage().contains("--calibration CAL"));
    // A file that cannot be read: one line on stderr, exit code 2 (offscreen: no display needed).
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("QT_QPA_PLATFORM", "offscreen");
    p.setProcessEnvironment(env);
    p.start(QStringLiteral(RIMU_STATION),
            {"--calibration", "/nonexistent/cal.json", "--settings", "/tmp/rimu-live-test.ini"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 2);
    const QString err = QString::fromUtf8(p.readAllStandardError());
    QVERIFY2(err.contains("rimu-station: --calibration: cannot open /nonexistent/cal.json"),
             qPrintable(err));
  }
};

QTEST_APPLESS_MAIN(TestStationOptions)
#include "TestStationOptions.moc"
