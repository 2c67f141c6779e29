// SPDX-License-Identifier: GPL-3.0-or-later
// A characterization session in the station on the demo device at high
// speed: the runner gets the pipeline's frames, its worker computes curves
// and parameters, the view shows them with progress, stop ends it, and the
// Allan JSON it hands on is what the weights are computed from.
#include <QProgressDialog>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>

#include "allan/CharacterizationView.h"
#include "fusion/WeightTable.h"
#include "plot/CurvePlot.h"
#include "session/Session.h"
#include "station/CharacterizationRunner.h"
#include "station/MainWindow.h"
#include "weights/WeightsView.h"

using namespace rimu;
using station::MainWindow;

class TestCharacterizationRunner : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void runsOnTheDemoDeviceAndFeedsTheView() {
    QSettings settings(dir_.filePath("c.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    link::SourceSpec spec;
    spec.kind = link::SourceSpec::Demo;
    spec.speed = 100;
    spec.profile = QStringLiteral("static");
    w.connectTo(spec);
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().stats.frames > 100, 30000);
    QVERIFY(!w.characterization().running());
    QVERIFY(!w.characterization().allanJson());  // nothing yet: refused with a reason
    QVERIFY(w.characterization().allanJson().error().message.find("no Allan curves") == 0);

    widgets::CharacterizationView* v = w.characterizationView();
    w.tabs()->setCurrentWidget(v);
    v->findChild<QWidget*>("skipWarmup")->setProperty("checked", true);
    v->findChild<QPushButton*>("start")->click();
    QVERIFY(w.characterization().running());
    QTRY_VERIFY_WITH_TIMEOUT(w.characterization().snapshot().curves.size() == 36 &&
                                 w.characterization().snapshot().curves[0].points.size() >= 5,
                             60000);
    // The view pulls it on its tick: 6 boards of gyr x plus the marker lines.
    QTRY_VERIFY_WITH_TIMEOUT(v->allanPlot()->curveCount() >= 6, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(v->progressText().startsWith("Measuring"), 5000);
    // The speed (device s per wall s, for the ETA) is measured over >= 0.5 s of wall time.
    QTRY_VERIFY_WITH_TIMEOUT(w.characterization().snapshot().speed > 5, 10000);
    // The curves' first points need well under a second of data; 10 s of it
    // may take longer on a loaded machine: wait for it, do not assume it.
    QTRY_VERIFY_WITH_TIMEOUT(w.characterization().snapshot().measured_s > 10, 60000);
    const widgets::CharacterizationSnapshot s = w.characterization().snapshot();
    QCOMPARE(s.channels.front(), std::string("b1.gyr.x"));
    QVERIFY(s.speed > 5);  // device seconds per wall second, for the ETA
    QVERIFY(s.measured_s > 10);
    QCOMPARE(int(s.temp_degC.size()), 6);
    QVERIFY(!s.temp_t_s.empty());

    // "Compute weights": the parameters on the runner's worker, then the table.
    QSignalSpy ready(&w.characterization(), &station::CharacterizationRunner::allanJsonReady);
    v->findChild<QPushButton*>("computeWeights")->click();
    QVERIFY(ready.wait(60000));
    QVERIFY2(ready.at(0).at(0).toBool(), qPrintable(ready.at(0).at(1).toString()));
    auto noise = fusion::parseAllanJson(ready.at(0).at(1).toString().toStdString(), "session");
    QVERIFY2(noise, noise ? "" : noise.error().message.c_str());
    QCOMPARE(int(noise->boards.size()), 6);
    widgets::WeightsView* wv = w.weightsView();
    QTRY_VERIFY(wv->hasTable());
    QCOMPARE(w.tabs()->currentWidget(), wv);
    QCOMPARE(int(wv->table().boards()), 6);
    QVERIFY(wv->valid());
    // The demo device holds no table yet: "Compare with device" says so.
    wv->findChild<QPushButton*>("compareDevice")->click();
    QTRY_VERIFY_WITH_TIMEOUT(wv->compareText().contains("holds no weight table"), 10000);
    // Upload to the demo device: CRC in the ACK, read back, compared.
    wv->findChild<QPushButton*>("upload")->click();
    QTRY_VERIFY_WITH_TIMEOUT(wv->uploadText().startsWith("Uploaded and verified"), 10000);
    QVERIFY2(wv->uploadText().contains("CRC verified"), qPrintable(wv->uploadText()));
    // Now the device's table is this one, cell for cell.
    wv->findChild<QPushButton*>("compareDevice")->click();
    QTRY_VERIFY_WITH_TIMEOUT(wv->compareText().contains("the device's table"), 10000);
    QVERIFY(wv->maxDifference() < 1e-6);  // the blob holds float32 weights

    // "Compute weights" again, cancelled from its progress dialog: whatever the
    // worker still sends is dropped, the table stays as it was, the weights
    // view and the status bar say it was cancelled.
    const fusion::WeightTable before = wv->table();
    w.tabs()->setCurrentWidget(v);
    QSignalSpy cancelled(&w.characterization(),
                         &station::CharacterizationRunner::allanJsonCancelled);
    ready.clear();
    v->findChild<QPushButton*>("computeWeights")->click();
    QVERIFY(w.computingWeights());
    auto* dialog = w.findChild<QProgressDialog*>("weightsProgress");
    QVERIFY(dialog);
    QVERIFY(dialog->isVisible());
    QPushButton* cancel = dialog->findChild<QPushButton*>();
    QVERIFY(cancel);
    QCOMPARE(cancel->text(), QStringLiteral("Cancel"));
    cancel->click();
    QVERIFY(!w.computingWeights());
    QVERIFY2(wv->noteText().contains("cancelled"), qPrintable(wv->noteText()));
    QVERIFY2(w.statusText().contains("cancelled"), qPrintable(w.statusText()));
    // The worker answers once (cancelled, or a result that came too late).
    QTRY_COMPARE_WITH_TIMEOUT(cancelled.count() + ready.count(), 1, 60000);
    // The spies count in the worker's thread; the window's queued slot was
    // posted before them: deliver it, then look.
    QCoreApplication::sendPostedEvents();
    QCOMPARE(w.tabs()->currentWidget(), v);  // not switched to the weights view
    QVERIFY(wv->table().weights == before.weights);
    QVERIFY(wv->noteText().contains("cancelled"));
    QTRY_VERIFY(!w.findChild<QProgressDialog*>("weightsProgress"));  // closed and deleted

    v->findChild<QPushButton*>("stop")->click();
    QVERIFY(!w.characterization().running());
    QTRY_VERIFY(v->progressText().contains("stopped by the user"));
  }
};

QTEST_MAIN(TestCharacterizationRunner)
#include "TestCharacterizationRunner.moc"
