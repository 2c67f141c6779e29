// SPDX-License-Identifier: GPL-3.0-or-later
// Frames -> CSV table: columns by source, reference repetition, NaN as empty
// fields, numbers that read back to the same double.
#include <QTest>
#include <cstdio>
#include <string>

#include "StreamBuilder.h"
#include "formats/FrameTable.h"
#include "protocol/RimuDecoder.h"

using namespace rimu;

namespace {
std::string readAll(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}
std::vector<std::string> split(const std::string& s, char d) {
  std::vector<std::string> v;
  size_t a = 0;
  for (size_t b; (b = s.find(d, a)) != std::string::npos; a = b + 1)
    v.push_back(s.substr(a, b - a));
  v.push_back(s.substr(a));
  return v;
}
}  // namespace

class TestFrameTable : public QObject {
  Q_OBJECT
 private slots:
  void cubeStreamWithReferences() {
    DeviceInfo info;
    info.boards.resize(2);
    info.flags = RIMU_INFO_HAS_STIM300 | RIMU_INFO_HAS_AHRS;
    std::FILE* f = std::tmpfile();
    formats::CsvFrameWriter w(f);
    w.onDeviceInfo(info);
    SensorFrame fr;
    fr.n_boards = 2;
    fr.t_s = 0.008;
    fr.seq = 7;
    fr.boards[0].gyr_radps = {0.1, -0.2, 1.0 / 3.0};
    fr.boards[0].acc_mps2 = {0, 0, -9.80665};
    fr.boards[0].temp_degC = 25.5;
    w.onSensorFrame(fr);  // no reference yet: empty fields
    StimSample s;
    s.gyr = {1e-5, 2e-5, 3e-5};
    s.acc = {0.5, 0.25, 0.125};
    s.incl = {0, 0, 9.8};
    s.temp_degC[0] = 20;
    s.temp_degC[1] = 22;
    w.onStimSample(s);
    AhrsSample a;
    a.heading_deg = 359.5;
    a.pitch_deg = -1;
    a.roll_deg = 2;
    a.mag_uT = {20, 0, 40};
    w.onAhrsSample(a);
    fr.seq = 9;
    w.onSensorFrame(fr);
    QVERIFY(w.flush("test"));
    const auto lines = split(readAll(f), '\n');
    std::fclose(f);
    QCOMPARE(lines.size(), size_t(4));  // header, 2 rows, trailing empty
    const auto h = split(lines[0], ',');
    QCOMPARE(h.size(), size_t(2 + 2 * 10 + 10 + 6));
    QCOMPARE(h[2], std::string("b1.gyr.x"));
    QCOMPARE(h[11], std::string("b1.temp"));
    QCOMPARE(h[22], std::string("stim.gyr.x"));
    QCOMPARE(h[31], std::string("stim.temp"));
    QCOMPARE(h[32], std::string("ahrs.heading"));
    QCOMPARE(h[37], std::string("ahrs.mag.z"));
    const auto r1 = split(lines[1], ','), r2 = split(lines[2], ',');
    QCOMPARE(r1.size(), h.size());
    QCOMPARE(r1[0], std::string("0.008"));
    QCOMPARE(r1[1], std::string("7"));
    QCOMPARE(std::stod(r1[4]), 1.0 / 3.0);  // shortest form that reads back exactly
    QCOMPARE(r1[8], std::string(""));       // NaN (no magnetometer sample) -> empty
    QCOMPARE(r1[11], std::string("25.5"));
    QCOMPARE(r1[22], std::string(""));  // no STIM300 sample yet
    QCOMPARE(r2[22], std::string("1e-05"));
    QCOMPARE(r2[31], std::string("21"));  // mean of the gyro temperatures present
    QCOMPARE(r2[32], std::string("359.5"));
    QCOMPARE(r2[37], std::string("40"));
  }

  void framesWithoutDeviceInfoGetTheirBoards() {
    std::FILE* f = std::tmpfile();
    formats::CsvFrameWriter w(f);
    SensorFrame fr;
    fr.n_boards = 1;
    fr.boards[0].gyr_radps = {1, 2, 3};
    w.onSensorFrame(fr);
    QVERIFY(w.flush("test"));
    const auto lines = split(readAll(f), '\n');
    std::fclose(f);
    QCOMPARE(lines[0], std::string("t_s,seq,b1.gyr.x,b1.gyr.y,b1.gyr.z,b1.acc.x,b1.acc.y,b1.acc.z,"
                                   "b1.mag.x,b1.mag.y,b1.mag.z,b1.temp"));
    QCOMPARE(lines[1], std::string("0,0,1,2,3,,,,,,,"));
  }

  void rawStimAndImuStreams() {
    std::FILE* f = std::tmpfile();
    formats::CsvFrameWriter w(f);
    StimSample s;
    s.gyr_output = StimOutput::Increment;
    s.gyr = {1, 2, 3};
    s.acc = {4, 5, 6};
    s.seq = 3;
    s.t_s = 0.5;
    w.onStimSample(s);
    QVERIFY(w.flush("test"));
    auto lines = split(readAll(f), '\n');
    std::fclose(f);
    QCOMPARE(lines[0], std::string("t_s,seq,stim.dang.x,stim.dang.y,stim.dang.z,stim.acc.x,"
                                   "stim.acc.y,stim.acc.z,stim.temp"));
    QCOMPARE(lines[1], std::string("0.5,3,1,2,3,4,5,6,"));

    f = std::tmpfile();
    formats::CsvFrameWriter w2(f);
    ImuSample m;
    m.index = 4;
    m.t_s = 0.04;
    m.acc_mps2 = {0, 0, 9.81};
    w2.onImuSample(m);
    QVERIFY(w2.flush("test"));
    lines = split(readAll(f), '\n');
    std::fclose(f);
    QCOMPARE(lines[0].substr(0, 30), std::string("t_s,seq,imu.gyr.x,imu.gyr.y,im"));
    QCOMPARE(lines[1], std::string("0.04,4,,,,0,0,9.81,,,,"));
  }

  void writeErrorsAreReported() {
    std::FILE* f = std::fopen("/dev/full", "w");
    if (!f) QSKIP("no /dev/full on this system");
    std::setvbuf(f, nullptr, _IONBF, 0);
    formats::CsvFrameWriter w(f);
    ImuSample m;
    w.onImuSample(m);
    const Status st = w.flush("out.csv");
    std::fclose(f);
    QVERIFY(!st);
    QVERIFY(st.error().message.find("cannot write out.csv") != std::string::npos);
  }
};

QTEST_APPLESS_MAIN(TestFrameTable)
#include "TestFrameTable.moc"
