// SPDX-License-Identifier: GPL-3.0-or-later
// ChannelCollector: glob selection, columns named like the CSV table, NaN for
// missing samples on the nominal time grid, --skip, rate from time stamps.
#include <QTest>
#include <cmath>

#include "formats/ChannelCollector.h"

using namespace rimu;
using namespace rimu::formats;

namespace {
DeviceInfo cubeInfo(int boards, double rate) {
  DeviceInfo d;
  d.rate_hz = rate;
  d.boards.resize(static_cast<size_t>(boards));
  return d;
}
SensorFrame frame(double t, int boards, double v) {
  SensorFrame f;
  f.t_s = t;
  f.n_boards = boards;
  for (int b = 0; b < boards; ++b) {
    f.boards[static_cast<size_t>(b)].gyr_radps = {v, v + 1, v + 2};
    f.boards[static_cast<size_t>(b)].acc_mps2 = {-v, -v, -v};
  }
  return f;
}
}  // namespace

class TestChannelCollector : public QObject {
  Q_OBJECT

 private slots:
  void globs() {
    QVERIFY(globMatch("b*.gyr.*", "b1.gyr.x"));
    QVERIFY(globMatch("b*.gyr.*", "b12.gyr.z"));
    QVERIFY(!globMatch("b*.gyr.*", "b1.acc.x"));
    QVERIFY(!globMatch("b*.gyr.*", "stim.gyr.x"));
    QVERIFY(globMatch("*.gyr.*", "stim.gyr.x"));
    QVERIFY(globMatch("b?.acc.z", "b3.acc.z"));
    QVERIFY(!globMatch("b?.acc.z", "b10.acc.z"));
    QVERIFY(globMatch("*", "anything"));
    QVERIFY(globMatch("stim.gyr.x", "stim.gyr.x"));
    QVERIFY(!globMatch("stim.gyr.x", "stim.gyr.xx"));
    auto g = parseGlobs(" b*.gyr.* , stim.gyr.z");
    QVERIFY(g.ok());
    QCOMPARE(g->size(), size_t{2});
    QCOMPARE(QString::fromStdString((*g)[0]), QString("b*.gyr.*"));
    QCOMPARE(QString::fromStdString((*g)[1]), QString("stim.gyr.z"));
    QVERIFY(!parseGlobs("a,,b").ok());
    QVERIFY(!parseGlobs("").ok());
  }

  void cubeColumnsWithGapsAndSkip() {
    CollectorOptions o;
    o.channels = "b*.gyr.x,b2.acc.*";
    o.skip_s = 0.05;  // drops t = 0.00 .. 0.04
    ChannelCollector c(o);
    c.onDeviceInfo(cubeInfo(2, 100));
    for (int k = 0; k < 100; ++k) {
      if (k >= 40 && k < 43) continue;                          // three frames lost
      if (k == 70) continue;                                    // one more
      c.onSensorFrame(frame(k * 0.01 + 1e-5 * (k % 3), 2, k));  // a little jitter
    }
    c.onSensorFrame(frame(0.5, 2, 0));  // time going back: dropped
    QVERIFY(c.finish().ok());
    const auto& cols = c.columns();
    QCOMPARE(cols.size(), size_t{5});
    QCOMPARE(QString::fromStdString(cols[0].name), QString("b1.gyr.x"));
    QCOMPARE(QString::fromStdString(cols[1].name), QString("b2.gyr.x"));
    QCOMPARE(QString::fromStdString(cols[2].name), QString("b2.acc.x"));
    QCOMPARE(QString::fromStdString(cols[0].unit), QString("rad/s"));
    QCOMPARE(QString::fromStdString(cols[2].unit), QString("m/s^2"));
    QCOMPARE(cols[0].rate_hz, 100.0);
    QVERIFY(std::abs(cols[0].t0_s - 0.05) < 1e-4);
    QCOMPARE(cols[0].values.size(), size_t{95});  // slots 5 .. 99
    QCOMPARE(cols[0].missing, uint64_t{4});
    QCOMPARE(cols[0].values[0], 5.0);
    QVERIFY(std::isnan(cols[0].values[35]) && std::isnan(cols[0].values[37]));
    QCOMPARE(cols[0].values[38], 43.0);
    QVERIFY(std::isnan(cols[0].values[65]));
    QCOMPARE(cols[0].values[94], 99.0);
    QCOMPARE(cols[2].values[0], -5.0);
    QCOMPARE(c.droppedOutOfOrder(), uint64_t{1});
    QCOMPARE(c.available().size(), size_t{20});
  }

  void rateFromTimeStampsForCsvRows() {
    CollectorOptions o;
    ChannelCollector c(o);
    for (int k = 0; k < 50; ++k) {
      if (k == 30) continue;
      ImuSample s;
      s.t_s = 10 + k * 0.005;
      s.gyr_radps = {1.0 * k, 0, 0};
      s.acc_mps2 = {0, 0, 9.8};
      c.onImuSample(s);
    }
    QVERIFY(c.finish().ok());
    const auto& cols = c.columns();
    QCOMPARE(cols.size(), size_t{6});  // imu.gyr.* and imu.acc.* by default
    QCOMPARE(QString::fromStdString(cols[5].name), QString("imu.acc.z"));
    QVERIFY(std::abs(cols[0].rate_hz - 200) < 1e-6);
    QCOMPARE(cols[0].values.size(), size_t{50});
    QVERIFY(std::isnan(cols[0].values[30]));
    QCOMPARE(cols[0].values[31], 31.0);
  }

  // ST DataLog files and RIMU tables have no DEVICE_INFO: the frame's boards
  // and the time stamps' rate are used. Fused samples are a source too.
  void framesWithoutDeviceInfoAndFusedSamples() {
    CollectorOptions o;
    o.channels = "b2.gyr.x,fused.gyr.z";
    ChannelCollector c(o);
    for (int k = 0; k < 40; ++k) {
      SensorFrame f;
      f.t_s = k * 0.02;  // 50 Hz
      f.n_boards = 2;
      f.boards[1].gyr_radps = {0.5 * k, 0, 0};
      c.onSensorFrame(f);
      FusedSample fs;
      fs.t_s = f.t_s;
      fs.gyr_radps = {0, 0, -1.0 * k};
      c.onFusedSample(fs);
    }
    QVERIFY(c.finish().ok());
    const auto& cols = c.columns();
    QCOMPARE(cols.size(), size_t{2});
    QCOMPARE(QString::fromStdString(cols[0].name), QString("b2.gyr.x"));
    QCOMPARE(QString::fromStdString(cols[1].name), QString("fused.gyr.z"));
    QVERIFY(std::abs(cols[0].rate_hz - 50) < 1e-6);
    QCOMPARE(cols[0].values.size(), size_t{40});
    QCOMPARE(cols[0].values[7], 3.5);
    QCOMPARE(cols[1].values[39], -39.0);
  }

  void hugeTimeJumpEndsTheSource() {
    CollectorOptions o;
    o.channels = "imu.gyr.x";
    o.rate_hz = 10;
    o.max_gap_s = 100;
    ChannelCollector c(o);
    ImuSample s;
    for (int k = 0; k < 5; ++k) {
      s.t_s = k * 0.1;
      c.onImuSample(s);
    }
    s.t_s = 1e9;  // a corrupt time stamp
    c.onImuSample(s);
    s.t_s = 0.5;
    c.onImuSample(s);
    QVERIFY(c.finish().ok());
    QCOMPARE(c.columns()[0].values.size(), size_t{5});
    QCOMPARE(c.warnings().size(), size_t{1});
    QVERIFY(c.warnings()[0].find("time jumps by") != std::string::npos);
  }

  void errors() {
    {
      CollectorOptions o;
      o.channels = "b9.*";
      ChannelCollector c(o);
      c.onDeviceInfo(cubeInfo(1, 125));
      c.onSensorFrame(frame(0, 1, 1));
      auto st = c.finish();
      QVERIFY(!st.ok());
      QVERIFY(st.error().message.rfind("no channel matches \"b9.*\" (the stream has: b1.gyr.x, "
                                       "b1.gyr.y",
                                       0) == 0);
    }
    {
      CollectorOptions o;
      o.skip_s = 10;
      ChannelCollector c(o);
      c.onDeviceInfo(cubeInfo(1, 125));
      c.onSensorFrame(frame(0, 1, 1));
      c.onSensorFrame(frame(0.008, 1, 1));
      auto st = c.finish();
      QVERIFY(!st.ok());
      QCOMPARE(QString::fromStdString(st.error().message),
               QString("no sample left after skipping the first 10 s"));
    }
    {
      ChannelCollector c(CollectorOptions{});
      QCOMPARE(QString::fromStdString(c.finish().error().message),
               QString("no samples were decoded"));
    }
    {
      CollectorOptions o;
      o.channels = ",";
      ChannelCollector c(o);
      QVERIFY(c.finish().error().message.find("empty pattern") != std::string::npos);
    }
  }
};

QTEST_APPLESS_MAIN(TestChannelCollector)
#include "TestChannelCollector.moc"
