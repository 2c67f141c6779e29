// SPDX-License-Identifier: GPL-3.0-or-later
// The recorder on real files: bytes in arbitrary chunks give a file of whole
// packets that decodes like the input; a link loss drops only the cut packet
// and records the gap; resume appends with a gap; a full disk (/dev/full) is
// one clear error and the manifest says so.
#include <sys/resource.h>

#include <QDir>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>
#include <csignal>
#include <random>

#include "CollectingSink.h"
#include "common/Files.h"
#include "protocol/RimuDecoder.h"
#include "record/Manifest.h"
#include "record/Recorder.h"
#include "SimFeed.h"
#include "sim/Simulator.h"

using namespace rimu;
using rimu::test::cubeBytes;

namespace {
DecodeStats decode(const QString& path) {
  QFile f(path);
  f.open(QIODevice::ReadOnly);
  const QByteArray b = f.readAll();
  RimuDecoder d;
  FrameSink none;
  d.feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), none);
  d.finish(none);
  return d.stats();
}
}  // namespace

class TestRecorder : public QObject {
  Q_OBJECT
 private slots:
  void chunksLossesAndResume() {
    QTemporaryDir tmp;
    const std::string dir = tmp.filePath("s").toStdString();
    const auto bytes = cubeBytes(6);
    record::RecorderOptions o;
    o.dir = dir;
    double now = 1000;
    auto r = record::Recorder::create(o, now);
    QVERIFY(r);
    (*r)->linkBack(now, "connected");
    std::mt19937 rng(3);
    size_t off = 0;
    const size_t half = bytes.size() / 2 + 37;  // inside a packet
    while (off < half) {
      const size_t n = std::min<size_t>(1 + rng() % 700, half - off);
      QVERIFY((*r)->append(bytes.data() + off, n, now));
      off += n;
      now += 0.003;
      QVERIFY((*r)->poll(now));
    }
    (*r)->linkLost(now, "unplugged");
    now += 2;
    (*r)->linkBack(now, "back");
    // The rest, as a new connection would deliver it: from mid-packet.
    QVERIFY((*r)->append(bytes.data() + off, bytes.size() - off, now));
    QVERIFY((*r)->close(now + 0.1, "test end"));
    const auto& m = (*r)->manifest();
    QCOMPARE(m.gaps.size(), size_t(1));
    QCOMPARE(m.gaps[0].end_s - m.gaps[0].start_s, 2.0);
    QCOMPARE(m.gaps[0].reason, std::string("unplugged"));
    QVERIFY(m.complete);
    const DecodeStats st = decode(tmp.filePath("s/stream.rimu"));
    QCOMPARE(st.crc_errors, uint64_t(0));
    QCOMPARE(st.truncated, uint64_t(0));
    QCOMPARE(st.gaps, uint64_t(1));  // the packets lost at the cut
    QVERIFY(st.lost_packets >= 1 && st.lost_packets <= 2);
    QCOMPARE(st.frames, m.frames);
    QVERIFY(QFile(tmp.filePath("s/stream.rimu")).size() < qint64(bytes.size()));

    // A second recorder refuses the directory; --resume appends with a gap.
    QVERIFY(!record::Recorder::create(o, now + 5));
    o.resume = true;
    auto r2 = record::Recorder::create(o, now + 5);
    QVERIFY2(r2, r2 ? "" : r2.error().message.c_str());
    QCOMPARE((*r2)->manifest().gaps.size(), size_t(2));
    QCOMPARE((*r2)->stats().frames, m.frames);  // the old stream was decoded again
    (*r2)->linkBack(now + 5);
    QVERIFY((*r2)->append(bytes.data(), 20000, now + 5));
    QVERIFY((*r2)->close(now + 6, "end"));
    QVERIFY(decode(tmp.filePath("s/stream.rimu")).frames > m.frames);
  }

  // Flight notes corrected after Enter: appended events with ref; the note
  // as typed stays; only a note of this recording can be corrected.
  void annotationCorrectionsAreAppended() {
    QTemporaryDir tmp;
    record::RecorderOptions o;
    o.dir = tmp.filePath("n").toStdString();
    auto r = record::Recorder::create(o, 1000);
    QVERIFY(r);
    (*r)->linkBack(1000, "connected");
    const auto a = (*r)->annotate(1001, 12.5, "gear dwon");
    const auto b = (*r)->annotate(1002, 13.5, "spurious");
    QVERIFY(a && b);
    QVERIFY((*r)->editAnnotation(1003, *a, "gear down"));
    QVERIFY((*r)->deleteAnnotation(1004, *b));
    QVERIFY(!(*r)->editAnnotation(1005, 0, "x"));  // events[0] is "connected"
    QVERIFY(!(*r)->deleteAnnotation(1005, 9999));  // no such event
    QVERIFY((*r)->close(1006, "end"));
    QFile f(tmp.filePath("n/manifest.json"));
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto m = record::parseManifest(f.readAll().toStdString());
    QVERIFY2(m, m ? "" : m.error().message.c_str());
    int notes = 0, edits = 0, deletions = 0;
    for (const auto& e : m->events) {
      notes += e.kind == record::kAnnotation;
      edits += e.kind == record::kAnnotationEdit && e.ref == *a && e.text == "gear down";
      deletions += e.kind == record::kAnnotationDelete && e.ref == *b;
    }
    QCOMPARE(notes, 2);  // both as typed
    QCOMPARE(edits, 1);
    QCOMPARE(deletions, 1);
    const auto now = record::currentNotes(*m);
    QCOMPARE(now.size(), size_t(1));
    QCOMPARE(now[0].note.text, std::string("gear down"));
    QCOMPARE(*now[0].note.device_t_s, 12.5);
  }

  void fullDiskIsOneClearError() {
    // The file-size limit makes write(2) fail (EFBIG) as a full disk does
    // (ENOSPC): the same path in the recorder.
    QTemporaryDir tmp;
    record::RecorderOptions o;
    o.dir = tmp.filePath("full").toStdString();
    auto r = record::Recorder::create(o, 0);
    QVERIFY(r);
    const auto bytes = cubeBytes(12);  // ~370 KB, beyond the 200 KiB limit
    rlimit old{};
    getrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, SIG_IGN);
    rlimit lim = old;
    lim.rlim_cur = 200 * 1024;
    QCOMPARE(setrlimit(RLIMIT_FSIZE, &lim), 0);
    Status s = okStatus();
    double now = 0;
    for (size_t off = 0; off < bytes.size() && s; off += 4096) {
      now += 0.3;
      s = (*r)->append(bytes.data() + off, std::min<size_t>(4096, bytes.size() - off), now);
      if (s) s = (*r)->poll(now);
    }
    const auto closed = (*r)->close(now, "end");
    setrlimit(RLIMIT_FSIZE, &old);
    QVERIFY(!s);
    const QString msg = QString::fromStdString(s.error().message);
    QVERIFY2(msg.contains("cannot write") && msg.contains("stopped at byte") &&
                 msg.contains("intact") && !msg.contains('\n'),
             qPrintable(msg));
    QVERIFY(!closed);
    // What was written is whole packets and decodes cleanly.
    const DecodeStats st = decode(tmp.filePath("full/stream.rimu"));
    QVERIFY(st.frames > 100);
    QCOMPARE(st.crc_errors + st.truncated, uint64_t(0));
    QVERIFY(QFile(tmp.filePath("full/stream.rimu")).size() <= 200 * 1024);
    auto text = readWholeFile(tmp.filePath("full/manifest.json").toStdString());
    QVERIFY(text);
    auto m = record::parseManifest(*text);
    QVERIFY(m);
    QVERIFY(!m->complete);
    QVERIFY(m->stop_reason.find("stopped at byte") != std::string::npos);
  }
};

QTEST_GUILESS_MAIN(TestRecorder)
#include "TestRecorder.moc"
