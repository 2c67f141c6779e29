// SPDX-License-Identifier: GPL-3.0-or-later
// The live view over a fake LiveData: channel picking, display units,
// pause, window, bucket requests at pixel width on an aligned grid, state.
#include <QAction>
#include <QApplication>
#include <QFileInfo>
#include <QImage>
#include <QLabel>
#include <QToolButton>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>
#include <cmath>
#include <numbers>

#include "live/LiveView.h"
#include "plot/PainterPlot.h"

using namespace rimu::widgets;

namespace {
class FakeData : public LiveData {
 public:
  std::vector<ChannelDesc> ch = {{"b1.gyr.x", "b1", "gyr", "x"}, {"b1.gyr.y", "b1", "gyr", "y"},
                                 {"b1.gyr.z", "b1", "gyr", "z"}, {"b1.acc.x", "b1", "acc", "x"},
                                 {"b2.gyr.x", "b2", "gyr", "x"}, {"b1.temp", "b1", "temp", ""}};
  double latest = 100;
  mutable double lastT0 = 0, lastDt = 0;
  mutable int lastN = 0;
  uint64_t layoutGeneration() const override { return 1; }
  std::vector<ChannelDesc> channels() const override { return ch; }
  double latestTime_s() const override { return latest; }
  void envelopes(const std::vector<int>& ids, double t0, double dt, int n,
                 std::vector<Envelope>& out) const override {
    lastT0 = t0;
    lastDt = dt;
    lastN = n;
    out.resize(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) {
      out[i].reset(t0, dt, size_t(n));
      const ChannelDesc& c = ch[size_t(ids[i])];
      // SI: pi rad/s, 1 g, 25 degC.
      const float v = c.sensor == "gyr"   ? float(std::numbers::pi)
                      : c.sensor == "acc" ? 9.80665f
                                          : 25.0f;
      for (int k = 0; k < n; ++k) out[i].lo[size_t(k)] = out[i].hi[size_t(k)] = v;
    }
  }
};
}  // namespace

class TestLiveView : public QObject {
  Q_OBJECT
 private slots:
  void showsSelectedChannelsInDisplayUnits() {
    FakeData d;
    LiveView v;
    v.resize(1000, 700);
    v.show();
    v.setData(&d);
    v.tick();
    QCOMPARE(v.visibleSeries(), 6);
    PlotView* gyr = v.plotFor("gyr");
    QVERIFY(gyr->isVisible());
    QVERIFY(!v.plotFor("mag")->isVisible());  // no magnetometer channels
    const PlotView::Viewport g = gyr->viewport();
    QVERIFY2(g.y0 < 180 && g.y1 > 180 && g.y1 - g.y0 < 1, qPrintable(QString::number(g.y0)));
    const PlotView::Viewport a = v.plotFor("acc")->viewport();
    QVERIFY(a.y0 < 1 && a.y1 > 1 && a.y1 - a.y0 < 0.01);
    // Buckets at the plot's pixel width, on a grid of multiples of dt.
    QCOMPARE(d.lastN, v.plotFor("temp")->bucketsWanted());
    QCOMPARE(d.lastDt, v.window_s() / d.lastN);
    const double k = d.lastT0 / d.lastDt;
    QVERIFY(std::abs(k - std::round(k)) < 1e-6);
    QVERIFY(g.x1 >= 100 && std::abs(g.x1 - g.x0 - 60) < 1e-9);

    v.setEnabled("source", "b2", false);
    v.tick();
    QCOMPARE(v.visibleSeries(), 5);
    v.setEnabled("axis", "x", false);
    v.tick();
    QCOMPARE(v.visibleSeries(), 3);  // b1.gyr.y, b1.gyr.z, b1.temp (no axis)
    v.setEnabled("sensor", "gyr", false);
    v.tick();
    QVERIFY(!gyr->isVisible());
    QCOMPARE(v.visibleSeries(), 1);
    v.selectAll();
    v.tick();
    QCOMPARE(v.visibleSeries(), 6);
  }

  void pauseFreezesTheTimeAxis() {
    FakeData d;
    LiveView v;
    v.resize(800, 600);
    v.show();
    v.setData(&d);
    v.setWindow_s(500);  // snaps to 10 min
    QCOMPARE(v.window_s(), 600.0);
    v.tick();
    v.setPaused(true);
    d.latest = 150;
    v.tick();
    PlotView::Viewport g = v.plotFor("gyr")->viewport();
    QVERIFY2(g.x1 >= 100 && g.x1 < 101.5, qPrintable(QString::number(g.x1)));
    v.setPaused(false);
    v.tick();
    g = v.plotFor("gyr")->viewport();
    QVERIFY(g.x1 >= 150 && g.x1 < 151.5);
    QVERIFY(std::abs(g.x1 - g.x0 - 600) < 1e-9);
  }

  void zoomInTimeHoldsTheRangeForEveryPlotUntilFollowLive() {
    FakeData d;
    LiveView v;
    v.resize(1000, 700);
    v.show();
    v.setData(&d);
    v.tick();
    auto* gyr = static_cast<PainterPlot*>(v.plotFor("gyr"));
    const QRect r = gyr->plotRect();
    const QPointF at(r.left() + r.width() * 0.5, r.center().y());
    QWheelEvent in(at, gyr->mapToGlobal(at), {}, {0, 240}, Qt::NoButton, Qt::NoModifier,
                   Qt::NoScrollPhase, false);
    QApplication::sendEvent(gyr, &in);
    QVERIFY(v.paused());
    QVERIFY(v.holding());
    const PlotView::Viewport g = gyr->viewport();
    QVERIFY2(std::abs((g.x1 - g.x0) - 60 * 0.64) < 1e-6, qPrintable(QString::number(g.x1 - g.x0)));
    // The other plots follow the same time range; new data does not move it.
    d.latest = 130;
    v.tick();
    const PlotView::Viewport a = v.plotFor("acc")->viewport();
    QVERIFY(std::abs(a.x0 - g.x0) < 1e-6 && std::abs(a.x1 - g.x1) < 1e-6);
    QCOMPARE(d.lastDt, (g.x1 - g.x0) / d.lastN);
    QVERIFY(v.autoscale());  // a time zoom keeps autoscale
    // Ctrl+wheel zooms the values: autoscale off.
    QWheelEvent ctrl(at, gyr->mapToGlobal(at), {}, {0, 120}, Qt::NoButton, Qt::ControlModifier,
                     Qt::NoScrollPhase, false);
    QApplication::sendEvent(gyr, &ctrl);
    QVERIFY(!v.autoscale());
    v.followLive();
    QVERIFY(!v.paused() && !v.holding() && v.autoscale());
    QVERIFY(gyr->viewport().x1 >= 130 &&
            std::abs(gyr->viewport().x1 - gyr->viewport().x0 - 60) < 1e-9);
  }

  void keysZoomPanAndToggle() {
    FakeData d;
    LiveView v;
    v.resize(1000, 700);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    v.setData(&d);
    v.tick();
    v.plotFor("gyr")->setFocus();
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_Plus);
    QVERIFY(v.holding());
    PlotView::Viewport g = v.plotFor("gyr")->viewport();
    QVERIFY(std::abs(g.x1 - g.x0 - 30) < 1e-6);
    const double x0 = g.x0;
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_Left);
    g = v.plotFor("gyr")->viewport();
    QVERIFY(std::abs(g.x0 - (x0 - 6)) < 1e-6);
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_A);
    QVERIFY(!v.autoscale());
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_Home);
    QVERIFY(!v.holding() && v.autoscale());
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_BracketRight);
    QCOMPARE(v.window_s(), 300.0);
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_BracketLeft);
    QTest::keyClick(v.plotFor("gyr"), Qt::Key_BracketLeft);
    QCOMPARE(v.window_s(), 30.0);
    // Every action has a shortcut (the menus show them).
    for (QAction* a : v.viewActions()) QVERIFY2(!a->shortcut().isEmpty(), qPrintable(a->text()));
  }

  void oneCursorForAllPlotsWithReadouts() {
    FakeData d;
    LiveView v;
    v.resize(1000, 700);
    v.show();
    v.setData(&d);
    v.tick();
    v.setCursorTime(90);
    QCOMPARE(v.plotFor("acc")->cursorX(), 90.0);
    const auto r = v.plotFor("gyr")->readoutAt(90);
    QCOMPARE(int(r.size()), 4);  // b1.gyr.x/y/z, b2.gyr.x
    QCOMPARE(r[0].name, QString("b1.gyr.x"));
    QVERIFY(std::abs(r[0].lo - 180) < 1e-3);  // display unit: deg/s
    const auto t = v.plotFor("temp")->readoutAt(90);
    QVERIFY(std::abs(t[0].lo - 25) < 1e-6);
  }

  void windowsFromOneSecondToOneHour() {
    const auto& w = LiveView::windowChoices();
    QCOMPARE(w.front(), 1.0);
    QCOMPARE(w.back(), 3600.0);
    FakeData d;
    LiveView v;
    QCOMPARE(v.window_s(), 60.0);  // the default
    v.setWindow_s(1.2);
    QCOMPARE(v.window_s(), 1.0);
  }

  void exportsAPlot() {
    FakeData d;
    LiveView v;
    v.resize(900, 600);
    v.show();
    v.setData(&d);
    v.tick();
    QTemporaryDir dir;
    QString error;
    QVERIFY2(v.exportPlot("gyr", dir.filePath("gyr.svg"), &error), qPrintable(error));
    QVERIFY(QFileInfo(dir.filePath("gyr.svg")).size() > 500);
    QVERIFY(v.exportPlot("acc", dir.filePath("acc.png"), &error));
    QCOMPARE(QImage(dir.filePath("acc.png")).size(), v.plotFor("acc")->size());
    QVERIFY(!v.exportPlot("nope", dir.filePath("x.png"), &error));
    QVERIFY(error.contains("nope"));
  }

  void waitsForData() {
    FakeData d;
    d.latest = std::nan("");
    LiveView v;
    v.resize(800, 600);
    v.show();
    v.setData(&d);
    v.tick();
    QCOMPARE(v.visibleSeries(), 0);
    QCOMPARE(d.lastN, 0);  // nothing asked
  }

  void stateRoundTrips() {
    FakeData d;
    LiveView a;
    a.setData(&d);
    a.tick();
    a.setWindow_s(1800);
    a.setAutoscale(false);
    a.setEnabled("source", "b2", false);
    a.setEnabled("axis", "z", false);
    const QVariantMap state = a.saveState();
    LiveView b;
    b.setData(&d);
    b.tick();
    b.restoreState(state);
    QCOMPARE(b.window_s(), 1800.0);
    QVERIFY(!b.autoscale());
    QVERIFY(!b.isEnabled("source", "b2"));
    QVERIFY(!b.isEnabled("axis", "z"));
    QVERIFY(b.isEnabled("axis", "x"));
    QVERIFY(b.isEnabled("source", "b1"));
  }

  // Narrow (a translation, 150-200 % scale, a small laptop): the controls go
  // below the channel pickers instead of widening the window past the screen.
  // Issue 17 item 12: with every source of the cube the source buttons were
  // squeezed below their text ("used" for fused, "stim", "ahrs" cut). At any
  // width every toggle shows its whole text (the groups wrap instead) and
  // nothing sits beyond the right edge.
  void everyToggleShowsItsWholeText() {
    FakeData d;
    d.ch.clear();
    for (const char* src : {"b1", "b2", "b3", "b4", "b5", "b6", "stim", "ahrs", "fused"})
      for (const char* sensor : {"gyr", "acc", "mag"})
        d.ch.push_back({std::string(src) + "." + sensor + ".x", src, sensor, "x"});
    for (const int width : {1040, 880, 700, 520}) {
      LiveView v;
      v.resize(width, 700);
      v.show();
      QVERIFY(QTest::qWaitForWindowExposed(&v));
      v.setData(&d);
      v.tick();
      QCoreApplication::processEvents();
      QTest::qWait(20);  // the layout's deferred pass
      QCoreApplication::processEvents();
      int toggles = 0;
      for (QToolButton* b : v.findChildren<QToolButton*>()) {
        if (!b->isVisible()) continue;
        ++toggles;
        const int text = b->fontMetrics().horizontalAdvance(b->text());
        QVERIFY2(b->width() >= text + 4,
                 qPrintable(QString("%1 px wide: \"%2\" %3 px in a %4 px button")
                                .arg(width)
                                .arg(b->text())
                                .arg(text)
                                .arg(b->width())));
        const QRect r(b->mapTo(&v, QPoint(0, 0)), b->size());
        QVERIFY2(r.right() < v.width(), qPrintable(QString("%1 px wide: %2 ends at %3")
                                                        .arg(width)
                                                        .arg(b->text())
                                                        .arg(r.right())));
      }
      QVERIFY(toggles >= 9 + 5 + 3 + 3);
      for (QLabel* l : v.findChildren<QLabel*>())
        if (l->isVisible() && !l->text().isEmpty() && l->parentWidget() != &v)
          QVERIFY2(l->width() >= l->fontMetrics().horizontalAdvance(l->text()),
                   qPrintable(QString("%1 px wide: label \"%2\" cut").arg(width).arg(l->text())));
    }
  }

  void narrowViewPutsTheControlsOnASecondRow() {
    LiveView v;
    v.resize(2400, 500);
    v.show();
    QVERIFY(QTest::qWaitForWindowExposed(&v));
    QTRY_VERIFY(!v.controlsOnSecondRow());
    auto* pickers = v.findChild<QWidget*>("livePickers");
    auto* controls = v.findChild<QWidget*>("liveControls");
    QVERIFY(pickers && controls);
    QCOMPARE(controls->y(), pickers->y());
    v.resize(500, 500);
    QTRY_VERIFY(v.controlsOnSecondRow());
    QTRY_VERIFY(controls->y() > pickers->y());
    QVERIFY(controls->geometry().right() <= v.width());  // nothing off the right edge
    // The view can be that narrow: its minimum is the controls', not both groups'.
    QVERIFY(v.minimumSizeHint().width() <= 500);
    v.resize(2400, 500);
    QTRY_VERIFY(!v.controlsOnSecondRow());
  }
};

QTEST_MAIN(TestLiveView)
#include "TestLiveView.moc"
