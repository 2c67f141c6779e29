// SPDX-License-Identifier: GPL-3.0-or-later
// RecordingReader::decodeSplit (the two-thread decode of a long RIMU
// recording that rimu.read uses) gives exactly what decodeInto gives: every
// callback in the same order with the same values, and the same counters,
// whether the seam holds (the second half decoded on another thread) or the
// check at the seam sends the first decoder on over the rest.
#include <QTemporaryDir>
#include <QTest>
#include <algorithm>
#include <cinttypes>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "protocol/Frames.h"
#include "record/RecordingReader.h"
#include "SimFeed.h"
#include "sim/Simulator.h"

using namespace rimu;
using rimu::test::cubeBytes;

namespace {

// Every callback as one line of text, doubles to the bit ("%a").
struct Transcript final : FrameSink {
  std::string text;
  void put(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    char b[512];
    va_list ap;
    va_start(ap, fmt);
    const int n = std::vsnprintf(b, sizeof b, fmt, ap);
    va_end(ap);
    text.append(b, size_t(std::min(n, int(sizeof b) - 1)));
  }
  void v3(const Vec3& v) { put(" %a %a %a", v[0], v[1], v[2]); }
  void onDeviceInfo(const DeviceInfo& i) override {
    put("I %" PRIu32 " %a %zu %s\n", i.seq, i.t_s, i.boards.size(), i.device_serial.c_str());
  }
  void onSensorFrame(const SensorFrame& f) override {
    put("F %" PRIu32 " %" PRIu64 " %d", f.seq, f.t_us, f.n_boards);
    for (int k = 0; k < f.n_boards; ++k) {
      const BoardSample& s = f.boards[size_t(k)];
      put(" |%u %a", unsigned(s.status), s.temp_degC);
      v3(s.gyr_radps);
      v3(s.acc_mps2);
      v3(s.mag_uT);
    }
    put("\n");
  }
  void onStimSample(const StimSample& s) override {
    put("S %" PRIu32 " %a %u %u %a %a %u %u %u", s.seq, s.t_s, unsigned(s.id), unsigned(s.counter),
        s.latency_s, s.aux, unsigned(s.gyr_status), unsigned(s.acc_status),
        unsigned(s.incl_status));
    v3(s.gyr);
    v3(s.acc);
    v3(s.incl);
    for (double t : s.temp_degC) put(" %a", t);
    put("\n");
  }
  void onAhrsSample(const AhrsSample& a) override {
    put("A %" PRIu32 " %a %a %a %a %u", a.seq, a.t_s, a.heading_deg, a.pitch_deg, a.roll_deg,
        unsigned(a.status));
    v3(a.mag_uT);
    put("\n");
  }
  void onEvent(const DeviceEvent& e) override {
    put("E %" PRIu32 " %a %d %s\n", e.seq, e.t_s, e.severity, e.text.c_str());
  }
  void onDeviceFused(const DeviceFused& d) override {
    put("D %" PRIu32 " %" PRIu32 " %" PRIu32, d.seq, d.weights_crc, d.fused.seq);
    v3(d.fused.gyr_radps);
    v3(d.fused.acc_mps2);
    put("\n");
  }
  void onLinkStats(const LinkStats& l) override {
    put("L %" PRIu32 " %a %" PRIu32 " %" PRIu32 "\n", l.seq, l.t_s, l.dropped_packets,
        l.sent_packets);
  }
};

QString statsText(const DecodeStats& s) {
  return QString("frames=%1 crc=%2 gaps=%3 skipped=%4 unknown=%5 trunc=%6 lost=%7 malformed=%8 "
                 "held_dropped=%9 invalid=%10 first='%11'")
      .arg(s.frames)
      .arg(s.crc_errors)
      .arg(s.gaps)
      .arg(s.skipped_bytes)
      .arg(s.unknown_packets)
      .arg(s.truncated)
      .arg(s.lost_packets)
      .arg(s.malformed)
      .arg(s.held_dropped)
      .arg(s.invalid_samples)
      .arg(QString::fromStdString(s.first_problem));
}

struct Outcome {
  std::string text;
  QString stats;
  bool split = false;
};

Outcome serial(const std::string& path) {
  auto r = record::RecordingReader::open(path, formats::Format::Auto, {});
  if (!r) return {"open failed: " + r.error().message, {}, false};
  Transcript t;
  if (auto st = r->decodeInto(t); !st) return {"decode failed: " + st.error().message, {}, false};
  return {t.text, statsText(r->decoder().stats()), false};
}

Outcome split(const std::string& path, record::RecordingReader::Split how) {
  auto r = record::RecordingReader::open(path, formats::Format::Auto, {});
  if (!r) return {"open failed: " + r.error().message, {}, false};
  Transcript first, second;
  auto used = r->decodeSplit(first, second, how);
  if (!used) return {"decode failed: " + used.error().message, {}, false};
  // On a fallback `second` holds what the side thread decoded: dropped.
  return {*used ? first.text + second.text : first.text, statsText(r->decoder().stats()), *used};
}

std::string writeFile(const QTemporaryDir& dir, const char* name, const std::vector<uint8_t>& b) {
  const std::string path = dir.filePath(name).toStdString();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()),
                                              std::streamsize(b.size()));
  return path;
}

// The first line where two transcripts differ, for the failure message.
QByteArray firstDifference(const std::string& a, const std::string& b) {
  size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  const size_t from = a.rfind('\n', i == 0 ? 0 : i - 1);
  const size_t s = from == std::string::npos ? 0 : from + 1;
  return QByteArray::fromStdString("at byte " + std::to_string(i) + ": serial '" +
                                   a.substr(s, 120) + "' split '" + b.substr(s, 120) + "'");
}

#define COMPARE_OUTCOMES(a, b)                                      \
  do {                                                             \
    QVERIFY2((a).text == (b).text, firstDifference((a).text, (b).text)); \
    QCOMPARE((b).stats, (a).stats);                                \
  } while (0)
}  // namespace

class TestSplitDecode : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  std::vector<uint8_t> clean_;

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    clean_ = cubeBytes(120);  // six boards, STIM300 and AHRS: ~3.7 MB
    QVERIFY(clean_.size() > 3'000'000);
  }

  void cleanRecordingSplitsAndMatchesSerial() {
    const std::string path = writeFile(dir_, "clean.rimu", clean_);
    const Outcome a = serial(path);
    QVERIFY(a.text.size() > 1'000'000);
    const Outcome b = split(path, {0, 256 << 10});
    QVERIFY2(b.split, "the seam of a clean recording must hold");
    COMPARE_OUTCOMES(a, b);
    // Below min_bytes: the plain decode, on this thread.
    const Outcome c = split(path, {uint64_t(clean_.size()) + 1, 256 << 10});
    QVERIFY(!c.split);
    COMPARE_OUTCOMES(a, c);
  }

  // A prime window too short to hold a DEVICE_INFO (one a second, ~31 kB
  // apart): the second decoder reaches the seam without one, the carries
  // differ and the first decoder goes on. Accepting the seam here would
  // hold the second half's packets until its first DEVICE_INFO.
  void primeWithoutDeviceInfoFallsBack() {
    // Cut so that the middle falls ~0.25 s after a whole second (the
    // middle of the 120 s file is right after the DEVICE_INFO of t = 60 s).
    const std::vector<uint8_t> cut(clean_.begin(),
                                   clean_.begin() + std::ptrdiff_t(clean_.size() * 7 / 10 + 15000));
    const std::string path = writeFile(dir_, "clean2.rimu", cut);
    const Outcome a = serial(path);
    const Outcome b = split(path, {0, 2000});
    QVERIFY(!b.split);
    COMPARE_OUTCOMES(a, b);
    // With a window that holds one, the same file splits.
    const Outcome c = split(path, {0, 64 << 10});
    QVERIFY(c.split);
    COMPARE_OUTCOMES(a, c);
  }

  // Damage at and around the seam: garbage over the middle (delimiters
  // included), packets cut out (a sequence gap across the seam), a
  // truncated end. The counters must be those of one decode.
  void damageAtTheSeamMatchesSerial_data() {
    QTest::addColumn<int>("kind");
    QTest::newRow("garbage over the middle") << 0;
    QTest::newRow("packets cut at the middle") << 1;
    QTest::newRow("truncated end") << 2;
    QTest::newRow("zeros at the middle") << 3;
  }
  void damageAtTheSeamMatchesSerial() {
    QFETCH(int, kind);
    std::vector<uint8_t> b = clean_;
    const size_t mid = b.size() / 2;
    std::mt19937 rng(uint32_t(kind) + 11);
    if (kind == 0)
      for (size_t i = mid - 700; i < mid + 700; ++i) b[i] = uint8_t(rng());
    if (kind == 1) b.erase(b.begin() + std::ptrdiff_t(mid - 900), b.begin() + std::ptrdiff_t(mid + 500));
    if (kind == 2) b.resize(b.size() - 37);
    if (kind == 3) std::fill(b.begin() + std::ptrdiff_t(mid - 3), b.begin() + std::ptrdiff_t(mid + 90), 0);
    const std::string path = writeFile(dir_, "damaged.rimu", b);
    const Outcome a = serial(path);
    const Outcome s = split(path, {0, 256 << 10});
    COMPARE_OUTCOMES(a, s);
  }

  // Random damage anywhere, sixteen times, and seams at every kind of place.
  void randomDamageMatchesSerial() {
    std::mt19937 rng(2024);
    for (int round = 0; round < 16; ++round) {
      std::vector<uint8_t> b = clean_;
      const int hits = 1 + int(rng() % 6);
      for (int h = 0; h < hits; ++h) {
        const size_t at = rng() % b.size();
        const size_t len = std::min<size_t>(1 + rng() % 400, b.size() - at);
        for (size_t i = at; i < at + len; ++i) b[i] = uint8_t(rng());
      }
      b.resize(b.size() - rng() % 200);
      const std::string path = writeFile(dir_, "random.rimu", b);
      const Outcome a = serial(path);
      const Outcome s = split(path, {0, uint64_t(1000 + rng() % (300 << 10))});
      COMPARE_OUTCOMES(a, s);
    }
  }
};

QTEST_GUILESS_MAIN(TestSplitDecode)
#include "TestSplitDecode.moc"
