// SPDX-License-Identifier: GPL-3.0-or-later
// The station's session features on the pipeline thread, on the demo
// device: recording (the directory decodes with core's decoder and holds
// every frame; annotations in the manifest with both times), the fused
// stream in the live store (static cube: |fused acc| is gravity), the fault
// detector's isolations in the health, a board calibration shifting the
// values by exactly its bias, replay seek (nothing before the position
// sought, buffers cleared) and pause (no frames), and the notes of a
// recorded session shown again when it is replayed.
#include <QDateTime>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <utility>

#include "CollectingSink.h"
#include "DemoSession.h"
#include "calib/Calibration.h"
#include "protocol/RimuDecoder.h"
#include "record/Manifest.h"
#include "session/Session.h"

using namespace rimu;
using session::HealthSnapshot;
using session::LiveStore;
using test::channelId;
using test::demoBytes;
using test::waitForState;

namespace {
// A replay of `path` at `speed` times real time (0: as fast as possible).
link::SourceSpec replayOf(const QString& path, double speed) {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Replay;
  s.path = path;
  s.speed = speed;
  return s;
}

link::SourceSpec demoSpec(double duration_s, double speed) {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Demo;
  s.profile = "static";
  s.seed = 11;
  s.duration_s = duration_s;
  s.speed = speed;
  s.faults = {"b4:dropout@2+1"};
  return s;
}

// Mean of one channel's bucket midpoints over [t0, t0 + span).
double meanOf(const LiveStore& store, const std::string& name, double t0, double span) {
  std::vector<widgets::Envelope> env;
  store.envelopes({channelId(store, name)}, t0, span / 50, 50, env);
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < env[0].size(); ++i)
    if (!std::isnan(env[0].lo[i])) {
      sum += 0.5 * (double(env[0].lo[i]) + double(env[0].hi[i]));
      ++n;
    }
  return n ? sum / n : std::nan("");
}

// Frames seen on the pipeline thread (after calibration), read on the test's.
class FrameLog final : public FrameSink {
 public:
  void onSensorFrame(const SensorFrame& f) override {
    std::lock_guard lock(mu_);
    frames_.push_back(f);
  }
  std::vector<SensorFrame> take() {
    std::lock_guard lock(mu_);
    return std::exchange(frames_, {});
  }
  size_t size() const {
    std::lock_guard lock(mu_);
    return frames_.size();
  }

 private:
  mutable std::mutex mu_;
  std::vector<SensorFrame> frames_;
};

Result<record::Manifest> readManifest(const QString& dir) {
  QFile f(dir + "/manifest.json");
  if (!f.open(QIODevice::ReadOnly)) return Error{"no manifest"};
  return record::parseManifest(f.readAll().toStdString(), "manifest.json");
}
}  // namespace

class TestSessionFeatures : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  // A demo recording of `seconds` device seconds in the test's folder ("" if it cannot be written).
  QString writeDemoRecording(double seconds, const char* name) {
    const std::vector<uint8_t> bytes = demoBytes(demoSpec(seconds, 1));
    const QString path = dir_.filePath(QString::fromLatin1(name));
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return {};
    f.write(reinterpret_cast<const char*>(bytes.data()), qint64(bytes.size()));
    return path;
  }

 private slots:
  void recordsTheRawStreamWithAnnotations() {
    const link::SourceSpec spec = demoSpec(12, 8);
    test::CollectingSink ref;
    RimuDecoder refDec;
    const std::vector<uint8_t> bytes = demoBytes(spec);
    refDec.feed(bytes.data(), bytes.size(), ref);
    refDec.finish(ref);
    QVERIFY(ref.frames.size() > 1000);

    session::Session s;
    QSignalSpy rec(&s, &session::Session::recordingChanged);
    const QString dir = dir_.filePath("flight1");
    s.startRecording(dir);  // before connecting: every byte of the run
    QTRY_COMPARE(rec.count(), 1);
    QCOMPARE(rec.at(0).at(0).toBool(), true);
    QVERIFY(s.health().recording);
    const double host0 = double(QDateTime::currentMSecsSinceEpoch()) * 1e-3;
    s.connectTo(spec);
    QTRY_VERIFY_WITH_TIMEOUT(s.health().device_t_s > 3, 20000);
    s.annotate("gear down");
    QTRY_COMPARE(int(s.annotations().size()), 1);
    const session::Annotation a = s.annotations().front();
    QVERIFY(a.device_t_s > 3 && a.device_t_s < 12);
    QVERIFY(std::abs(a.host_s - host0) < 60);
    QVERIFY(a.host_s >= host0 - 1);
    // The demo ends: the recording ends with it, cleanly.
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 30000));
    QTRY_COMPARE(rec.count(), 2);
    QCOMPARE(rec.at(1).at(0).toBool(), false);
    QCOMPARE(rec.at(1).at(2).toBool(), false);  // no error
    QVERIFY(!s.health().recording);

    // What `rimu decode` reads: core's decoder on stream.rimu.
    QFile f(dir + "/stream.rimu");
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray data = f.readAll();
    test::CollectingSink got;
    RimuDecoder dec;
    dec.feed(reinterpret_cast<const uint8_t*>(data.constData()), size_t(data.size()), got);
    dec.finish(got);
    QCOMPARE(dec.stats().crc_errors, uint64_t(0));
    QCOMPARE(got.frames.size(), ref.frames.size());
    QCOMPARE(got.frames.back().t_s, ref.frames.back().t_s);
    QCOMPARE(s.health().record_bytes, uint64_t(data.size()));

    auto m = readManifest(dir);
    QVERIFY2(bool(m), m ? "" : m.error().message.c_str());
    QVERIFY(m->complete);
    QCOMPARE(m->frames, uint64_t(ref.frames.size()));
    const record::SessionEvent* note = nullptr;
    for (const auto& e : m->events)
      if (e.kind == "annotation") note = &e;
    QVERIFY(note);
    QCOMPARE(note->text, std::string("gear down"));
    QVERIFY(note->device_t_s.has_value());
    QCOMPARE(*note->device_t_s, a.device_t_s);
    QCOMPARE(note->t_s, a.host_s);

    // Replayed, the session directory shows its note again.
    session::Session r;
    r.connectTo(replayOf(dir, 0));  // as fast as possible
    QTRY_COMPARE(int(r.annotations().size()), 1);
    QVERIFY(r.annotations().front().from_recording);
    QCOMPARE(r.annotations().front().device_t_s, a.device_t_s);
    QCOMPARE(r.annotations().front().text, QString("gear down"));
  }

  void aRecordingIntoAnOccupiedDirectoryIsOneError() {
    const QString dir = dir_.filePath("taken");
    QDir().mkpath(dir);
    QFile f(dir + "/stream.rimu");
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("x");
    f.close();
    session::Session s;
    QSignalSpy rec(&s, &session::Session::recordingChanged);
    s.startRecording(dir);
    QTRY_COMPARE(rec.count(), 1);
    QCOMPARE(rec.at(0).at(0).toBool(), false);
    QCOMPARE(rec.at(0).at(2).toBool(), true);
    QVERIFY(rec.at(0).at(1).toString().contains("already holds a recording"));
    QCOMPARE(QFileInfo(dir + "/stream.rimu").size(), qint64(1));  // untouched
  }

  void fusedChannelsAreLiveAndIsolationsReachTheHealth() {
    session::Session s;
    s.connectTo(demoSpec(8, 8));
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 30000));
    const LiveStore& store = s.store();
    for (const char* name : {"fused.gyr.x", "fused.acc.z", "fused.mag.y"})
      QVERIFY2(channelId(store, name) >= 0, name);
    QVERIFY(store.samples(LiveStore::kFused) > 800);
    // The static cube: the fused specific force is gravity along body z (z down: -g),
    // as strong as every board sees it (the boards' own axes differ by face).
    const double ax = meanOf(store, "fused.acc.x", 4, 3), ay = meanOf(store, "fused.acc.y", 4, 3),
                 az = meanOf(store, "fused.acc.z", 4, 3);
    const double fusedNorm = std::sqrt(ax * ax + ay * ay + az * az);
    double boardNorm = 0;
    for (int b = 1; b <= 6; ++b) {
      double n2 = 0;
      for (const char* a : {"x", "y", "z"}) {
        const double v = meanOf(store, "b" + std::to_string(b) + ".acc." + a, 4, 3);
        n2 += v * v;
      }
      boardNorm += std::sqrt(n2) / 6;
    }
    QVERIFY2(std::abs(fusedNorm - boardNorm) < 0.02,
             qPrintable(QString("fused %1, boards %2").arg(fusedNorm).arg(boardNorm)));
    QVERIFY2(std::abs(fusedNorm - 9.81) < 0.1, qPrintable(QString::number(fusedNorm)));
    QVERIFY2(az < -9.7 && std::abs(ax) < 0.3 && std::abs(ay) < 0.3,
             qPrintable(QString("%1 %2 %3").arg(ax).arg(ay).arg(az)));
    const HealthSnapshot h = s.health();
    QVERIFY(h.fused_samples > 800);
    QVERIFY(h.weights.isEmpty());  // equal weights: no table handed over
    // b4's dropout at 2 s is isolated by the fault detector (a hard fault).
    QVERIFY(h.boards[3].isolations > 0);
    QVERIFY2(h.boards[3].last_isolation.contains("dropout"), qPrintable(h.boards[3].last_isolation));
    QCOMPARE(h.boards[0].isolations, uint64_t(0));
  }

  void aCalibrationShiftsTheValuesByItsBias() {
    calib::Calibration cal;
    calib::AccCal acc;
    acc.bias_mg = {10, -20, 30};
    cal.board("b1").acc = acc;
    const link::SourceSpec spec = demoSpec(3, 8);
    auto run = [&](bool withCal) {
      session::Session s;
      FrameLog log;
      s.addTap(&log);
      if (withCal) s.setCalibration(cal, "test.json");
      s.connectTo(spec);
      waitForState(s, HealthSnapshot::Finished, 30000);
      s.removeTap(&log);
      if (withCal) {
        const HealthSnapshot h = s.health();
        if (h.calibrated_boards != 1 || h.calibration != "test.json") return std::vector<SensorFrame>{};
      }
      return log.take();
    };
    const std::vector<SensorFrame> raw = run(false), corrected = run(true);
    QVERIFY(raw.size() > 300);
    QCOMPARE(corrected.size(), raw.size());
    constexpr double kG0 = 9.80665;  // the calibration's mg (core/calib)
    for (size_t i = 0; i < raw.size(); ++i) {
      QCOMPARE(corrected[i].t_s, raw[i].t_s);
      for (int a = 0; a < 3; ++a) {
        const double shift = corrected[i].boards[0].acc_mps2[size_t(a)] -
                             raw[i].boards[0].acc_mps2[size_t(a)];
        QVERIFY2(std::abs(shift + acc.bias_mg[size_t(a)] * 1e-3 * kG0) < 1e-9,
                 qPrintable(QString::number(shift)));
        // The other boards are not touched.
        QCOMPARE(corrected[i].boards[1].acc_mps2[size_t(a)], raw[i].boards[1].acc_mps2[size_t(a)]);
      }
    }
  }

  // Latencies: board b1 with a latency of one frame step reads, at each frame
  // time t, what it sampled at t + L — the next raw frame's values; the other
  // boards are untouched; the health says how far the stream lags; the frames
  // held at the end come out (same count); without apply_latency nothing moves.
  void aCalibrationWithLatenciesShiftsTheBoards() {
    const link::SourceSpec spec = demoSpec(3, 8);
    auto run = [&](const std::optional<calib::Calibration>& cal, bool latency,
                   HealthSnapshot* health) {
      session::Session s;
      FrameLog log;
      s.addTap(&log);
      if (cal) s.setCalibration(*cal, "lat.json", latency);
      s.connectTo(spec);
      waitForState(s, HealthSnapshot::Finished, 30000);
      s.removeTap(&log);
      if (health) *health = s.health();
      return log.take();
    };
    const std::vector<SensorFrame> raw = run(std::nullopt, true, nullptr);
    QVERIFY(raw.size() > 300);
    const double dt = raw[1].t_s - raw[0].t_s;
    QVERIFY(dt > 0);
    calib::Calibration cal;
    cal.board("b1").latency_ms = dt * 1e3;
    HealthSnapshot h;
    const std::vector<SensorFrame> shifted = run(cal, true, &h);
    QCOMPARE(h.calibrated_boards, 1);
    QVERIFY2(std::abs(h.calibration_delay_s - dt) < 1e-12,
             qPrintable(QString::number(h.calibration_delay_s)));
    QCOMPARE(shifted.size(), raw.size());
    size_t moved = 0;
    for (size_t i = 0; i + 1 < raw.size(); ++i) {
      QCOMPARE(shifted[i].t_s, raw[i].t_s);
      if (std::abs(raw[i + 1].t_s - raw[i].t_s - dt) > 1e-9) continue;  // a gap: not interpolated
      for (int a = 0; a < 3; ++a) {
        const double want = raw[i + 1].boards[0].gyr_radps[size_t(a)];
        QVERIFY2(std::abs(shifted[i].boards[0].gyr_radps[size_t(a)] - want) <=
                     1e-9 * (1 + std::abs(want)),
                 qPrintable(QStringLiteral("frame %1 axis %2").arg(i).arg(a)));
        QVERIFY(std::abs(shifted[i].boards[0].acc_mps2[size_t(a)] -
                         raw[i + 1].boards[0].acc_mps2[size_t(a)]) < 1e-9);
        QCOMPARE(shifted[i].boards[1].gyr_radps[size_t(a)], raw[i].boards[1].gyr_radps[size_t(a)]);
      }
      moved += raw[i + 1].boards[0].gyr_radps[0] != raw[i].boards[0].gyr_radps[0];
    }
    QVERIFY(moved > raw.size() / 2);  // the values really differ frame to frame

    // The mode flag off: latencies ignored, nothing lags.
    const std::vector<SensorFrame> plain = run(cal, false, &h);
    QCOMPARE(h.calibration_delay_s, 0.0);
    QCOMPARE(plain.size(), raw.size());
    for (size_t i = 0; i < raw.size(); ++i)
      QCOMPARE(plain[i].boards[0].gyr_radps[0], raw[i].boards[0].gyr_radps[0]);
  }

  void replaySeekShowsNothingBeforeThePositionAndPauseStopsFrames() {
    const QString path = writeDemoRecording(30, "replay.rimu");
    QVERIFY(!path.isEmpty());
    session::Session s;
    FrameLog log;
    s.addTap(&log);
    s.connectTo(replayOf(path, 2));
    QTRY_VERIFY_WITH_TIMEOUT(s.health().device_t_s > 1, 20000);
    QTRY_VERIFY(s.health().replay_end_s > 29);
    QVERIFY(s.health().replay);

    // Pause: no more frames.
    s.replayPause();
    QTRY_VERIFY(s.health().replay_paused);
    // The pipeline thread published "paused" after the last frame it handed
    // to the taps: from here nothing may come. A window to watch that (a
    // negative check: a loaded machine can only make it easier to pass).
    const size_t paused = log.size();
    QTest::qWait(400);
    QCOMPARE(log.size(), paused);
    const double tPaused = s.health().device_t_s;
    QVERIFY(tPaused < 20);

    // Seek to 20 s while paused, then play: the first frame shown is at >= 20 s.
    log.take();
    s.replaySeek(20);
    s.replaySetSpeed(0);  // as fast as possible
    s.replayPlay();
    QTRY_VERIFY_WITH_TIMEOUT(s.health().device_t_s > 22, 20000);
    const std::vector<SensorFrame> after = log.take();
    QVERIFY(!after.empty());
    QVERIFY2(after.front().t_s >= 20, qPrintable(QString::number(after.front().t_s)));
    // The live buffers were cleared: nothing before 20 s.
    QVERIFY(std::isnan(meanOf(s.store(), "b1.acc.z", 0, 19.9)));
    QVERIFY(!std::isnan(meanOf(s.store(), "b1.acc.z", 20, 2)));
    s.removeTap(&log);
  }

  // The end of the file is not the end of the replay: a seek goes on from the
  // position sought (streaming again, nothing before it), play starts over.
  void replayCanBeSoughtAndPlayedAfterTheEnd() {
    const QString path = writeDemoRecording(6, "replay-end.rimu");
    QVERIFY(!path.isEmpty());
    session::Session s;
    FrameLog log;
    s.addTap(&log);
    s.connectTo(replayOf(path, 0));  // as fast as possible
    waitForState(s, HealthSnapshot::Finished, 30000);
    QVERIFY(s.health().replay);
    QVERIFY(s.health().device_t_s > 5);
    const std::vector<SensorFrame> first = log.take();
    QVERIFY(first.size() > 500);

    // Seek to 3 s after the end: streaming again, then the end again.
    s.replaySeek(3);
    QTRY_VERIFY_WITH_TIMEOUT(s.health().state == HealthSnapshot::Streaming || log.size() > 0,
                             20000);
    waitForState(s, HealthSnapshot::Finished, 30000);
    QTRY_VERIFY_WITH_TIMEOUT(log.size() > 0, 20000);
    const std::vector<SensorFrame> fromThree = log.take();
    QVERIFY2(fromThree.front().t_s >= 3, qPrintable(QString::number(fromThree.front().t_s)));
    QVERIFY(fromThree.back().t_s > 5);
    QVERIFY(fromThree.size() < first.size());
    QVERIFY(fromThree.size() > first.size() / 4);

    // Play after the end: from the beginning.
    s.replayPlay();
    QTRY_VERIFY_WITH_TIMEOUT(log.size() > 100, 20000);
    waitForState(s, HealthSnapshot::Finished, 30000);
    const std::vector<SensorFrame> again = log.take();
    QVERIFY2(again.front().t_s < 1.5, qPrintable(QString::number(again.front().t_s)));
    QVERIFY(again.back().t_s > 5);
    s.removeTap(&log);
  }
};

QTEST_MAIN(TestSessionFeatures)
#include "TestSessionFeatures.moc"
