// SPDX-License-Identifier: GPL-3.0-or-later
// The health panel on synthetic snapshots and on the host clock the test
// sets: rates on device time while data flow; when they stop (the link
// dropped: the device clock stands still) every board goes to 0 Hz and "no
// data", and a line says since when; a paused replay is "paused", not
// stale. The isolation column fits the dock with the whole story under the
// table, in English and in Italian (issue 17 items 2 and 12).
#include <QComboBox>
#include <QDateTime>
#include <QDoubleSpinBox>
#include <QHeaderView>
#include <QLabel>
#include <QScrollBar>
#include <QTableWidget>
#include <QTest>
#include <QTranslator>

#include "station/DevicePanel.h"
#include "station/HealthPanel.h"
#include "station/Translations.h"

using namespace rimu;
using station::HealthPanel;

namespace {
constexpr double kHost0 = 1.8e9;  // some host Unix time [s]

// n frames at 125 Hz up to device time t_s, all six boards answering, the
// last chunk received at host time host_s.
session::HealthSnapshot streaming(double t_s, double host_s) {
  session::HealthSnapshot h;
  h.state = session::HealthSnapshot::Streaming;
  h.source = "serial /tmp/cube";
  h.n_boards = 6;
  h.device_t_s = t_s;
  h.last_frame_host_s = host_s;
  for (int b = 0; b < 6; ++b) {
    h.boards[size_t(b)].samples = uint64_t(t_s * 125);
    h.boards[size_t(b)].temp_degC = 38.5;
    h.boards[size_t(b)].last_sample_host_s = host_s;
  }
  return h;
}
}  // namespace

class TestHealthPanel : public QObject {
  Q_OBJECT
 private slots:
  void ratesDecayToZeroWhenTheDataStop() {
    HealthPanel p;
    // 4 s of streaming, the panel at 4 Hz on both clocks.
    for (int i = 0; i <= 16; ++i) p.showHealth(streaming(10 + i * 0.25, kHost0 + i * 0.25), kHost0 + i * 0.25);
    for (int b = 0; b < 6; ++b) {
      QCOMPARE(p.cell(b, 0), QString("125.0"));
      QCOMPARE(p.cell(b, 4), QString("ok"));
    }
    QCOMPARE(p.silenceText(), QString());
    // The link drops at host kHost0 + 4: the snapshot stays as it was
    // (the pipeline gets nothing), the state says connecting.
    session::HealthSnapshot last = streaming(14, kHost0 + 4);
    last.state = session::HealthSnapshot::Connecting;
    p.showHealth(last, kHost0 + 5);  // 1 s: a slow chunk, nothing said yet
    QCOMPARE(p.cell(0, 0), QString("125.0"));
    p.showHealth(last, kHost0 + 17);  // 13 s later
    const QString since = QDateTime::fromMSecsSinceEpoch(qint64((kHost0 + 4) * 1000))
                              .toString(QStringLiteral("HH:mm:ss"));
    for (int b = 0; b < 6; ++b) {
      QCOMPARE(p.cell(b, 0), QString("0.0"));
      QCOMPARE(p.cell(b, 4), QString("no data"));
      QVERIFY(p.table()->item(b, 4)->toolTip().contains(since));
    }
    QCOMPARE(p.silenceText(), QString("No data since %1 (13 s): connecting").arg(since));
    // The device is back (a restart: its clock from 0): rates again.
    for (int i = 0; i <= 8; ++i)
      p.showHealth(streaming(0.5 + i * 0.25, kHost0 + 20 + i * 0.25), kHost0 + 20 + i * 0.25);
    QCOMPARE(p.cell(0, 0), QString("125.0"));
    QCOMPARE(p.cell(0, 4), QString("ok"));
    QCOMPARE(p.silenceText(), QString());
  }

  void oneQuietBoardAmongOthers() {
    HealthPanel p;
    for (int i = 0; i <= 16; ++i) {
      session::HealthSnapshot h = streaming(i * 0.25, kHost0 + i * 0.25);
      h.boards[2].samples = std::min<uint64_t>(h.boards[2].samples, 125);  // b3 quiet after 1 s
      h.boards[2].last_sample_host_s = kHost0 + std::min(1.0, i * 0.25);
      p.showHealth(h, kHost0 + i * 0.25);
    }
    QCOMPARE(p.cell(2, 4), QString("no data"));
    QCOMPARE(p.cell(2, 0), QString("0.0"));
    QCOMPARE(p.cell(1, 4), QString("ok"));
    QCOMPARE(p.silenceText(), QString());  // the stream itself flows
  }

  void aPausedReplayIsNotStale() {
    HealthPanel p;
    session::HealthSnapshot h = streaming(30, kHost0);
    h.replay = true;
    h.replay_paused = true;
    p.showHealth(h, kHost0 + 60);
    QCOMPARE(p.cell(0, 4), QString("paused"));
    QCOMPARE(p.silenceText(), QString());
  }

  // The isolation column used to hold "1 axes out: acc.x inconsistent (5
  // events)" and hid behind a horizontal scroll bar in the 360 px dock.
  void isolationFitsTheDockInBothLanguages() {
    for (const bool italian : {false, true}) {
      QTranslator* t = italian ? station::installTranslators(*QCoreApplication::instance(),
                                                             QLocale(QLocale::Italian),
                                                             RIMU_QM_DIR)
                               : nullptr;
      QVERIFY(!italian || t);
      HealthPanel p;
      p.resize(360, 470);  // MainWindow's dock size
      p.show();
      QVERIFY(QTest::qWaitForWindowExposed(&p));
      session::HealthSnapshot h = streaming(100, kHost0);
      h.boards[1].isolated_axes = 1;
      h.boards[1].isolations = 5;
      h.boards[1].last_isolation = "acc.x inconsistent";
      h.boards[3].isolations = 2;
      h.boards[3].last_isolation = "gyr.z spike";
      h.boards[5].error_now = true;
      h.boards[5].errors = 1234567;
      QTableWidget* table = p.table();
      // Every column visible without scrolling, whatever the board's state.
      const auto fits = [&](const char* what) {
        QCoreApplication::processEvents();
        int need = table->verticalHeader()->width() + 2 * table->frameWidth();
        for (int c = 0; c < table->columnCount(); ++c) need += table->columnWidth(c);
        QVERIFY2(need <= table->width() && table->horizontalScrollBar()->maximum() == 0,
                 qPrintable(QString("%1, %2: the columns need %3 px, the table has %4")
                                .arg(italian ? "it" : "en", what)
                                .arg(need)
                                .arg(table->width())));
      };
      p.showHealth(h, kHost0);
      fits("streaming");
      QCOMPARE(p.cell(1, 4), italian ? QString("1 asse escluso") : QString("1 axis out"));
      QCOMPARE(p.cell(5, 4), italian ? QString("ERRORE") : QString("ERROR"));
      QVERIFY2(italian || p.isolationText().contains("b2: 1 axis out: acc.x inconsistent (5 events)"),
               qPrintable(p.isolationText()));
      QVERIFY2(italian || p.isolationText().contains("b4: in (2 events, last gyr.z spike)"),
               qPrintable(p.isolationText()));
      QVERIFY(!p.isolationText().isEmpty());
      auto* label = p.findChild<QLabel*>("isolation");
      QVERIFY(label->isVisible() && label->geometry().right() <= p.width());
      p.showHealth(h, kHost0 + 30);  // no data for 30 s
      fits("no data");
      QCOMPARE(p.cell(0, 4), italian ? QString("nessun dato") : QString("no data"));
      QVERIFY(!p.silenceText().isEmpty());
      QVERIFY(p.findChild<QLabel*>("silence")->geometry().right() <= p.width());
      if (t) QCoreApplication::removeTranslator(t);
    }
  }

  // Issue 17 item 12: a replay showed two speed controls that disagreed (the
  // panel's Speed box and the replay controls' speed). While a replay plays
  // only the replay's shows, and a choice there is kept for the next connect.
  void oneSpeedControlDuringAReplay() {
    station::DevicePanel d;
    d.show();
    QVERIFY(QTest::qWaitForWindowExposed(&d));
    auto* speed = d.findChild<QDoubleSpinBox*>("speed");
    auto* replaySpeed = d.findChild<QComboBox*>("replaySpeed");
    QVERIFY(speed && replaySpeed);
    QVERIFY(speed->isVisible() && !replaySpeed->isVisible());
    session::HealthSnapshot h = streaming(10, kHost0);
    h.replay = true;
    h.replay_speed = 1;
    h.replay_start_s = 0;
    h.replay_end_s = 100;
    d.showHealth(h);
    QVERIFY(replaySpeed->isVisible());
    QVERIFY(!speed->isVisible());
    const int i = replaySpeed->findData(10.0);
    QVERIFY(i >= 0);
    replaySpeed->setCurrentIndex(i);
    emit replaySpeed->activated(i);
    QCOMPARE(d.spec().speed, 10.0);
    h.state = session::HealthSnapshot::Idle;  // disconnected
    d.showHealth(h);
    QVERIFY(speed->isVisible());
    QCOMPARE(speed->value(), 10.0);
  }
};

QTEST_MAIN(TestHealthPanel)
#include "TestHealthPanel.moc"
