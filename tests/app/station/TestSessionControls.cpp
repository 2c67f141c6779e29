// SPDX-License-Identifier: GPL-3.0-or-later
// The main window's session features as a user drives them (offscreen):
// Record (Ctrl+R) writes a session directory and shows time and size in the
// status bar; a note typed in the annotation line (Ctrl+M) is listed,
// drawn as a marker on the live plots and stored in the manifest; an
// occupied directory and a bad calibration are one visible error each; the
// live view offers the fused channels; the health panel's isolation column
// shows the fault detector's events; the device panel has replay controls.
#include <QComboBox>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>

#include "live/LiveView.h"
#include "record/Manifest.h"
#include "session/Session.h"
#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/MainWindow.h"
#include "station/SessionControls.h"

using namespace rimu;
using station::MainWindow;

namespace {
link::SourceSpec demo() {
  link::SourceSpec s;
  s.kind = link::SourceSpec::Demo;
  s.profile = "static";
  s.speed = 10;
  s.faults = {"b2:dropout@2+1"};
  return s;
}
}  // namespace

class TestSessionControls : public QObject {
  Q_OBJECT
  QTemporaryDir dir_;

 private slots:
  void recordAndMarkAFlight() {
    QSettings settings(dir_.filePath("a.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    station::SessionControls* c = w.sessionControls();
    QVERIFY(c);
    QCOMPARE(c->recordAction()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_R));
    QCOMPARE(c->markAction()->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_M));
    w.connectTo(demo());
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 1, 30000);

    const QString dir = dir_.filePath("flight");
    c->startRecording(dir);
    QTRY_VERIFY(c->recordAction()->isChecked());
    QVERIFY(w.statusText().startsWith("Recording to"));
    QTRY_VERIFY_WITH_TIMEOUT(c->recordingLabel()->text().contains("REC"), 5000);

    // The flight tester types a note and presses Enter.
    QTest::keyClicks(c->noteEdit(), "engine start");
    QTest::keyClick(c->noteEdit(), Qt::Key_Return);
    QVERIFY(c->noteEdit()->text().isEmpty());
    QTRY_COMPARE(c->annotationList()->count(), 1);
    QVERIFY(c->annotationList()->item(0)->text().contains("engine start"));
    // ... and it is a marker on the live plots, at its device time.
    const auto& markers = w.liveView()->plotFor("acc")->markers();
    QCOMPARE(int(markers.size()), 1);
    QCOMPARE(markers[0].label, QString("engine start"));
    QVERIFY(markers[0].x > 1);

    // Fused channels are offered and drawn; the isolation column shows b2's dropout.
    bool fusedChannel = false;
    for (const auto& ch : w.session().store().channels()) fusedChannel |= ch.name == "fused.acc.z";
    QVERIFY(fusedChannel);
    widgets::LiveView* live = w.liveView();
    live->selectAll();
    live->tick();
    const int all = live->visibleSeries();
    live->setEnabled("source", "fused", false);
    live->tick();
    QCOMPARE(live->visibleSeries(), all - 9);  // gyr, acc, mag x/y/z
    live->setEnabled("source", "fused", true);
    QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 3.5, 30000);
    QTRY_VERIFY_WITH_TIMEOUT(w.healthPanel()->cell(1, 5).contains("events"), 5000);
    QCOMPARE(w.healthPanel()->cell(0, 5), QString("-"));

    // Stop (the action, as Ctrl+R does): the manifest has the note.
    c->recordAction()->trigger();
    QTRY_VERIFY(!c->recordAction()->isChecked());
    QVERIFY(w.statusText().startsWith("Recording finished"));
    QFile f(dir + "/manifest.json");
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto m = record::parseManifest(f.readAll().toStdString(), "manifest.json");
    QVERIFY(bool(m));
    QVERIFY(m->complete);
    QVERIFY(m->frames > 100);
    bool found = false;
    for (const auto& e : m->events)
      found |= e.kind == "annotation" && e.text == "engine start" && e.device_t_s &&
               std::abs(*e.device_t_s - markers[0].x) < 1e-9;
    QVERIFY(found);

    // The same directory again: one visible error, the recording is intact.
    const qint64 size = QFileInfo(dir + "/stream.rimu").size();
    c->startRecording(dir);
    QTRY_VERIFY(w.statusText().contains("already holds a recording"));
    QVERIFY(!c->recordAction()->isChecked());
    QCOMPARE(QFileInfo(dir + "/stream.rimu").size(), size);
  }

  void closingTheWindowWhileRecordingFinishesTheManifest() {
    QSettings settings(dir_.filePath("b.ini"), QSettings::IniFormat);
    const QString dir = dir_.filePath("closed");
    {
      MainWindow w(settings);
      w.show();
      w.connectTo(demo());
      QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 1, 30000);
      w.sessionControls()->startRecording(dir);
      QTRY_VERIFY(w.sessionControls()->recording());
      QTest::qWait(300);
      w.close();
    }
    QFile f(dir + "/manifest.json");
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto m = record::parseManifest(f.readAll().toStdString(), "manifest.json");
    QVERIFY(bool(m));
    QVERIFY(m->complete);
    QVERIFY(m->stop_s.has_value());
    QCOMPARE(m->stop_reason, std::string("station closed"));
    QCOMPARE(m->bytes, uint64_t(QFileInfo(dir + "/stream.rimu").size()));
  }

  void aBadCalibrationIsOneVisibleError() {
    QSettings settings(dir_.filePath("c.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    const QString bad = dir_.filePath("bad.json");
    QFile f(bad);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("{\"version\": 1, \"boards\": [{\"id\": \"b1\", \"acc\": {\"bias_mg\": \"x\"}}]}");
    f.close();
    QString why;
    QVERIFY(!w.sessionControls()->loadCalibration(bad, &why));
    QVERIFY(w.statusText().startsWith("Cannot load the calibration: " + bad));
    QVERIFY(!why.isEmpty());
    QVERIFY(!w.sessionControls()->loadCalibration(dir_.filePath("missing.json")));
    QVERIFY(w.statusText().contains("cannot open"));
  }

  void theDevicePanelHasReplayControls() {
    station::DevicePanel p;
    QVERIFY(p.findChild<QPushButton*>("replayPlayPause"));
    QVERIFY(p.findChild<QSlider*>("replaySeek"));
    auto* speed = p.findChild<QComboBox*>("replaySpeed");
    QVERIFY(speed);
    QCOMPARE(speed->count(), int(station::DevicePanel::replaySpeeds().size()));
    QCOMPARE(speed->itemData(0).toDouble(), 0.25);
    QCOMPARE(speed->itemData(speed->count() - 2).toDouble(), 100.0);
    QCOMPARE(speed->itemData(speed->count() - 1).toDouble(), 0.0);  // as fast as possible
    session::HealthSnapshot h;
    h.state = session::HealthSnapshot::Streaming;
    h.replay = true;
    h.replay_start_s = 0;
    h.replay_end_s = 100;
    h.device_t_s = 25;
    p.showHealth(h);
    QVERIFY(!p.replayControls()->isHidden());
    QCOMPARE(p.findChild<QSlider*>("replaySeek")->value(), 250);
    QVERIFY(p.findChild<QLabel*>("replayPosition")->text().contains("25.0 s of 100.0 s"));
    QSignalSpy seek(&p, &station::DevicePanel::replaySeekRequested);
    p.findChild<QSlider*>("replaySeek")->setValue(500);
    emit p.findChild<QSlider*>("replaySeek")->sliderReleased();
    QCOMPARE(seek.count(), 1);
    QCOMPARE(seek.at(0).at(0).toDouble(), 50.0);
    h.replay = false;
    p.showHealth(h);
    QVERIFY(p.replayControls()->isHidden());
  }
};

QTEST_MAIN(TestSessionControls)
#include "TestSessionControls.moc"
