// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu export-hdf5`: a simulated recording written as HDF5 and read back
// with the HDF5 C API (and h5dump when installed): groups per source, SI
// values identical to the decoder's channels, units attributes, the time
// vector; bad input is one clear line.
#include <hdf5.h>

#include <QDir>
#include <QFile>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <fstream>
#include <iterator>

#include "CliRunner.h"
#include "formats/ChannelCollector.h"
#include "formats/FormatDetect.h"

using rimu::test::runCli;
using namespace rimu;

namespace {
std::vector<double> readDataset(hid_t file, const char* path) {
  std::vector<double> v;
  hid_t ds = H5Dopen2(file, path, H5P_DEFAULT);
  if (ds < 0) return v;
  hid_t sp = H5Dget_space(ds);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  v.resize(n);
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(ds);
  return v;
}
std::string readStringAttr(hid_t file, const char* obj, const char* name) {
  hid_t a = H5Aopen_by_name(file, obj, name, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) return {};
  hid_t t = H5Aget_type(a);
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  H5Tclose(t);
  H5Aclose(a);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}
bool sameOrBothNan(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
}  // namespace

class TestCliHdf5 : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;

 private slots:
  void exportsEverySourceAndReadsBack() {
    const QString rec = tmp_.filePath("run.rimu");
    auto s = runCli({"simulate", "--duration", "8", "--seed", "2", "--out", rec});
    QVERIFY2(s.exitCode == 0, qPrintable(s.err));
    const QString h5 = tmp_.filePath("run.h5");
    auto e = runCli({"export-hdf5", rec, "--out", h5});
    QVERIFY2(e.exitCode == 0, qPrintable(e.err));
    QVERIFY(e.out.contains("channels"));

    // The reference: the same channels decoded in process.
    std::ifstream f(rec.toStdString(), std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), {});
    auto dec = formats::makeDecoder(formats::Format::Rimu, {});
    formats::CollectorOptions opt;
    opt.channels = "*";
    formats::ChannelCollector col(opt);
    dec->feed(bytes.data(), bytes.size(), col);
    dec->finish(col);
    QVERIFY(col.finish().ok());

    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    hid_t file = H5Fopen(h5.toUtf8().constData(), H5F_ACC_RDONLY, H5P_DEFAULT);
    QVERIFY(file >= 0);
    QCOMPARE(readStringAttr(file, "/", "format"), std::string("rimu"));
    int boards = 0, stim = 0, ahrs = 0;
    for (const formats::Column& c : col.columns()) {
      const std::string name = c.name;
      const auto dot = name.find('.');
      const std::string src = name.substr(0, dot);
      const bool board = src[0] == 'b' && std::isdigit(static_cast<unsigned char>(src[1]));
      const std::string path = (board ? "/boards/" + src : "/" + src) + "/" + name.substr(dot + 1);
      const auto v = readDataset(file, path.c_str());
      QVERIFY2(v.size() == c.values.size(), path.c_str());
      for (size_t i = 0; i < v.size(); ++i)
        QVERIFY2(sameOrBothNan(v[i], c.values[i]), path.c_str());
      QCOMPARE(readStringAttr(file, path.c_str(), "units"), c.unit);
      boards += board;
      stim += src == "stim";
      ahrs += src == "ahrs";
    }
    QVERIFY(boards >= 6 * 9);  // gyr, acc, mag x 3 axes per board
    QVERIFY(stim > 0);
    QVERIFY(ahrs > 0);
    // The boards' time vector: 125 Hz from the first frame.
    const auto t = readDataset(file, "/boards/time_s");
    QVERIFY(t.size() > 900);
    QVERIFY(std::fabs((t[1] - t[0]) - 1.0 / 125) < 1e-12);
    QCOMPARE(readStringAttr(file, "/boards/time_s", "units"), std::string("s"));
    QVERIFY(!readDataset(file, "/stim/time_s").empty());
    H5Fclose(file);

    // h5dump, the HDF5 command line tool, reads it too.
    if (!QStandardPaths::findExecutable("h5dump").isEmpty()) {
      QProcess p;
      p.start("h5dump", {"-A", "-d", "/boards/b1/gyr.x", h5});
      QVERIFY(p.waitForFinished(30000));
      QCOMPARE(p.exitCode(), 0);
      const QString out = QString::fromUtf8(p.readAllStandardOutput());
      QVERIFY(out.contains("\"rad/s\""));
      QVERIFY(out.contains("DATASET \"/boards/b1/gyr.x\""));
    }
  }

  // Issue #17 item 12: who and when. A session directory's export carries the device and
  // board serials and faces of DEVICE_INFO and the recorder's start time.
  void carriesSerialsFacesAndStart() {
    const QString d = tmp_.filePath("session");
    QVERIFY(QDir().mkpath(d));
    auto s = runCli({"simulate", "--duration", "3", "--seed", "2", "--out", d + "/stream.rimu"});
    QVERIFY2(s.exitCode == 0, qPrintable(s.err));
    QFile m(d + "/manifest.json");
    QVERIFY(m.open(QIODevice::WriteOnly));
    m.write("{\"format\": \"rimu-session\", \"version\": 1, \"stream\": \"stream.rimu\", "
            "\"start_s\": 1800000000, \"complete\": true, \"bytes\": 1, \"gaps\": [], "
            "\"events\": []}");
    m.close();
    const QString h5 = tmp_.filePath("session.h5");
    auto r = runCli({"export-hdf5", d, "--out", h5});
    QVERIFY2(r.exitCode == 0, qPrintable(r.err));
    hid_t f = H5Fopen(h5.toUtf8().constData(), H5F_ACC_RDONLY, H5P_DEFAULT);
    QVERIFY(f >= 0);
    QCOMPARE(readStringAttr(f, "/", "start_utc"), std::string("2027-01-15T08:00:00Z"));
    QVERIFY(!readStringAttr(f, "/", "device_serial").empty());
    QVERIFY(!readStringAttr(f, "/", "firmware").empty());
    QCOMPARE(readStringAttr(f, "/boards/b3", "serial"), std::string("SIM-B3"));
    QCOMPARE(readStringAttr(f, "/boards/b3", "face"), std::string("+Y"));
    QCOMPARE(readStringAttr(f, "/boards/b6", "face"), std::string("-Z"));
    H5Fclose(f);
  }

  void badInputIsOneClearLine() {
    auto r = runCli({"export-hdf5", tmp_.filePath("missing.rimu"), "--out", tmp_.filePath("x.h5")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.startsWith("rimu: rimu export-hdf5:") || r.err.contains("export-hdf5"));
    r = runCli({"export-hdf5", tmp_.filePath("missing.rimu")});
    QCOMPARE(r.exitCode, 2);
    QVERIFY(r.err.contains("--out FILE.h5 is required"));
    const QString rec = tmp_.filePath("short.rimu");
    QVERIFY(runCli({"simulate", "--duration", "1", "--out", rec}).exitCode == 0);
    r = runCli({"export-hdf5", rec, "--out", tmp_.filePath("no/such/dir/x.h5")});
    QCOMPARE(r.exitCode, 1);
    QVERIFY(r.err.contains("cannot create the HDF5 file"));
    QCOMPARE(r.err.count('\n'), 1);
  }
};

QTEST_GUILESS_MAIN(TestCliHdf5)
#include "TestCliHdf5.moc"
