// SPDX-License-Identifier: GPL-3.0-or-later
// The session pipeline on its worker thread: the demo device and a replay
// file feed the decoder; the health counters and the live buffers must
// match a direct decode of the same bytes.
#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "CollectingSink.h"
#include "DemoSession.h"
#include "formats/FrameTable.h"
#include "protocol/RimuDecoder.h"
#include "session/Session.h"
#include "sim/VirtualDevice.h"

using namespace rimu;
using session::HealthSnapshot;
using session::LiveStore;
using test::channelId;
using test::demoBytes;
using test::waitForState;

namespace {
link::SourceSpec demoSpec() {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Demo;
  s.profile = "static";
  s.seed = 7;
  s.duration_s = 4;
  s.speed = 100;
  s.faults = {"b4:dropout@1+1"};
  return s;
}

}  // namespace

class TestPipeline : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void demoFramesArriveAndCountersMatchTheDecoder() {
    const link::SourceSpec spec = demoSpec();
    const std::vector<uint8_t> bytes = demoBytes(spec);
    QVERIFY(!bytes.empty());
    test::CollectingSink ref;
    RimuDecoder dec;
    dec.feed(bytes.data(), bytes.size(), ref);
    dec.finish(ref);
    uint64_t refB4Errors = 0;
    for (const SensorFrame& f : ref.frames) refB4Errors += f.boards[3].has(kBoardError);
    QCOMPARE(dec.stats().frames, uint64_t(500));  // 4 s at 125 Hz
    QVERIFY(refB4Errors > 100);                   // the 1 s dropout

    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 60000));
    const HealthSnapshot h = s.health();
    QCOMPARE(h.bytes, uint64_t(bytes.size()));
    QCOMPARE(h.stats.frames, dec.stats().frames);
    QCOMPARE(h.stats.crc_errors, uint64_t(0));
    QCOMPARE(h.stats.gaps, dec.stats().gaps);
    QCOMPARE(h.n_boards, 6);
    QCOMPARE(h.boards[3].errors, refB4Errors);
    QCOMPARE(h.boards[3].samples, dec.stats().frames - refB4Errors);
    QCOMPARE(h.boards[0].errors, uint64_t(0));
    QCOMPARE(h.stim_samples, uint64_t(ref.stims.size()));
    QCOMPARE(h.ahrs_samples, uint64_t(ref.ahrs.size()));
    QVERIFY(h.have_info);
    QCOMPARE(h.info.boards.size(), size_t(6));
    QCOMPARE(h.device_t_s, ref.frames.back().t_s);
    QVERIFY(h.message.contains("end of its 4 s run"));

    // The live buffers hold every frame, on device time.
    const LiveStore& store = s.store();
    QCOMPARE(store.samples(LiveStore::kCube), dec.stats().frames);
    QCOMPARE(store.samples(LiveStore::kStim), uint64_t(ref.stims.size()));
    QCOMPARE(store.latestTime_s(), ref.frames.back().t_s);
    QCOMPARE(store.channels().size(), size_t(6 * 10 + 7 + 6 + 9));  // boards, STIM300, AHRS, fused
    // Fixed memory, sized for an hour at 125 Hz: about 60 MB for the six boards
    // and both references, whatever the run's length.
    QVERIFY2(store.memoryBytes() < size_t(80) << 20,
             qPrintable(QString::number(store.memoryBytes())));
    const int b4 = channelId(store, "b4.gyr.x"), b1 = channelId(store, "b1.gyr.x");
    const int temp = channelId(store, "b1.temp");
    QVERIFY(b4 >= 0 && b1 >= 0 && temp >= 0);
    std::vector<widgets::Envelope> env;
    // Inside the 1..2 s dropout, in 10 ms buckets (raw samples):
    store.envelopes({b4, b1, temp, 9999}, 1.1, 0.01, 80, env);
    QCOMPARE(env.size(), size_t(4));
    int b4Samples = 0, b1Samples = 0;
    for (size_t i = 0; i < 80; ++i) {
      b4Samples += !std::isnan(env[0].lo[i]);  // no data from the dropped board
      b1Samples += !std::isnan(env[1].lo[i]);  // the others go on
    }
    QCOMPARE(b4Samples, 0);
    QCOMPARE(b1Samples, 80);                          // 125 Hz: every 10 ms bucket holds a sample
    QVERIFY(env[2].lo[0] > 10 && env[2].hi[0] < 60);  // degC
    QVERIFY(std::isnan(env[3].lo[0]));                // unknown id: empty
    // The exact extremes of b1.gyr.x over [0, 1) s.
    store.envelopes({b1}, 0.0, 1.0, 1, env);
    float lo = INFINITY, hi = -INFINITY;
    for (const SensorFrame& f : ref.frames)
      if (f.t_s < 1.0) {
        lo = std::fmin(lo, float(f.boards[0].gyr_radps[0]));
        hi = std::fmax(hi, float(f.boards[0].gyr_radps[0]));
      }
    QCOMPARE(env[0].lo[0], lo);
    QCOMPARE(env[0].hi[0], hi);
  }

  void replayCountsCorruptionLikeTheDecoder() {
    std::vector<uint8_t> bytes = demoBytes(demoSpec());
    for (size_t i = 3000; i < bytes.size(); i += 7919) bytes[i] ^= 0x5A;  // damage ~20 packets
    test::CollectingSink ref;
    RimuDecoder dec;
    dec.feed(bytes.data(), bytes.size(), ref);
    dec.finish(ref);
    QVERIFY(dec.stats().crc_errors + dec.stats().skipped_bytes > 0);

    const QString path = dir_.filePath("damaged.bin");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(reinterpret_cast<const char*>(bytes.data()), qint64(bytes.size()));
    f.close();
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Replay;
    spec.path = path;
    spec.speed = 1000;
    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 60000));
    const HealthSnapshot h = s.health();
    QCOMPARE(h.stats.frames, dec.stats().frames);
    QCOMPARE(h.stats.crc_errors, dec.stats().crc_errors);
    QCOMPARE(h.stats.gaps, dec.stats().gaps);
    QCOMPARE(h.stats.lost_packets, dec.stats().lost_packets);
    QCOMPARE(h.stats.skipped_bytes, dec.stats().skipped_bytes);
    QCOMPARE(h.message, QString("replay damaged.bin: end of file"));
    QCOMPARE(s.store().samples(LiveStore::kCube), dec.stats().frames);
  }

  // Replay reads every format the decoders read (issue 17 item 11), through
  // the same detection as the CLI: the CSV `rimu decode` writes gives the
  // frames of the recording it came from; an ST DataLog file plays.
  void replayOfTheCsvThatDecodeWrites() {
    link::SourceSpec demo = demoSpec();
    const std::vector<uint8_t> bytes = demoBytes(demo);
    const QString path = dir_.filePath("decoded.csv");
    std::FILE* f = std::fopen(path.toUtf8().constData(), "wb");
    QVERIFY(f);
    formats::CsvFrameWriter w(f);
    RimuDecoder dec;
    dec.feed(bytes.data(), bytes.size(), w);
    dec.finish(w);
    QVERIFY(w.flush("decoded.csv").ok());
    std::fclose(f);
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Replay;
    spec.path = path;
    spec.speed = 0;  // as fast as possible
    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 60000));
    QCOMPARE(s.health().stats.frames, dec.stats().frames);
    QCOMPARE(s.store().samples(LiveStore::kCube), dec.stats().frames);
  }

  void replayOfAnStDatalogFile() {
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Replay;
    spec.path = QStringLiteral(RIMU_TEST_DATA) + "/st-datalog/SensorTile_Log_N000.csv";
    spec.speed = 0;
    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Finished, 60000));
    QVERIFY(s.health().stats.frames > 0);
    QCOMPARE(s.store().samples(LiveStore::kCube), s.health().stats.frames);
  }

  void replayOfAnUnknownFileNamesWhatWasTried() {
    const QString path = dir_.filePath("random.bin");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    QByteArray junk;
    for (int i = 0; i < 4096; ++i) junk.append(char((i * 7919 + 13) % 251 + 1));  // no 0x00
    junk.append('\0');
    f.write(junk);
    f.close();
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Replay;
    spec.path = path;
    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Failed, 10000));
    const QString m = s.health().message;
    QVERIFY2(m.startsWith("replay " + path + ": format not recognised"), qPrintable(m));
    QVERIFY2(m.contains("RIMU packet") && m.contains("STIM300") && m.contains("not text"),
             qPrintable(m));
    QVERIFY(!m.contains("looks like"));
    QVERIFY(!m.contains('\n'));
  }

  void missingSerialPortFailsWithOneLine() {
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Serial;
    spec.path = "/nonexistent/tty";
    session::Session s;
    s.connectTo(spec);
    QVERIFY(waitForState(s, HealthSnapshot::Failed, 10000));
    const QString m = s.health().message;
    QVERIFY2(m.startsWith("serial /nonexistent/tty: cannot open: "), qPrintable(m));
    QVERIFY(!m.contains('\n'));
  }

  void demoIsPacedNotFreeRunning() {
    link::SourceSpec spec = demoSpec();
    spec.duration_s = 0;  // 24 h
    spec.speed = 1;
    spec.prefill_s = 2;
    session::Session s;
    s.connectTo(spec);
    QElapsedTimer wall;
    wall.start();
    QVERIFY(waitForState(s, HealthSnapshot::Streaming, 10000));
    // The prefill is there at once, then real time: a second of device time
    // past the prefill takes at least a second of wall time (a loaded machine
    // can only make it slower), far from a free run (~100x real time).
    QTRY_VERIFY_WITH_TIMEOUT(s.health().device_t_s > 3.0, 20000);
    const double t = s.health().device_t_s, elapsed_s = double(wall.elapsed()) / 1000.0;
    QVERIFY2(t - 2.0 <= elapsed_s * 1.05 + 0.25,
             qPrintable(QString("%1 s of device time after %2 s").arg(t).arg(elapsed_s)));
    s.disconnect();
    QVERIFY(waitForState(s, HealthSnapshot::Idle, 10000));
    const uint64_t frames = s.health().stats.frames;
    QTest::qWait(300);
    QCOMPARE(s.health().stats.frames, frames);  // nothing after disconnect
  }
};

QTEST_GUILESS_MAIN(TestPipeline)
#include "TestPipeline.moc"
