// SPDX-License-Identifier: GPL-3.0-or-later
// RIMU Station on the emulated firmware (QEMU netduinoplus2, firmware/qemu/run):
// the station connects to the device's pty by path, streams, and a weight
// table uploaded from its Weights view ("Upload to device") is verified by the
// station and reads back from the device byte for byte.
#include <QFile>
#include <QFileInfo>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>

#include "CliRunner.h"
#include "StationOnPort.h"
#include "fusion/WeightFiles.h"
#include "session/Session.h"
#include "station/DeviceCommands.h"
#include "station/MainWindow.h"
#include "weights/WeightsView.h"

using namespace rimu;

class TestFirmwareStation : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;
  QProcess device_;
  QString link_;

 private slots:
  void initTestCase() {
    QVERIFY(dir_.isValid());
    link_ = dir_.filePath("rimu-fw");
    device_.start(QStringLiteral(RIMU_QEMU_RUN),
                  {link_, "--build", QStringLiteral(RIMU_BUILD_DIR), "--", "--seed", "4"});
    QVERIFY(device_.waitForStarted(5000));
    QVERIFY2(device_.waitForReadyRead(60000), qPrintable(device_.readAllStandardError()));
    QVERIFY(QString::fromUtf8(device_.readLine()).startsWith("/dev/pts/"));
  }

  void cleanupTestCase() {
    device_.terminate();
    QVERIFY(device_.waitForFinished(20000));
  }

  void weightsViewUploadReadsBackIdentical() {
    const QString json = dir_.filePath("w.json");
    const auto r = test::runCli({"weights", QStringLiteral(RIMU_TEST_DATA) + "/fusion/allan-cube.json",
                                 "--method", "inverse-variance", "--out", json});
    QCOMPARE(r.exitCode, 0);
    QFile f(json);
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto table = fusion::parseWeightsJson(f.readAll().toStdString());
    QVERIFY(table);
    auto blob = fusion::toBlob(*table);
    QVERIFY(blob);

    QSettings settings(dir_.filePath("station.ini"), QSettings::IniFormat);
    station::MainWindow w(settings);
    QVERIFY(test::showAndConnect(w, link_));
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > 0, 30000);
    // QEMU 7.2's pty backend treats the pty as unconnected until its next
    // check, up to a second after the station opened it (docs/firmware.md
    // section 7): meanwhile it drops every byte that does not fit into the
    // pty, and a station held up in that second (a loaded host) receives a
    // packet with a hole in it, a CRC error of the link, not of the device or
    // the station. The check below starts once the station has received three
    // seconds of the device's stream, well after that window.
    const double t0 = w.session().health().device_t_s;
    QVERIFY(std::isfinite(t0));
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s - t0 >= 3.0 &&
                                 w.session().health().stats.frames > 100,
                             60000);
    QCOMPARE(w.session().health().n_boards, 6);
    const uint64_t crcBefore = w.session().health().stats.crc_errors;
    if (crcBefore > 0)
      qInfo("%llu CRC error(s) while QEMU still took the pty for unconnected",
            static_cast<unsigned long long>(crcBefore));

    w.weightsView()->setTable(*table);
    auto* upload = w.weightsView()->findChild<QPushButton*>("upload");
    QVERIFY(upload && upload->isEnabled());
    upload->click();
    QTRY_VERIFY_WITH_TIMEOUT(w.weightsView()->uploadText().contains("verified"), 20000);

    QSignalSpy read(&w.commands(), &station::DeviceCommands::weightsRead);
    w.commands().readWeights();
    QTRY_COMPARE_WITH_TIMEOUT(read.count(), 1, 20000);
    QVERIFY(read.at(0).at(0).toBool());
    const QByteArray got = read.at(0).at(1).toByteArray();
    QCOMPARE(got, QByteArray(reinterpret_cast<const char*>(blob->data()), qsizetype(blob->size())));
    // From the check on, the link is lossless: QEMU blocks while the pty is full.
    QCOMPARE(w.session().health().stats.crc_errors, crcBefore);
    w.disconnectSource();
  }
};

QTEST_MAIN(TestFirmwareStation)
#include "TestFirmwareStation.moc"
