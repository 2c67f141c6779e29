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

#include "calib/Calibration.h"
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
    QTRY_VERIFY_WITH_TIMEOUT(w.healthPanel()->isolationText().contains("b2: "), 5000);
    QVERIFY2(w.healthPanel()->isolationText().contains("events"),
             qPrintable(w.healthPanel()->isolationText()));
    QVERIFY(!w.healthPanel()->isolationText().contains("b1: "));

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

  // A note edited and one deleted after Enter, while recording: the dock and
  // the markers follow; the manifest keeps what was typed plus the
  // corrections, and a replay of the directory shows the notes as they stand
  // (read-only: the buttons are off for them).
  void editAndDeleteNotesAfterEnter() {
    QSettings settings(dir_.filePath("e.ini"), QSettings::IniFormat);
    QString dir = dir_.filePath("edited");
    {
      MainWindow w(settings);
      w.show();
      station::SessionControls* c = w.sessionControls();
      w.connectTo(demo());
      QTRY_VERIFY_WITH_TIMEOUT(w.session().health().device_t_s > 1, 30000);
      c->startRecording(dir);
      QTRY_VERIFY(c->recordAction()->isChecked());
      for (const char* note : {"gear dwon", "spurious", "flaps 10"}) {
        QTest::keyClicks(c->noteEdit(), note);
        QTest::keyClick(c->noteEdit(), Qt::Key_Return);
      }
      QListWidget* list = c->annotationList();
      QTRY_COMPARE(list->count(), 3);
      auto* edit = w.findChild<QPushButton*>("editAnnotation");
      auto* del = w.findChild<QPushButton*>("deleteAnnotation");
      QVERIFY(edit && del);
      list->setCurrentRow(1);
      QVERIFY(edit->isEnabled() && del->isEnabled());
      del->click();  // what a user clicks: "spurious" goes
      QTRY_COMPARE(list->count(), 2);
      QVERIFY2(w.statusText().contains("deletion record"), qPrintable(w.statusText()));
      QVERIFY(c->editAnnotation(0, "gear down"));
      QTRY_VERIFY(list->item(0)->text().contains("gear down (edited)"));
      QVERIFY(list->item(1)->text().contains("flaps 10"));
      const auto& markers = w.liveView()->plotFor("acc")->markers();
      QCOMPARE(int(markers.size()), 2);
      QCOMPARE(markers[0].label, QString("gear down"));
      QCOMPARE(markers[1].label, QString("flaps 10"));
      c->stopRecording();
      QTRY_VERIFY(!c->recordAction()->isChecked());
      // After the recording: still editable, on screen only, and it says so.
      QVERIFY(c->editAnnotation(1, "flaps 15"));
      QVERIFY2(w.statusText().contains("on screen"), qPrintable(w.statusText()));
    }
    QFile f(dir + "/manifest.json");
    QVERIFY(f.open(QIODevice::ReadOnly));
    auto m = record::parseManifest(f.readAll().toStdString(), "manifest.json");
    QVERIFY2(m, m ? "" : m.error().message.c_str());
    QStringList typed;
    int corrections = 0;
    for (const auto& e : m->events) {
      if (e.kind == record::kAnnotation) typed << QString::fromStdString(e.text);
      corrections += e.kind == record::kAnnotationEdit || e.kind == record::kAnnotationDelete;
    }
    QCOMPARE(typed, QStringList({"gear dwon", "spurious", "flaps 10"}));  // nothing lost
    QCOMPARE(corrections, 2);
    const auto notes = record::currentNotes(*m);
    QCOMPARE(notes.size(), size_t(2));
    QCOMPARE(notes[0].note.text, std::string("gear down"));
    QCOMPARE(notes[1].note.text, std::string("flaps 10"));  // the later edit was not recorded

    // Replayed: the notes as they stand, marked, and not editable.
    MainWindow w(settings);
    w.show();
    link::SourceSpec rs;
    rs.kind = link::SourceSpec::Replay;
    rs.path = dir;
    rs.speed = 1;
    w.connectTo(rs);
    station::SessionControls* c = w.sessionControls();
    QTRY_COMPARE_WITH_TIMEOUT(c->annotationList()->count(), 2, 10000);
    QVERIFY(c->annotationList()->item(0)->text().contains("gear down (edited) (recorded)"));
    c->annotationList()->setCurrentRow(0);
    QVERIFY(!w.findChild<QPushButton*>("editAnnotation")->isEnabled());
    QVERIFY(!w.findChild<QPushButton*>("deleteAnnotation")->isEnabled());
    QVERIFY(!c->deleteAnnotation(0));
    QVERIFY(w.statusText().contains("stay as recorded"));
    QCOMPARE(c->annotationList()->count(), 2);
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
      QTRY_VERIFY_WITH_TIMEOUT(w.session().health().record_bytes > 0, 20000);  // bytes on disk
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

  // A calibration with latencies: the status line says the live data lag, and
  // once the device is there the device panel's row says by how much.
  void aCalibrationWithLatenciesSaysTheLiveDataLag() {
    QSettings settings(dir_.filePath("l.ini"), QSettings::IniFormat);
    MainWindow w(settings);
    w.show();
    calib::Calibration cal;
    cal.board("b1").latency_ms = 12;
    cal.board("b3").latency_ms = 4;
    const QString path = dir_.filePath("lat.json");
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(QByteArray::fromStdString(calib::toJson(cal)));
    f.close();
    QVERIFY(w.sessionControls()->loadCalibration(path));
    QVERIFY2(w.statusText().contains("lag the device by up to 12.0 ms"),
             qPrintable(w.statusText()));
    w.connectTo(demo());
    auto* row = w.devicePanel()->findChild<QLabel*>("calibration");
    QTRY_VERIFY_WITH_TIMEOUT(row->text().contains("12.0 ms behind"), 30000);
    QVERIFY2(row->text().startsWith("lat.json, 2 boards"), qPrintable(row->text()));
    QVERIFY(row->toolTip().contains("largest latency"));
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

    // The end of the file: the controls stay, seek and "Play again" work.
    h.state = session::HealthSnapshot::Finished;
    h.device_t_s = 100;
    p.showHealth(h);
    QVERIFY(!p.replayControls()->isHidden());
    auto* play = p.findChild<QPushButton*>("replayPlayPause");
    QCOMPARE(play->text(), QString("Play again"));
    QVERIFY(p.findChild<QLabel*>("replayPosition")->text().contains("end of file"));
    QSignalSpy played(&p, &station::DevicePanel::replayPlayRequested);
    QSignalSpy paused(&p, &station::DevicePanel::replayPauseRequested);
    play->click();
    QCOMPARE(played.count(), 1);
    QCOMPARE(paused.count(), 0);
    p.findChild<QSlider*>("replaySeek")->setValue(100);
    emit p.findChild<QSlider*>("replaySeek")->sliderReleased();
    QCOMPARE(seek.count(), 2);
    QCOMPARE(seek.at(1).at(0).toDouble(), 10.0);

    // A calibration with latencies: the row says the live data lag, and by how much.
    h.calibration = QStringLiteral("cube7.json");
    h.calibrated_boards = 6;
    h.calibration_delay_s = 0.0125;
    p.showHealth(h);
    auto* cal = p.findChild<QLabel*>("calibration");
    QVERIFY2(cal->text().contains("12.5 ms behind"), qPrintable(cal->text()));
    QVERIFY(cal->toolTip().contains("12.5 ms"));
    h.calibration_delay_s = 0;
    p.showHealth(h);
    QCOMPARE(cal->text(), QString("cube7.json, 6 boards"));

    h.replay = false;
    p.showHealth(h);
    QVERIFY(p.replayControls()->isHidden());
  }
};

QTEST_MAIN(TestSessionControls)
#include "TestSessionControls.moc"
