// SPDX-License-Identifier: GPL-3.0-or-later
// The recorder end to end over real pseudo-terminals, as a bench uses it:
// `rimu simulate --pty --link L` -> `rimu record --port L`. At 10x real
// time no frame is lost; a SIGKILL of the recorder loses at most the last
// second and the file decodes without error; a simulator killed and
// restarted on the same link is survived with the gap in the manifest;
// SIGTERM ends the recorder cleanly; a corrupt manifest is a clear error.
#include <signal.h>

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QTemporaryDir>
#include <QTest>
#include <functional>

#include "CliRunner.h"
#include "CollectingSink.h"
#include "common/Time.h"
#include "protocol/RimuDecoder.h"
#include "record/Manifest.h"

using namespace rimu;

namespace {

struct Decoded {
  DecodeStats stats;
  uint64_t frames = 0;
  double first_t = kNaN, last_t = kNaN;
  uint32_t boards = 0;
};

class LastFrame final : public FrameSink {
 public:
  Decoded* d;
  void onSensorFrame(const SensorFrame& f) override {
    if (std::isnan(d->first_t)) d->first_t = f.t_s;
    d->last_t = f.t_s;
    d->boards = uint32_t(f.n_boards);
  }
};

Decoded decodeFile(const QString& path) {
  Decoded d;
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return d;
  const QByteArray b = f.readAll();
  RimuDecoder dec;
  LastFrame s;
  s.d = &d;
  dec.feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), s);
  dec.finish(s);
  d.stats = dec.stats();
  d.frames = d.stats.frames;
  return d;
}

record::Manifest readManifest(const QString& dir) {
  QFile f(dir + "/manifest.json");
  if (!f.open(QIODevice::ReadOnly)) return {};
  auto m = record::parseManifest(f.readAll().toStdString());
  if (!m) qWarning("%s", m.error().message.c_str());
  return m ? *m : record::Manifest{};
}

bool startSim(QProcess& p, const QString& link, double speed, QElapsedTimer* started = nullptr) {
  p.start(QStringLiteral(RIMU_CLI), {"simulate", "--pty", "--link", link, "--profile", "static",
                                     "--seed", "3", "--speed", QString::number(speed)});
  if (!p.waitForStarted(5000) || !p.waitForReadyRead(10000)) return false;
  if (started) started->start();
  return QString::fromUtf8(p.readLine()).trimmed().startsWith("/dev/pts/");
}

// What the recording holds so far (the recorder writes whole packets at most
// every 0.25 s): waited for, never timed.
bool waitForRecorded(const QString& dir, const std::function<bool(const Decoded&)>& done,
                     int timeout_ms = 60000) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < timeout_ms) {
    if (done(decodeFile(dir + "/stream.rimu"))) return true;
    QTest::qWait(50);  // poll interval, not a timing assumption
  }
  return false;
}
bool manifestHasEvent(const QString& dir, const std::string& kind) {
  for (const auto& e : readManifest(dir).events)
    if (e.kind == kind) return true;
  return false;
}

void startRecorder(QProcess& p, const QStringList& args) {
  p.setProcessChannelMode(QProcess::ForwardedErrorChannel);
  p.start(QStringLiteral(RIMU_CLI), QStringList{"record"} + args);
}

}  // namespace

class TestRecord : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void tenTimesRealTimeWithoutLoss() {
    const QString link = dir_.filePath("cube10"), out = dir_.filePath("s10");
    QProcess sim, rec;
    QVERIFY(startSim(sim, link, 10));
    startRecorder(rec, {"--port", link, "--out", out, "--duration", "6", "--quiet"});
    QVERIFY(rec.waitForFinished(30000));
    QCOMPARE(rec.exitStatus(), QProcess::NormalExit);
    QCOMPARE(rec.exitCode(), 0);
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));

    const Decoded d = decodeFile(out + "/stream.rimu");
    // 6 s at 10 x 125 Hz is 7500 frames; allow for the start-up.
    QVERIFY2(d.frames > 6000, qPrintable(QString::number(d.frames)));
    QCOMPARE(d.stats.gaps, uint64_t(0));  // no packet of any kind lost
    QCOMPARE(d.stats.lost_packets, uint64_t(0));
    QCOMPARE(d.stats.crc_errors, uint64_t(0));
    QCOMPARE(d.stats.truncated, uint64_t(0));
    QVERIFY2(d.last_t - d.first_t > 50, qPrintable(QString::number(d.last_t - d.first_t)));

    const record::Manifest m = readManifest(out);
    QVERIFY(m.complete);
    QVERIFY(m.stop_s && *m.stop_s - m.start_s >= 5.9);
    QVERIFY(m.stop_reason.find("duration") != std::string::npos);
    QVERIFY(m.gaps.empty());
    QVERIFY(m.device.has_value());
    QCOMPARE(m.device->boards.size(), size_t(6));
    QCOMPARE(m.frames, d.frames);
    QCOMPARE(m.bytes, uint64_t(QFileInfo(out + "/stream.rimu").size()));
    bool asked = false;
    for (const auto& e : m.events) asked |= e.kind == "command" && e.text == "GET_INFO: ok";
    QVERIFY(asked);  // the recorder asked for DEVICE_INFO and got its ACK
    // host-times.bin: magic + whole 16-byte records, offsets rising.
    QFile t(out + "/host-times.bin");
    QVERIFY(t.open(QIODevice::ReadOnly));
    const QByteArray tb = t.readAll();
    QVERIFY(tb.startsWith("RIMUHT1\n"));
    QCOMPARE((tb.size() - 8) % 16, 0);
    QVERIFY(tb.size() > 8 + 16 * 50);

    // Every command reads the session directory.
    const auto r = test::runCli({"decode", out, "--stats", "--csv", dir_.filePath("s10.csv")});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(test::statsOf(r.out + r.err).value("frames"), qulonglong(d.frames));
  }

  void sigkillLosesAtMostTheLastSecond() {
    const QString link = dir_.filePath("cube-kill"), out = dir_.filePath("skill");
    QProcess sim, rec;
    QVERIFY(startSim(sim, link, 1));
    startRecorder(rec, {"--port", link, "--out", out, "--quiet"});
    QVERIFY(rec.waitForStarted(5000));
    // Kill it once the file holds three seconds of the device's frames. What it
    // had on disk must survive whole; how much of its last 0.25 s buffer goes
    // is pinned by the recorder's unit test (time injected), not timed here.
    double onDisk_s = 0;
    QVERIFY(waitForRecorded(out, [&](const Decoded& d) {
      onDisk_s = d.last_t;
      return d.frames > 250 && d.last_t - d.first_t > 3.0;
    }));
    ::kill(pid_t(rec.processId()), SIGKILL);
    QVERIFY(rec.waitForFinished(30000));
    QCOMPARE(rec.exitStatus(), QProcess::CrashExit);
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));

    const Decoded d = decodeFile(out + "/stream.rimu");
    QVERIFY(d.frames > 200);
    QCOMPARE(d.stats.crc_errors, uint64_t(0));
    QCOMPARE(d.stats.truncated, uint64_t(0));  // written up to packet ends only
    QCOMPARE(d.stats.gaps, uint64_t(0));
    QVERIFY2(d.last_t >= onDisk_s,
             qPrintable(QString("last frame %1 s, on disk before the kill %2 s")
                            .arg(d.last_t)
                            .arg(onDisk_s)));
    const record::Manifest m = readManifest(out);
    QVERIFY(!m.complete);  // never closed
    QVERIFY(!m.stop_s);
    const auto r = test::runCli({"decode", out, "--stats", "--csv", dir_.filePath("skill.csv")});
    QCOMPARE(r.exitCode, 0);
    QCOMPARE(test::statsOf(r.out + r.err).value("crc_errors"), qulonglong(0));

    // Resuming appends to the same file; the pause is a gap.
    QProcess sim2, rec2;
    QVERIFY(startSim(sim2, link, 1));
    startRecorder(rec2, {"--port", link, "--out", out, "--resume", "--duration", "2", "--quiet"});
    QVERIFY(rec2.waitForFinished(20000));
    QCOMPARE(rec2.exitCode(), 0);
    sim2.terminate();
    QVERIFY(sim2.waitForFinished(30000));
    const record::Manifest m2 = readManifest(out);
    QVERIFY(m2.complete);
    QCOMPARE(m2.gaps.size(), size_t(1));
    QVERIFY(m2.gaps[0].reason.find("restarted") != std::string::npos);
    QVERIFY(decodeFile(out + "/stream.rimu").frames > d.frames + 150);
  }

  void simulatorRestartIsSurvived() {
    const QString link = dir_.filePath("cube-restart"), out = dir_.filePath("srestart");
    QProcess a, b, rec;
    QVERIFY(startSim(a, link, 1));
    startRecorder(rec, {"--port", link, "--out", out, "--quiet"});
    QVERIFY(rec.waitForStarted(5000));
    uint64_t fromA = 0;
    QVERIFY(waitForRecorded(out, [&](const Decoded& d) { return (fromA = d.frames) > 200; }));
    const double killed_s = hostNow_s();
    ::kill(pid_t(a.processId()), SIGKILL);  // the device vanishes, the link dangles
    QVERIFY(a.waitForFinished(30000));
    // Dangling for sure: the dead pty's number may be handed to a test
    // running beside this one, and the recorder would record that device.
    QFile::remove(link);
    QVERIFY(QFile::link(QStringLiteral("/dev/pts/rimu-gone"), link));
    // The recorder notices (the manifest says so at once), then a new pty
    // comes up behind the same name.
    QTRY_VERIFY_WITH_TIMEOUT(manifestHasEvent(out, "link-lost"), 30000);
    const double restarted_s = hostNow_s();
    QVERIFY(startSim(b, link, 1));
    QTRY_VERIFY_WITH_TIMEOUT(manifestHasEvent(out, "reconnected"), 30000);
    QVERIFY(waitForRecorded(out, [&](const Decoded& d) { return d.frames > fromA + 200; }));
    ::kill(pid_t(rec.processId()), SIGTERM);
    QVERIFY(rec.waitForFinished(10000));
    QCOMPARE(rec.exitStatus(), QProcess::NormalExit);
    QCOMPARE(rec.exitCode(), 0);
    b.terminate();
    QVERIFY(b.waitForFinished(30000));

    const record::Manifest m = readManifest(out);
    QVERIFY(m.complete);
    QCOMPARE(QString::fromStdString(m.stop_reason), QString("SIGTERM"));
    QCOMPARE(m.gaps.size(), size_t(1));
    const record::Gap& g = m.gaps[0];
    // The gap starts after the kill, before the restart, and ends after it.
    QVERIFY2(g.start_s >= killed_s - 0.01 && g.start_s <= restarted_s + 0.01 &&
                 g.end_s >= restarted_s - 0.01 && g.end_s > g.start_s,
             qPrintable(QString("gap %1..%2, killed %3, restarted %4")
                            .arg(g.start_s, 0, 'f', 3)
                            .arg(g.end_s, 0, 'f', 3)
                            .arg(killed_s, 0, 'f', 3)
                            .arg(restarted_s, 0, 'f', 3)));
    QVERIFY(!g.reason.empty());
    QVERIFY(g.stream_offset > 0 && g.stream_offset < m.bytes);
    const Decoded d = decodeFile(out + "/stream.rimu");
    // Both devices' frames are in the one file.
    QVERIFY2(d.frames > fromA + 200, qPrintable(QString::number(d.frames)));
    QCOMPARE(d.stats.crc_errors, uint64_t(0));  // whole packets only, at the join too
    QCOMPARE(d.stats.truncated, uint64_t(0));
  }

  void badInputIsAClearError() {
    // A corrupt manifest: every reader names the file and the problem.
    const QString out = dir_.filePath("corrupt");
    QVERIFY(QDir().mkpath(out));
    {
      QFile f(out + "/stream.rimu");
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("\x01\x02\x03\x00", 4);
      QFile m(out + "/manifest.json");
      QVERIFY(m.open(QIODevice::WriteOnly));
      m.write("{\"format\": \"rimu-session\", \"version\": 1, \"stream\": \"stream.ri");
    }
    auto r = test::runCli({"decode", out, "--stats"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("manifest.json") && r.err.contains("truncated"), qPrintable(r.err));
    QCOMPARE(r.err.trimmed().count('\n'), 0);  // one line
    r = test::runCli({"record", "--port", "/dev/null-nothing", "--out", out, "--resume"});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("manifest.json"), qPrintable(r.err));
    // A directory that already holds a recording is not overwritten.
    r = test::runCli({"record", "--port", "/dev/null-nothing", "--out", out});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("already holds a recording"), qPrintable(r.err));
    // A port that does not exist.
    r = test::runCli(
        {"record", "--port", dir_.filePath("no-such-port"), "--out", dir_.filePath("never")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("cannot open"), qPrintable(r.err));
    // Options.
    r = test::runCli({"record", "--out", dir_.filePath("x")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--port"));
    r = test::runCli({"record", "--port", "p", "--out", "o", "--duration", "-1"});
    QCOMPARE(r.exitCode, 2);
    r = test::runCli({"record", "--help"});
    QCOMPARE(r.exitCode, 0);
    for (const char* o : {"--port", "--baud", "--out", "--duration", "--resume", "--rate",
                          "--weights", "--silence", "example"})
      QVERIFY2(r.out.contains(o), o);
  }
};

QTEST_GUILESS_MAIN(TestRecord)
#include "TestRecord.moc"
