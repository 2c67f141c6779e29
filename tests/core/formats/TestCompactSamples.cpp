// SPDX-License-Identifier: GPL-3.0-or-later
// CompactSamples (issue 19): a channel's samples kept as LSB counts, bit for
// bit the doubles pushed, in a fraction of their memory; anything that is not
// a count turns the column into exact doubles. And ChannelCollector keeps a
// cube recording's gyroscope and accelerometer columns that way.
#include <QTest>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "formats/ChannelCollector.h"
#include "formats/CompactSamples.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;
using namespace rimu::formats;

namespace {
BoardInfo board() {
  BoardInfo b;
  b.acc_mg_per_lsb = double(0.061f);  // LSM6DSM at +-2 g (DEVICE_INFO's float32)
  b.gyr_mdps_per_lsb = double(8.75f);  // LSM6DSM at 245 dps
  b.mag_mgauss_per_lsb = double(1.5f);  // LSM303AGR
  b.temp_lsb_per_degC = 256;
  return b;
}
bool sameBits(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}
bool sameAll(const CompactSamples& c, const std::vector<double>& want) {
  if (c.size() != want.size()) return false;
  const std::vector<double> got = c.toVector();
  for (size_t i = 0; i < want.size(); ++i)
    if (!sameBits(got[i], want[i]) || !sameBits(c[i], want[i])) return false;
  return true;
}
}  // namespace

class TestCompactSamples : public QObject {
  Q_OBJECT

 private slots:
  void countsAreExactAndSmall() {
    const double lsb = boardLsb(board()).gyr_radps;
    CompactSamples c(lsb);
    std::vector<double> want;
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0, 4);  // a gyro at rest: a few counts
    const int n = 100000 + 37;                      // many blocks and a partial one
    for (int i = 0; i < n; ++i) {
      double v = std::lround(120 + noise(rng)) * lsb;
      if (i % 1000 == 500 || (i >= 7000 && i < 7300)) v = kNaN;  // gaps, whole blocks too
      if (i == 9000) v = -32768 * lsb;                          // the extremes
      if (i == 9001) v = 32767 * lsb;
      c.push_back(v);
      want.push_back(v);
    }
    c.pushMissing(5);
    want.insert(want.end(), 5, kNaN);
    QVERIFY(c.isCounts());
    QVERIFY(sameAll(c, want));
    // 8 bytes a sample as doubles, 2 as int16: this is well under 2.
    QVERIFY2(double(c.memoryBytes()) < 1.5 * double(c.size()),
             qPrintable(QString::number(double(c.memoryBytes()) / double(c.size()))));
  }

  void notACountTurnsIntoExactDoubles() {
    const double lsb = boardLsb(board()).acc_mps2;
    for (const double odd : {0.1, -0.0, std::numeric_limits<double>::infinity(), 1e300,
                             -std::numeric_limits<double>::quiet_NaN()}) {
      CompactSamples c(lsb);
      std::vector<double> want;
      for (int i = 0; i < 200; ++i) {
        const double v = (i == 150) ? odd : (16384 + i % 7) * lsb;
        c.push_back(v);
        want.push_back(v);
      }
      QVERIFY(!c.isCounts());
      QVERIFY(sameAll(c, want));
    }
    CompactSamples plain;  // no LSB: doubles
    plain.push_back(1.5);
    plain.pushMissing(2);
    QVERIFY(!plain.isCounts());
    QVERIFY(sameAll(plain, {1.5, kNaN, kNaN}));
  }

  // The collector keeps a cube's gyroscope and accelerometer columns as
  // counts: a decoded stream's values, exact, in under 1.5 bytes a sample.
  void collectorKeepsCubeColumnsCompact() {
    DeviceInfo info;
    info.rate_hz = 125;
    info.boards.assign(6, board());
    CollectorOptions o;
    o.channels = "b*.gyr*,b*.acc*";
    ChannelCollector col(o);
    col.onDeviceInfo(info);
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 6);
    std::vector<std::vector<double>> want(36);
    const int frames = 60000;
    for (int i = 0; i < frames; ++i) {
      SensorFrame f;
      f.t_s = i / 125.0;
      f.n_boards = 6;
      for (int b = 0; b < 6; ++b) {
        const BoardLsb l = boardLsb(info.boards[size_t(b)]);
        for (int k = 0; k < 3; ++k) {
          f.boards[size_t(b)].gyr_radps[size_t(k)] = std::lround(noise(rng) - 40 * k) * l.gyr_radps;
          f.boards[size_t(b)].acc_mps2[size_t(k)] = std::lround(noise(rng) + 16000 * (k == 2)) * l.acc_mps2;
        }
      }
      if (i == 777) continue;  // a lost frame: NaN slots
      col.onSensorFrame(f);
      for (int b = 0; b < 6; ++b)
        for (int k = 0; k < 3; ++k) {
          if (i == 778)
            for (int s = 0; s < 2; ++s) want[size_t(b * 6 + s * 3 + k)].push_back(kNaN);
          want[size_t(b * 6 + k)].push_back(f.boards[size_t(b)].gyr_radps[size_t(k)]);
          want[size_t(b * 6 + 3 + k)].push_back(f.boards[size_t(b)].acc_mps2[size_t(k)]);
        }
    }
    QVERIFY(col.finish().ok());
    QCOMPARE(col.columns().size(), size_t{36});
    size_t bytes = 0, samples = 0;
    for (size_t i = 0; i < 36; ++i) {
      const Column& c = col.columns()[i];
      QVERIFY2(c.values.isCounts(), c.name.c_str());
      QVERIFY2(sameAll(c.values, want[i]), c.name.c_str());
      bytes += c.values.memoryBytes();
      samples += c.values.size();
    }
    QCOMPARE(col.columns()[0].missing, uint64_t{1});
    QVERIFY2(double(bytes) < 1.5 * double(samples),
             qPrintable(QString::number(double(bytes) / double(samples))));
  }
};

QTEST_APPLESS_MAIN(TestCompactSamples)
#include "TestCompactSamples.moc"
