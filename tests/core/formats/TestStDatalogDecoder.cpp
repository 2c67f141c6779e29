// SPDX-License-Identifier: GPL-3.0-or-later
// StDatalogDecoder: the SensorTile DataLog (and ALLMEMS1) microSD CSV files.
#include <QTest>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

#include "formats/StDatalogDecoder.h"

using namespace rimu;

namespace {

constexpr double kDegToRad = std::numbers::pi / 180;

struct Sink : FrameSink {
  std::vector<SensorFrame> frames;
  void onSensorFrame(const SensorFrame& f) override { frames.push_back(f); }
};

struct Run {
  Sink sink;
  DecodeStats stats;
  std::string error;
  StDatalogDecoder::Variant variant = StDatalogDecoder::Variant::Unknown;
};

// chunk == 0: everything in one feed().
Run decode(const std::string& text, size_t chunk = 0) {
  Run r;
  StDatalogDecoder d;
  const auto* p = reinterpret_cast<const uint8_t*>(text.data());
  if (chunk == 0) {
    d.feed(p, text.size(), r.sink);
  } else {
    for (size_t i = 0; i < text.size(); i += chunk) {
      d.feed(p + i, std::min(chunk, text.size() - i), r.sink);
    }
  }
  d.finish(r.sink);
  r.stats = d.stats();
  r.error = d.error();
  r.variant = d.variant();
  return r;
}

std::string readFile(const char* name) {
  std::ifstream f(std::string(RIMU_TEST_DATA) + "/st-datalog/" + name, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

const std::string kHeader = std::string(StDatalogDecoder::kDataLogHeader) + "\r\n";

// One row exactly as the firmware prints it.
std::string row(int t_ms, int ax, int ay, int az, int gx, int gy, int gz, int mx, int my, int mz,
                double p, double t, double h) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d, %d, %d, %d, %d, %d, %d, %d, %d, %d, %5.2f, %5.2f, %4.1f\r\n",
                t_ms, ax, ay, az, gx, gy, gz, mx, my, mz, p, t, h);
  return buf;
}

std::string simpleRow(int t_ms) {
  return row(t_ms, 0, 0, 1000, 0, 0, 0, 200, 0, -400, 1013.25, 25.5, 40.0);
}

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

bool sameFrames(const std::vector<SensorFrame>& a, const std::vector<SensorFrame>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    const auto &x = a[i], &y = b[i];
    if (x.t_s != y.t_s || x.t_us != y.t_us || x.seq != y.seq || x.n_boards != y.n_boards)
      return false;
    const auto &bx = x.boards[0], &by = y.boards[0];
    for (size_t k = 0; k < 3; ++k) {
      if (!same(bx.gyr_radps[k], by.gyr_radps[k]) || !same(bx.acc_mps2[k], by.acc_mps2[k]) ||
          !same(bx.mag_uT[k], by.mag_uT[k]))
        return false;
    }
    if (!same(bx.temp_degC, by.temp_degC) || bx.status != by.status) return false;
  }
  return true;
}

bool sameStats(const DecodeStats& a, const DecodeStats& b) {
  return a.frames == b.frames && a.malformed == b.malformed && a.gaps == b.gaps &&
         a.truncated == b.truncated && a.first_problem == b.first_problem;
}

}  // namespace

class TestStDatalogDecoder : public QObject {
  Q_OBJECT

 private slots:
  void sampleFile() {
    const std::string text = readFile("SensorTile_Log_N000.csv");
    QVERIFY(text.size() > 1000);
    const Run r = decode(text);
    QCOMPARE(r.error, std::string());
    QVERIFY(r.variant == StDatalogDecoder::Variant::DataLog);
    QCOMPARE(r.stats.frames, uint64_t(20));
    QCOMPARE(r.sink.frames.size(), size_t(20));
    QCOMPARE(r.stats.malformed, uint64_t(0));
    QCOMPARE(r.stats.gaps, uint64_t(0));  // steps of 19..21 ms
    // First row: "5123, -18, 25, 1013, 350, -700, 70, 198, -87, -418, 1008.39, 26.41, 41.3"
    const SensorFrame& f = r.sink.frames[0];
    QCOMPARE(f.t_s, 5.123);
    QCOMPARE(f.t_us, uint64_t(5123000));
    QCOMPARE(f.seq, uint32_t(0));
    QCOMPARE(f.n_boards, 1);
    const BoardSample& b = f.boards[0];
    QVERIFY(std::abs(b.acc_mps2[0] - (-0.1765197)) < 1e-15);
    QVERIFY(std::abs(b.acc_mps2[1] - 0.24516625) < 1e-15);
    QVERIFY(std::abs(b.acc_mps2[2] - 9.93413645) < 1e-14);
    QVERIFY(std::abs(b.gyr_radps[0] - 0.35 * kDegToRad) < 1e-15);
    QVERIFY(std::abs(b.gyr_radps[1] - (-0.7 * kDegToRad)) < 1e-15);
    QVERIFY(std::abs(b.gyr_radps[2] - 0.07 * kDegToRad) < 1e-15);
    QCOMPARE(b.mag_uT[0], 19.8);
    QCOMPARE(b.mag_uT[1], -8.7);
    QCOMPARE(b.mag_uT[2], -41.8);
    QCOMPARE(b.temp_degC, 26.41);
    QCOMPARE(int(b.status), int(kGyrFresh | kAccFresh | kMagFresh | kTempFresh));
    // Other boards stay empty.
    QVERIFY(std::isnan(f.boards[1].gyr_radps[0]));
    // Last row and seq.
    QCOMPARE(r.sink.frames[19].seq, uint32_t(19));
    QCOMPARE(r.sink.frames[19].t_s, 5.503);
    QCOMPARE(r.sink.frames[19].t_us, uint64_t(5503000));
  }

  void exactConversions() {
    const Run r = decode(
        kHeader + row(1000, 1000, -1000, 0, 1000, -1000, 0, 1000, -1000, 0, 1013.25, 25, 40));
    QCOMPARE(r.sink.frames.size(), size_t(1));
    const BoardSample& b = r.sink.frames[0].boards[0];
    QVERIFY(std::abs(b.gyr_radps[0] - 0.017453292519943295) < 1e-15);
    QVERIFY(std::abs(b.gyr_radps[1] + 0.017453292519943295) < 1e-15);
    QCOMPARE(b.gyr_radps[2], 0.0);
    QCOMPARE(b.acc_mps2[0], 9.80665);
    QCOMPARE(b.acc_mps2[1], -9.80665);
    QCOMPARE(b.mag_uT[0], 100.0);  // 1000 mgauss = 1 gauss = 100 uT
    QCOMPARE(b.mag_uT[1], -100.0);
    QCOMPARE(b.temp_degC, 25.0);
    QCOMPARE(r.sink.frames[0].t_s, 1.0);
    QCOMPARE(r.sink.frames[0].t_us, uint64_t(1000000));
  }

  void noCradleTemperatureIsNan() {
    const Run r = decode(readFile("SensorTile_Log_N001.csv"));
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.sink.frames.size(), size_t(6));
    for (const auto& f : r.sink.frames) {
      QVERIFY(std::isnan(f.boards[0].temp_degC));
      QVERIFY(!f.boards[0].has(kTempFresh));
      QVERIFY(f.boards[0].has(kGyrFresh) && f.boards[0].has(kAccFresh) &&
              f.boards[0].has(kMagFresh));
    }
    QCOMPARE(r.sink.frames[5].t_s, 81.86);
    // Only both zero means "no sensor": 0 degC with a humidity is a temperature.
    const Run z = decode(kHeader + row(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1000, 0, 45.5) +
                         row(20, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1000, 21.5, 0) +
                         row(40, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1000, -0.0, 0));
    QCOMPARE(z.sink.frames.size(), size_t(3));
    QCOMPARE(z.sink.frames[0].boards[0].temp_degC, 0.0);
    QVERIFY(z.sink.frames[0].boards[0].has(kTempFresh));
    QCOMPARE(z.sink.frames[1].boards[0].temp_degC, 21.5);
    QVERIFY(std::isnan(z.sink.frames[2].boards[0].temp_degC));  // "-0.00", " 0.0"
  }

  void chunkingInvariance() {
    std::string text = readFile("SensorTile_Log_N000.csv");
    // Add some trouble: a bad row, a gap, an unterminated last line.
    text += "5600, 1, 2\r\n" + simpleRow(5700) +
            "5720, 1, 2, 3, 4, 5, 6, 7, 8, 9, 1000.00, 20.00, 30.0";
    const Run whole = decode(text);
    QCOMPARE(whole.stats.frames, uint64_t(22));
    QCOMPARE(whole.stats.malformed, uint64_t(1));
    QCOMPARE(whole.stats.gaps, uint64_t(1));
    for (size_t chunk : {1, 2, 3, 7, 64, 1000}) {
      const Run c = decode(text, chunk);
      QVERIFY2(sameFrames(whole.sink.frames, c.sink.frames), std::to_string(chunk).c_str());
      QVERIFY(sameStats(whole.stats, c.stats));
      QCOMPARE(c.error, whole.error);
    }
  }

  void crlfLfAndBom() {
    const std::string crlf = readFile("SensorTile_Log_N000.csv");
    std::string lf;
    for (char c : crlf) {
      if (c != '\r') lf += c;
    }
    const Run a = decode(crlf), b = decode(lf), c = decode("\xEF\xBB\xBF" + crlf, 1);
    QCOMPARE(a.stats.frames, uint64_t(20));
    QVERIFY(sameFrames(a.sink.frames, b.sink.frames));
    QVERIFY(sameFrames(a.sink.frames, c.sink.frames));
    QCOMPARE(c.error, std::string());
    QCOMPARE(c.stats.malformed, uint64_t(0));
  }

  void degreeSignVariants() {
    const std::string base(StDatalogDecoder::kDataLogHeader);
    const std::string utf8 = "T [\u00B0C]";
    const size_t pos = base.find(utf8);
    QVERIFY(pos != std::string::npos);
    for (const char* deg : {"\xB0", "?", "\xEF\xBF\xBD"}) {
      std::string h = base;
      h.replace(pos, utf8.size(), std::string("T [") + deg + "C]");
      const Run r = decode(h + "\r\n" + simpleRow(0));
      QCOMPARE(r.error, std::string());
      QCOMPARE(r.stats.frames, uint64_t(1));
    }
    std::string h = base;
    h.replace(pos, utf8.size(), "T [C]");
    const Run r = decode(h + "\r\n" + simpleRow(0));
    QVERIFY(r.error.find("column 12 is \"T [C]\", expected \"T [\\xC2\\xB0C]\"") !=
            std::string::npos);
    QCOMPARE(r.stats.frames, uint64_t(0));
  }

  void headerErrors() {
    // Something else entirely.
    Run r = decode("t_s,gyr_x,gyr_y\n0,1,2\n");
    QVERIFY(r.error.find("ST DataLog line 1: ") == 0);
    QVERIFY(r.error.find("found 3 columns \"t_s,gyr_x,gyr_y\", expected 13") != std::string::npos);
    QVERIFY(r.error.find("expected header \"T [ms],AccX [mg],AccY [mg]") != std::string::npos);
    QVERIFY(r.error.find('\n') == std::string::npos);
    QVERIFY(r.sink.frames.empty());
    // Right count, one wrong column.
    std::string h(StDatalogDecoder::kDataLogHeader);
    h.replace(h.find("GyroY [mdps]"), 12, "GyroY [dps]");
    r = decode(h + "\n" + simpleRow(0));
    QVERIFY(r.error.find("column 6 is \"GyroY [dps]\", expected \"GyroY [mdps]\"") !=
            std::string::npos);
    QVERIFY(r.sink.frames.empty());
    // Missing header: rows first; nothing is emitted, not even the good rows.
    r = decode(simpleRow(0) + simpleRow(20));
    QVERIFY(r.error.find("ST DataLog line 1: no header, found a data row \"0, 0, 0, 1000") == 0);
    QVERIFY(r.sink.frames.empty());
    QCOMPARE(r.stats.frames, uint64_t(0));
    // Empty input, blank lines only.
    r = decode("");
    QVERIFY(r.error.find("empty input") != std::string::npos);
    r = decode("\r\n\r\n");
    QVERIFY(r.error.find("empty input") != std::string::npos);
    // Binary garbage is shown escaped, on one line.
    r = decode(std::string("\x01\x02\xFF,x\r\n", 6));
    QVERIFY(r.error.find("\\x01\\x02\\xFF,x") != std::string::npos);
    // Blank lines before the header are tolerated; line numbers count them.
    r = decode("\r\n" + kHeader + simpleRow(0) + "oops\r\n");
    QVERIFY2(r.error.find("1 of 2 data rows are malformed") != std::string::npos, r.error.c_str());
    QCOMPARE(r.stats.first_problem, std::string("line 4: 1 fields, expected 13"));
  }

  void malformedRowsAreSkipped() {
    const std::string text = kHeader + simpleRow(0) + simpleRow(20) +  // lines 2, 3
                             "40, 0, 0, 1000, 0, 0, 0, 200, 0, -400, 1013.25, 25.50\r\n" +     // 4
                             simpleRow(60) +                                                   // 5
                             "80, 0, 0, 1000, 0, 0, 0, 200, 0, -400, 1013.25, 25.50, x\r\n" +  // 6
                             "\r\n" +         // 7: blank, no row
                             simpleRow(100);  // 8
    const Run r = decode(text);
    // 2 bad rows of 6: refused by the 1 % rule, after the good rows went out.
    QCOMPARE(r.error, std::string("ST DataLog: 2 of 6 data rows are malformed (more than 1 % are "
                                  "refused); first: line 4: 12 fields, expected 13"));
    QCOMPARE(r.stats.frames, uint64_t(4));
    QCOMPARE(r.stats.malformed, uint64_t(2));
    QCOMPARE(r.stats.first_problem, std::string("line 4: 12 fields, expected 13"));
    QCOMPARE(r.sink.frames.size(), size_t(4));
    QCOMPARE(r.sink.frames[0].t_s, 0.0);
    QCOMPARE(r.sink.frames[1].t_s, 0.02);
    QCOMPARE(r.sink.frames[2].t_s, 0.06);
    QCOMPARE(r.sink.frames[3].t_s, 0.1);
    QCOMPARE(r.sink.frames[3].boards[0].acc_mps2[2], 9.80665);
    // seq is the data row index: the skipped rows leave holes.
    QCOMPARE(r.sink.frames[2].seq, uint32_t(3));
    QCOMPARE(r.sink.frames[3].seq, uint32_t(5));
    // Gaps are judged on emitted rows: steps 20, 40, 40 ms, median 40 -> none.
    QCOMPARE(r.stats.gaps, uint64_t(0));

    // The non-number message names the field.
    const Run n = decode(kHeader + simpleRow(0) +
                         "20, 0, 0, 1000, 0, abc, 0, 200, 0, -400, 1.00, 2.00, 3.0\r\n");
    QCOMPARE(n.stats.first_problem,
             std::string("line 3: field 6 (GyroY [mdps]): \"abc\" is not a number"));
    QCOMPARE(n.stats.frames, uint64_t(1));
  }

  void gapsAndBackwards() {
    std::string text = kHeader;
    int t = 0;
    for (int i = 0; i < 30; ++i) {
      text += simpleRow(t);
      t += 20;
      if (i == 3) t += 40;    // a 60 ms step inside the warm-up window
      if (i == 20) t += 200;  // a jump
    }
    Run r = decode(text);
    QCOMPARE(r.error, std::string());
    QCOMPARE(r.stats.frames, uint64_t(30));
    QCOMPARE(r.stats.gaps, uint64_t(2));
    // Issue #17 item 7: backwards is an error naming the line, no longer a gap.
    const Run b = decode(kHeader + simpleRow(0) + simpleRow(20) + simpleRow(40) + simpleRow(30) +
                         simpleRow(60));
    QCOMPARE(b.error, std::string("ST DataLog line 5: time 0.03 s is before the previous row's "
                                  "0.04 s (line 4); time stamps must not go backwards"));
    QCOMPARE(b.stats.frames, uint64_t(3));
    // 1.5x is the bound: 30 ms is fine, 31 ms a gap.
    r = decode(kHeader + simpleRow(0) + simpleRow(20) + simpleRow(40) + simpleRow(70) +
               simpleRow(90) + simpleRow(121));
    QCOMPARE(r.stats.gaps, uint64_t(1));
  }

  void overlongLine() {
    std::string text = kHeader + simpleRow(0) + std::string(70000, '7') + "\r\n" + simpleRow(20);
    for (size_t chunk : {0, 1000}) {
      const Run r = decode(text, chunk);
      QCOMPARE(r.stats.frames, uint64_t(2));
      QCOMPARE(r.stats.malformed, uint64_t(1));
      QCOMPARE(r.stats.first_problem, std::string("line 3: longer than 65536 bytes"));
      QCOMPARE(r.sink.frames[1].seq, uint32_t(2));
    }
    const Run h = decode(std::string(70000, 'T'));
    QVERIFY(h.error.find("longer than 65536 bytes") != std::string::npos);
  }

  void unterminatedLastLine() {
    std::string good = simpleRow(20);
    good.resize(good.size() - 2);  // no CRLF
    Run r = decode(kHeader + simpleRow(0) + good);
    QCOMPARE(r.stats.frames, uint64_t(2));
    QCOMPARE(r.stats.truncated, uint64_t(0));
    r = decode(kHeader + simpleRow(0) + "20, 5, 6");
    QCOMPARE(r.stats.frames, uint64_t(1));
    QCOMPARE(r.stats.truncated, uint64_t(1));
    QCOMPARE(r.stats.malformed, uint64_t(0));
    QCOMPARE(r.stats.first_problem,
             std::string("line 3: 3 fields, expected 13 (last line, no line end)"));
  }

  void tickWrapsNegative() {
    // HAL_GetTick() = 2147483668 ms printed with %d.
    const Run r = decode(kHeader + simpleRow(-2147483628));
    QCOMPARE(r.sink.frames.size(), size_t(1));
    QCOMPARE(r.sink.frames[0].t_us, uint64_t(2147483668000));
    QCOMPARE(r.sink.frames[0].t_s, 2147483.668);
  }

  void allMemsVariant() {
    const std::string h = std::string(StDatalogDecoder::kAllMemsHeader) + "\r\n";
    const std::string tail =
        ", 1000, 0, 0, 0, 2000, 0, 0, 0, 500, 1013.25, 24.50, 30.10, 40.0, 0.000, 0.000, 0.000, "
        "1.000, 87\r\n";
    const std::string text = h + "23:59:59" + tail + "23:59:59" + tail + "00:00:00" + tail +
                             "00:00:01" + tail + "0:00:02" + tail + "25:00:00" + tail;
    const Run r = decode(text);
    // The bad time of day is 1 row of 6: over the 1 % rule, so refused after the good rows.
    QVERIFY2(r.error.find("1 of 6 data rows are malformed") != std::string::npos, r.error.c_str());
    QVERIFY(r.variant == StDatalogDecoder::Variant::AllMems);
    QCOMPARE(r.stats.frames, uint64_t(5));
    QCOMPARE(r.stats.malformed, uint64_t(1));
    QCOMPARE(r.stats.first_problem,
             std::string("line 7: field 1 (hh:mm:ss): \"25:00:00\" is not a time of day"));
    QCOMPARE(r.sink.frames[0].t_s, 86399.0);
    QCOMPARE(r.sink.frames[2].t_s, 86400.0);  // midnight unwrapped
    QCOMPARE(r.sink.frames[3].t_s, 86401.0);
    QCOMPARE(r.sink.frames[4].t_us, uint64_t(86402000000));
    const BoardSample& b = r.sink.frames[0].boards[0];
    QCOMPARE(b.acc_mps2[0], 9.80665);
    QVERIFY(std::abs(b.gyr_radps[1] - 2 * 0.017453292519943295) < 1e-15);
    QCOMPARE(b.mag_uT[2], 50.0);
    QCOMPARE(b.temp_degC, 24.5);  // T1
    QCOMPARE(r.stats.gaps, uint64_t(0));
    // Wrong ALLMEMS header: the message names the variant.
    std::string bad = h;
    bad.replace(bad.find("qi"), 2, "q0");
    const Run e = decode(bad);
    QVERIFY(
        e.error.find("not a SensorTile ALLMEMS1 header: column 15 is \"q0\", expected \"qi\"") !=
        std::string::npos);
  }
};

QTEST_APPLESS_MAIN(TestStDatalogDecoder)
#include "TestStDatalogDecoder.moc"
