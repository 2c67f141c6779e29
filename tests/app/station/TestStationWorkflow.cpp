// SPDX-License-Identifier: GPL-3.0-or-later
// End to end, as a user works (issue 8 item 9, "Done means"): from an
// unplugged board to exported weight files without the command line.
//   `rimu simulate --pty --profile static --speed 10` on a real pseudo-terminal
//   -> the device panel: "Serial port", the pty's path typed, Connect
//   -> live data drawn, health counters counting
//   -> the characterization view's own controls: duration, skip warm-up, Start
//   -> the Allan curves and the parameter table fill, the session ends
//   -> "Compute weights": the weights view opens with a valid table
//   -> "Save / export…" in every format through the view's own file dialog
//   -> the files read back with core's readers: the JSON's weights equal the
//      view's table cell by cell, the blob's CRC-32 is right and equals the
//      C header's RIMU_WEIGHTS_CRC32.
// Only widgets are clicked and typed into; the runner and the views are
// never called directly.
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFileDialog>
#include <QLineEdit>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QSettings>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <cmath>

#include "allan/CharacterizationView.h"
#include "fusion/WeightFiles.h"
#include "live/LiveView.h"
#include "plot/CurvePlot.h"
#include "plot/PlotView.h"
#include "session/Session.h"
#include "station/CharacterizationRunner.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/MainWindow.h"
#include "weights/WeightsView.h"

using namespace rimu;

namespace {
QByteArray readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}
std::string str(const QByteArray& b) { return std::string(b.constData(), size_t(b.size())); }
}  // namespace

class TestStationWorkflow : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

  // Clicks `button`, which opens a modal dialog; answers the file dialog with
  // `path` and closes any message box, keeping its text in `*message`.
  static bool saveThroughDialog(QPushButton* button, const QString& path, QString* message) {
    bool sawFileDialog = false;
    QTimer poll;
    poll.setInterval(20);
    QObject::connect(&poll, &QTimer::timeout, [&] {
      QWidget* modal = QApplication::activeModalWidget();
      if (auto* fd = qobject_cast<QFileDialog*>(modal)) {
        sawFileDialog = true;
        // QFileDialog::selectFile() leaves the name field alone while it has the
        // keyboard focus (the dialog is active): take the focus away first.
        if (QWidget* focus = fd->focusWidget()) focus->clearFocus();
        fd->selectFile(path);
        if (fd->selectedFiles().value(0) != path) return;  // not taken yet: the next poll
        static_cast<QDialog*>(fd)->accept();  // QFileDialog::accept(), public through QDialog
      } else if (auto* mb = qobject_cast<QMessageBox*>(modal)) {
        *message = mb->text();
        mb->accept();
      }
    });
    poll.start();
    button->click();  // returns when the dialogs are closed
    poll.stop();
    return sawFileDialog;
  }

 private slots:
  void fromAnUnpluggedBoardToExportedWeights() {
    // The cube on a pseudo-terminal, 10 times real time. At 50x (6 250
    // frames/s) a station under sanitizers on a loaded machine can fall
    // behind, and the device then drops whole packets; once in 18 such runs
    // one of the 18 N came out undetermined (most likely from such gaps). At
    // 10x the station keeps up with the device.
    const QString link = dir_.filePath("cube");
    QProcess sim;
    sim.start(QStringLiteral(RIMU_CLI), {"simulate", "--pty", "--link", link, "--profile",
                                         "static", "--seed", "11", "--speed", "10"});
    QVERIFY(sim.waitForStarted(5000));
    QVERIFY(sim.waitForReadyRead(10000));
    QVERIFY(QString::fromUtf8(sim.readLine()).startsWith("/dev/pts/"));

    QSettings settings(dir_.filePath("workflow.ini"), QSettings::IniFormat);
    station::MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));

    // 1. Device panel: serial port, the path typed (ptys are not listed), Connect.
    station::DevicePanel* dp = w.devicePanel();
    auto* kind = dp->findChild<QComboBox*>("sourceKind");
    auto* port = dp->findChild<QComboBox*>("port");
    auto* connectBtn = dp->findChild<QPushButton*>("connect");
    QVERIFY(kind && port && connectBtn);
    kind->setCurrentIndex(1);  // "Serial port"
    QVERIFY(port->isVisible());
    port->lineEdit()->clear();
    QTest::keyClicks(port->lineEdit(), link);
    QCOMPARE(connectBtn->text(), QString("Connect"));
    QTest::mouseClick(connectBtn, Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(w.statusText(), "connected to serial " + link, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > 500, 20000);
    QTRY_COMPARE(connectBtn->text(), QString("Disconnect"));

    // 2. Live data shown: every board's channels drawn, the health panel counting.
    QTRY_VERIFY_WITH_TIMEOUT(w.liveView()->visibleSeries() > 60, 5000);
    const uint64_t painted = w.liveView()->plotFor("gyr")->paintCount();
    QTRY_VERIFY_WITH_TIMEOUT(w.liveView()->plotFor("gyr")->paintCount() > painted + 3, 5000);
    station::HealthPanel* hp = w.healthPanel();
    QTRY_VERIFY_WITH_TIMEOUT(hp->cell(5, 1).toLongLong() > 100, 5000);  // b6 samples
    QCOMPARE(hp->cell(0, 2), QString("0"));                             // b1 errors
    QCOMPARE(w.session().health().stats.crc_errors, uint64_t(0));

    // 3. An Allan session through the characterization view's own controls
    // (Ctrl+2 opens the view, as a user would).
    QTest::keyClick(&w, Qt::Key_2, Qt::ControlModifier);
    widgets::CharacterizationView* cv = w.characterizationView();
    QCOMPARE(w.tabs()->currentWidget(), cv);
    auto* hours = cv->findChild<QDoubleSpinBox*>("hours");
    auto* skip = cv->findChild<QCheckBox*>("skipWarmup");
    auto* start = cv->findChild<QPushButton*>("start");
    auto* computeBtn = cv->findChild<QPushButton*>("computeWeights");
    QVERIFY(hours && skip && start && computeBtn);
    QVERIFY(!computeBtn->isEnabled());  // nothing to compute from yet
    hours->setFocus();
    hours->selectAll();
    QTest::keyClicks(hours, "0.05");  // 180 s of device time
    QTest::keyClick(hours, Qt::Key_Enter);
    QCOMPARE(hours->value(), 0.05);
    QTest::mouseClick(skip, Qt::LeftButton);
    QVERIFY(skip->isChecked());
    QTest::mouseClick(start, Qt::LeftButton);
    QVERIFY(w.characterization().running());
    QVERIFY2(w.statusText().startsWith("Characterization started"), qPrintable(w.statusText()));
    QTRY_VERIFY_WITH_TIMEOUT(!start->isEnabled(), 2000);  // the view shows it running
    // 180 s of device time at 10x; under sanitizers on a loaded machine the
    // station falls behind the device and the session ends when the data
    // it has taken cover 180 s: a safety net, not a timing.
    QTRY_VERIFY_WITH_TIMEOUT(cv->progressText().startsWith("Done"), 240000);
    QVERIFY(start->isEnabled());
    // The curves (six boards of gyr x, plus the marker lines) and the table.
    QTRY_VERIFY_WITH_TIMEOUT(cv->allanPlot()->curveCount() >= 6, 5000);
    QTableWidget* params = cv->parameterTable();
    QCOMPARE(params->rowCount(), 18);  // 6 boards x 3 gyro axes
    int determinedN = 0;
    for (int r = 0; r < params->rowCount(); ++r) {
      bool ok = false;
      const double n = params->item(r, 1)->text().toDouble(&ok);  // N [deg/sqrt(h)]
      if (ok && n > 0 && std::isfinite(n)) ++determinedN;
    }
    QCOMPARE(determinedN, 18);
    QVERIFY(cv->markerTable()->item(1, 3)->text().toDouble() > 0);  // N read-out

    // 4. "Compute weights →": the weights view opens with a valid table.
    QVERIFY(computeBtn->isEnabled());
    QTest::mouseClick(computeBtn, Qt::LeftButton);
    widgets::WeightsView* wv = w.weightsView();
    QTRY_COMPARE_WITH_TIMEOUT(w.tabs()->currentWidget(), static_cast<QWidget*>(wv), 30000);
    QVERIFY(wv->hasTable());
    QString why;
    QVERIFY2(wv->valid(&why), qPrintable(why));
    QTableWidget* grid = wv->weightTable();
    QCOMPARE(grid->rowCount(), 7);  // six boards and the sums
    QCOMPARE(int(wv->table().boards()), 6);
    QVERIFY(w.statusText().startsWith("Weights computed from 6 boards"));

    // 5. "Save / export…" in each format, through the view's own dialog.
    auto* format = wv->findChild<QComboBox*>("format");
    auto* save = wv->findChild<QPushButton*>("save");
    QVERIFY(format && save);
    QMap<QString, QString> written;  // format name -> path
    QString kalibrRefusal;
    for (int i = 0; i < format->count(); ++i) {
      format->setCurrentIndex(i);
      const QString name = format->currentText();
      const QString path = dir_.filePath("weights-" + name);
      QString message;
      QVERIFY2(saveThroughDialog(save, path, &message), qPrintable(name));
      if (QFile::exists(path)) {
        QVERIFY2(message.isEmpty(), qPrintable(message));
        written[name] = path;
      } else {
        // Only Kalibr may be refused (it needs K, which 180 s may not give),
        // and then with a reason the user sees.
        QCOMPARE(name, QString("kalibr"));
        QVERIFY2(message.startsWith("Cannot save " + path + ": "), qPrintable(message));
        kalibrRefusal = message;
      }
    }
    QVERIFY(written.contains("json") && written.contains("c-header") && written.contains("blob"));

    // 6. The files, read back with core's readers.
    auto json = fusion::parseWeightsJson(str(readAll(written["json"])));
    QVERIFY2(json, json ? "" : json.error().message.c_str());
    QCOMPARE(int(json->boards()), 6);
    for (int b = 0; b < 6; ++b)
      for (int c = 0; c < 6; ++c) {  // gyr x y z, acc x y z, as the grid's columns
        const double shown = grid->item(b, c)->data(Qt::EditRole).toDouble();
        const double inFile = json->weights[size_t(c / 3)][size_t(b)][size_t(c % 3)];
        QVERIFY2(std::abs(shown - inFile) <= 1e-12 * std::max(1.0, std::abs(shown)),
                 qPrintable(QString("b%1 col %2: %3 vs %4").arg(b + 1).arg(c).arg(shown).arg(inFile)));
      }
    QCOMPARE(json->board_ids, wv->table().board_ids);

    const QByteArray blobBytes = readAll(written["blob"]);
    QCOMPARE(size_t(blobBytes.size()), fusion::blobSize(6));
    auto blob = fusion::parseBlob(reinterpret_cast<const uint8_t*>(blobBytes.constData()),
                                  size_t(blobBytes.size()));  // checks the CRC
    QVERIFY2(blob, blob ? "" : blob.error().message.c_str());
    for (int s = 0; s < 2; ++s)
      for (int b = 0; b < 6; ++b)
        for (int a = 0; a < 3; ++a)
          QVERIFY(std::abs(blob->weights[size_t(s)][size_t(b)][size_t(a)] -
                           json->weights[size_t(s)][size_t(b)][size_t(a)]) < 1e-6);  // float32
    uint32_t crc = 0;
    for (int k = 0; k < 4; ++k)
      crc |= uint32_t(uint8_t(blobBytes[blobBytes.size() - 4 + k])) << (8 * k);
    const auto expectCrc = fusion::blobCrc(wv->table());
    QVERIFY(expectCrc);
    QCOMPARE(crc, *expectCrc);
    // A damaged blob is refused: the CRC is really checked.
    QByteArray damaged = blobBytes;
    damaged[20] = char(damaged[20] ^ 0x01);
    QVERIFY(!fusion::parseBlob(reinterpret_cast<const uint8_t*>(damaged.constData()),
                               size_t(damaged.size())));

    const std::string header = str(readAll(written["c-header"]));
    auto fromHeader = fusion::parseCHeader(header);
    QVERIFY2(fromHeader, fromHeader ? "" : fromHeader.error().message.c_str());
    const std::string crcLine =
        QString::asprintf("#define RIMU_WEIGHTS_CRC32 0x%08Xu\n", *expectCrc).toStdString();
    QVERIFY2(header.find(crcLine) != std::string::npos, crcLine.c_str());  // = the blob's CRC
    if (written.contains("kalibr")) {
      auto k = fusion::parseKalibrYaml(str(readAll(written["kalibr"])));
      QVERIFY2(k, k ? "" : k.error().message.c_str());
      QVERIFY(k->gyroscope_noise_density > 0);
    } else {
      qInfo("kalibr refused, as it should be without K: %s", qPrintable(kalibrRefusal));
    }

    // Disconnect through the panel; the simulator goes away cleanly.
    QTest::mouseClick(connectBtn, Qt::LeftButton);
    QTRY_COMPARE(w.session().health().state, session::HealthSnapshot::Idle);
    sim.terminate();
    QVERIFY(sim.waitForFinished(30000));
  }
};

QTEST_MAIN(TestStationWorkflow)
#include "TestStationWorkflow.moc"
