// SPDX-License-Identifier: GPL-3.0-or-later
// The live view over a fake LiveData: channel picking, display units,
// pause, window, bucket requests at pixel width on an aligned grid, state.
#include <QTest>
#include <cmath>
#include <numbers>

#include "live/LiveView.h"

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
};

QTEST_MAIN(TestLiveView)
#include "TestLiveView.moc"
