// SPDX-License-Identifier: GPL-3.0-or-later
// The magnetometer calibration view with its collector: coverage grows with
// the samples fed (on the calling thread, as the pipeline would), "Fit now"
// shows the fit (hard iron, verdict) computed on the collector's thread,
// "Save CAL.json" writes a file MagCalibration::fromJson (the reader of
// `rimu attitude --mag-cal`) accepts with the same numbers, "Clear" empties.
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <fstream>
#include <sstream>

#include "magcal/MagCalView.h"
#include "station/MagCalCollector.h"

using namespace rimu;
using station::MagCalCollector;
using widgets::MagCalView;

namespace {

// The true distortion in body axes: m_b = A * F * d + h.
const Eigen::Vector3d kHard(12.0, -7.5, 4.0);
Eigen::Matrix3d softIron() { return Eigen::Vector3d(1.06, 0.96, 1.0).asDiagonal(); }
constexpr double kField_uT = 46;

DeviceInfo oneBoard() {
  DeviceInfo info;
  info.rate_hz = 125;
  info.boards.resize(1);
  info.boards[0].face = RIMU_FACE_PZ;  // R_bs = I, R_bm = the SensorTile swap
  return info;
}

// Directions over a spiral from the pole z = +1 down to z = zEnd, in sensor
// axes (the collector rotates them back with R_bm).
void feed(MagCalCollector& c, double zEnd, int n, double& t) {
  const Eigen::Matrix3d Rbm = fusion::sensorTileMagSwap();
  SensorFrame f;
  f.n_boards = 1;
  f.boards[0].status = kMagFresh;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (1 - zEnd) * (i + 0.5) / n;
    const double az = i * 2.39996;  // golden angle
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    const Eigen::Vector3d d(r * std::cos(az), r * std::sin(az), z);
    const Eigen::Vector3d m_b = softIron() * d * kField_uT + kHard;
    const Eigen::Vector3d m_s = Rbm.transpose() * m_b;
    f.t_s = t += 0.01;
    f.boards[0].mag_uT = {m_s[0], m_s[1], m_s[2]};
    c.onSensorFrame(f);
  }
}

}  // namespace

class TestMagCal : public QObject {
  Q_OBJECT
 private slots:
  void coverageGrowsFitShowsAndSaves() {
    MagCalCollector c;
    MagCalView v;
    QObject::connect(&v, &MagCalView::fitRequested, &c, [&c] { c.requestFit(); });
    QObject::connect(&v, &MagCalView::clearRequested, &c, [&c] { c.clear(); });
    v.resize(1200, 800);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    c.onDeviceInfo(oneBoard());
    double t = 0;
    // The upper cap only (z from 1 to 0.5: a quarter of the sphere's area).
    feed(c, 0.5, 400, t);
    QTRY_VERIFY(c.snapshot().sources.size() == 1 && c.snapshot().sources[0].samples == 400);
    v.showSnapshot(c.snapshot());
    QCOMPARE(v.currentSource(), QString("b1"));
    const double first = v.current()->live_coverage_pct;
    QVERIFY2(first > 5 && first < 80, qPrintable(QString::number(first)));
    // The rest of the sphere: the coverage grows.
    feed(c, -1, 1600, t);
    QTRY_VERIFY(c.snapshot().sources[0].samples == 2000);
    c.requestFit();
    QTRY_VERIFY(c.snapshot().sources[0].have_fit && c.snapshot().sources[0].cal.samples == 2000);
    v.showSnapshot(c.snapshot());
    const widgets::MagSourceSnapshot* s = v.current();
    QVERIFY(s->have_fit);
    QVERIFY2(s->cal.coverage_pct > 95, qPrintable(QString::number(s->cal.coverage_pct)));
    QVERIFY(s->cal.coverage_pct > first);
    QVERIFY((s->cal.hard_iron_uT - kHard).norm() < 0.05);
    QVERIFY(std::abs(s->cal.field_uT - kField_uT) < 1.5);  // the geometric mean of the axes
    QVERIFY(s->cal.pass);
    QCOMPARE(s->corrected_uT.size(), s->raw_uT.size());
    QVERIFY(v.detailsText().contains("Verdict: pass"));
    QVERIFY(v.detailsText().contains("Hard iron [µT]: 12.00, -7.50, 4.00"));
    QCOMPARE(v.sourcesTable()->item(0, 4)->text(), QString("pass"));
    QVERIFY(v.findChild<QPushButton*>("magSave")->isEnabled());
    v.sphere()->grab();  // paints without data errors

    // Save: the file the CLI reads.
    QTemporaryDir dir;
    const QString path = dir.filePath("b1-mag.json");
    QString error;
    QVERIFY2(v.saveTo(path, &error), qPrintable(error));
    std::ifstream in(path.toStdString());
    std::stringstream text;
    text << in.rdbuf();
    auto back = attitude::MagCalibration::fromJson(text.str());
    QVERIFY2(back, back ? "" : back.error().message.c_str());
    QVERIFY(back->hard_iron_uT.isApprox(s->cal.hard_iron_uT, 1e-9));
    QVERIFY(back->soft_iron.isApprox(s->cal.soft_iron, 1e-9));
    // A fit that cannot be written is one clear message.
    QVERIFY(!v.saveTo(dir.filePath("no/such/dir/x.json"), &error));
    QVERIFY(error.startsWith("Cannot save"));

    // Fit now through the button: the version moves on.
    const uint64_t before = c.snapshot().version;
    QTest::mouseClick(v.findChild<QPushButton*>("magFit"), Qt::LeftButton);
    QTRY_VERIFY(c.snapshot().version > before);

    // Clear: no points, no fit, nothing to save.
    QTest::mouseClick(v.findChild<QPushButton*>("magClear"), Qt::LeftButton);
    QTRY_VERIFY(c.snapshot().sources[0].samples == 0 && !c.snapshot().sources[0].have_fit);
    v.showSnapshot(c.snapshot());
    QVERIFY(!v.findChild<QPushButton*>("magSave")->isEnabled());
    QVERIFY(!v.saveTo(path, &error));
    QVERIFY(error.contains("no fit"));
  }

  void tooFewPointsSayWhy() {
    MagCalCollector c;
    c.onDeviceInfo(oneBoard());
    double t = 0;
    feed(c, 0.8, 30, t);
    c.requestFit();
    QTRY_VERIFY(!c.snapshot().sources.empty() && !c.snapshot().sources[0].error.empty());
    MagCalView v;
    v.showSnapshot(c.snapshot());
    QVERIFY(v.detailsText().contains("usable samples, expected at least"));
    QCOMPARE(v.sourcesTable()->item(0, 4)->text(), QString("no fit"));
  }
};

QTEST_MAIN(TestMagCal)
#include "TestMagCal.moc"
