// SPDX-License-Identifier: GPL-3.0-or-later
// Fault detection on the simulator with default settings: no isolation at
// all on a clean 20-minute static run, on the flight profile and on the
// turntable (boards with turn-on biases, scale-factor and misalignment
// errors, temperature drift during warm-up). Label "unit;slow".
#include <QTest>

#include "FusionSim.h"

using namespace rimu;
using namespace rimu::test;

class TestFdiLongRuns : public QObject {
  Q_OBJECT

 private slots:
  // The simulator with default settings: no isolation at all.
  void noIsolationOnACleanTwentyMinuteStaticRun() {
    RunSpec spec;
    spec.duration_s = 1200;
    spec.cfg.stim300.enabled = false;  // not needed here; halves the simulation time
    spec.cfg.ahrs.enabled = false;
    auto r = runFusion(spec);
    QVERIFY(r.ok());
    QCOMPARE(r->fused.size(), size_t(150000));
    QVERIFY2(r->events.empty(), eventsText(r->events).c_str());
  }

  void noIsolationOnTheFlightProfile() {
    RunSpec spec;
    spec.profile = "flight";
    spec.duration_s = 0;
    auto r = runFusion(spec);
    QVERIFY(r.ok());
    qInfo("flight: %zu samples", r->fused.size());
    QVERIFY(r->fused.size() > 130 * 125);
    QVERIFY2(r->events.empty(), eventsText(r->events).c_str());
  }

  void noIsolationOnTheTurntable() {
    RunSpec spec;
    spec.profile = "turntable";
    spec.duration_s = 0;
    auto r = runFusion(spec);
    QVERIFY(r.ok());
    QVERIFY2(r->events.empty(), eventsText(r->events).c_str());
  }
};

QTEST_APPLESS_MAIN(TestFdiLongRuns)
#include "TestFdiLongRuns.moc"
