// SPDX-License-Identifier: GPL-3.0-or-later
// Streaming OADEV: equal to the batch engine (Deviation.h) to 1e-9 where full
// overlap is kept, inside the batch confidence interval where strides are
// decimated, at any moment of the session, with gaps, for all three input
// kinds; memory independent of the session length.
#include <QTest>
#include <cmath>
#include <random>
#include <vector>

#include "allan/Confidence.h"
#include "allan/Deviation.h"
#include "allan/Streaming.h"

using namespace rimu::allan;

namespace {

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// White FM + bias + a slow random walk, like a MEMS gyro channel.
std::vector<double> signal(size_t n, uint32_t seed, double bias) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> y(n);
  double rw = 0;
  for (auto& v : y) {
    rw += 2e-4 * g(rng);
    v = bias + 1e-2 * g(rng) + rw;
  }
  return y;
}

DevResult batch(const std::vector<double>& y, InputKind kind, double tau0) {
  DeviationOptions o;
  o.type = DevType::OADEV;
  o.taus.kind = TauSpec::Octave;
  auto r = deviation(y, kind, tau0, o);
  if (!r.ok()) qFatal("batch: %s", r.error().message.c_str());
  return *r;
}

StreamingAllan make(int channels, double tau0, InputKind kind = InputKind::Rate,
                    int64_t full = 1024, int64_t D = 64) {
  StreamingOptions o;
  o.tau0_s = tau0;
  o.kind = kind;
  o.full_overlap_max_m = full;
  o.decimated_terms = D;
  auto s = StreamingAllan::create(channels, o);
  if (!s.ok()) qFatal("create: %s", s.error().message.c_str());
  return std::move(*s);
}

// Compares a streamed curve with the batch one: exact (1e-9) for full overlap,
// inside [lo, hi] of the batch for decimated strides.
void compare(const StreamingAllan& s, const DevResult& st, const DevResult& b, int* exact,
             int* decimated) {
  QCOMPARE(st.points.size(), b.points.size());
  QCOMPARE(st.samples, b.samples);
  QCOMPARE(st.gaps, b.gaps);
  for (size_t i = 0; i < b.points.size(); ++i) {
    const DevPoint &p = st.points[i], &q = b.points[i];
    QCOMPARE(p.m, q.m);
    QCOMPARE(p.tau_s, q.tau_s);
    if (s.strideFor(p.m) == 1) {
      QCOMPARE(p.n, q.n);
      QVERIFY2(rel(p.dev, q.dev) < 1e-9,
               qPrintable(QString("m=%1 rel=%2").arg(p.m).arg(rel(p.dev, q.dev))));
      if (p.alpha == q.alpha) QVERIFY(rel(p.edf, q.edf) < 1e-9);
      ++*exact;
    } else {
      QVERIFY(p.n < q.n);
      QVERIFY(p.n >= q.n / static_cast<uint64_t>(s.strideFor(p.m)));
      QVERIFY2(
          p.dev >= q.lo && p.dev <= q.hi,
          qPrintable(QString("m=%1 %2 not in [%3, %4]").arg(p.m).arg(p.dev).arg(q.lo).arg(q.hi)));
      QVERIFY(p.lo < p.dev && p.dev < p.hi);
      ++*decimated;
    }
  }
}

}  // namespace

class TestStreaming : public QObject {
  Q_OBJECT

 private slots:
  void edfRatioOfDecimatedStrides() {
    // White FM: stride m (non-overlapping) keeps 4/9 of the overlapping edf
    // (2/3 N/m against 3/2 N/m, SP1065 table 5); stride m/64 loses 0.03 %.
    QVERIFY(std::abs(decimatedEdfRatio(1) - 4.0 / 9.0) < 1e-12);
    QVERIFY(std::abs(decimatedEdfRatio(8) - 0.98084291) < 1e-7);
    QVERIFY(std::abs(decimatedEdfRatio(64) - 0.99969492) < 1e-7);
  }

  void endOfSessionAgreesWithBatch() {
    const double tau0 = 0.01;
    const size_t n = (1u << 17) + 123;
    std::vector<std::vector<double>> y = {signal(n, 1, 0.3), signal(n, 2, -9.81), signal(n, 3, 0)};
    StreamingAllan s = make(3, tau0);
    double frame[3];
    for (size_t k = 0; k < n; ++k) {
      for (int c = 0; c < 3; ++c) frame[c] = y[static_cast<size_t>(c)][k];
      s.push(frame);
    }
    QCOMPARE(s.frames(), static_cast<uint64_t>(n));
    QCOMPARE(s.strideFor(1024), int64_t{1});
    QCOMPARE(s.strideFor(2048), int64_t{32});
    QCOMPARE(s.strideFor(32768), int64_t{512});
    int exact = 0, dec = 0;
    const auto curves = s.curves();
    QCOMPARE(curves.size(), size_t{3});
    for (int c = 0; c < 3; ++c)
      compare(s, curves[static_cast<size_t>(c)],
              batch(y[static_cast<size_t>(c)], InputKind::Rate, tau0), &exact, &dec);
    QCOMPARE(exact, 3 * 11);  // m = 1 .. 1024
    QCOMPARE(dec, 3 * 5);     // m = 2048 .. 32768 (<= N/4)
  }

  void smallFullRegionAgreesWithinIntervals() {
    // Decimation from m = 32 on with only D = 8 terms per window: still
    // inside the batch intervals everywhere.
    const double tau0 = 0.1;
    const size_t n = 200000;
    const std::vector<double> y = signal(n, 7, 1.0);
    StreamingAllan s = make(1, tau0, InputKind::Rate, 16, 8);
    for (size_t k = 0; k < n; ++k) s.push(&y[k]);
    int exact = 0, dec = 0;
    compare(s, s.curve(0), batch(y, InputKind::Rate, tau0), &exact, &dec);
    QCOMPARE(exact, 5);
    QCOMPARE(dec, 11);
    // The decimated edf: Greenhall's for full overlap times the white-FM ratio.
    const DevResult st = s.curve(0);
    const DevPoint& p = st.points[6];  // m = 64, stride 8
    QCOMPARE(p.m, int64_t{64});
    const uint64_t nFull = (p.n - 1) * 8 + 1;
    const double expect =
        edfGreenhall(p.alpha, 2, 64, edfPhasePointsForTerms(nFull, 2, 64, true, false), true,
                     false) *
        decimatedEdfRatio(8);
    QVERIFY(rel(p.edf, expect) < 1e-12);
  }

  void curveAtAnyMomentEqualsBatchOfThePrefix() {
    const double tau0 = 0.008;
    const std::vector<double> y = signal(60000, 11, 0.01);
    StreamingAllan s = make(1, tau0);
    for (size_t stop : {size_t{5}, size_t{1000}, size_t{33333}, size_t{60000}}) {
      while (s.frames() < stop) s.push(&y[s.frames()]);
      const std::vector<double> prefix(y.begin(), y.begin() + static_cast<long>(stop));
      int exact = 0, dec = 0;
      compare(s, s.curve(0), batch(prefix, InputKind::Rate, tau0), &exact, &dec);
      QVERIFY(exact > 0);
    }
  }

  void gapsAreSkippedLikeTheBatch() {
    const double tau0 = 0.01;
    std::vector<double> y = signal(100000, 5, 0.2);
    for (size_t k = 20000; k < 20050; ++k) y[k] = std::nan("");  // a reconnect
    y[777] = std::nan("");                                       // one lost frame
    for (size_t k = 0; k < 10; ++k) y[k] = std::nan("");         // leading gap
    StreamingAllan s = make(1, tau0);
    for (size_t k = 0; k < y.size(); ++k) {
      if (std::isnan(y[k]) && k % 2 == 0)
        s.pushMissing();
      else
        s.push(&y[k]);
    }
    const DevResult st = s.curve(0);
    QCOMPARE(st.gaps, uint64_t{61});
    int exact = 0, dec = 0;
    compare(s, st, batch(y, InputKind::Rate, tau0), &exact, &dec);
    QCOMPARE(exact, 11);
    // m = 1: the terms whose 2-sample window touches a missing sample are lost
    // (99999 terms without gaps; a run of L missing samples costs L + 1 terms,
    // the leading run only L).
    QCOMPARE(st.points[0].n, uint64_t{99999 - 10 - 51 - 2});
  }

  void incrementsAndIntegratedGiveTheSameCurve() {
    const double tau0 = 0.005;
    const std::vector<double> y = signal(50000, 9, 0.05);
    std::vector<double> inc(y.size()), phase(y.size() + 1);
    phase[0] = 0;
    for (size_t k = 0; k < y.size(); ++k) {
      inc[k] = y[k] * tau0;
      phase[k + 1] = phase[k] + inc[k];
    }
    StreamingAllan a = make(1, tau0), b = make(1, tau0, InputKind::Increments),
                   c = make(1, tau0, InputKind::Integrated);
    for (size_t k = 0; k < y.size(); ++k) {
      a.push(&y[k]);
      b.push(&inc[k]);
    }
    for (double x : phase) c.push(&x);
    const DevResult ra = a.curve(0), rb = b.curve(0), rc = c.curve(0);
    QCOMPARE(rb.points.size(), ra.points.size());
    QCOMPARE(rc.points.size(), ra.points.size());
    QCOMPARE(rc.samples, ra.samples);
    for (size_t i = 0; i < ra.points.size(); ++i) {
      QVERIFY(rel(rb.points[i].dev, ra.points[i].dev) < 1e-9);
      QVERIFY(rel(rc.points[i].dev, ra.points[i].dev) < 1e-7);
      QCOMPARE(rc.points[i].n, ra.points[i].n);
    }
    // Integrated input with a missing point: the terms using it are skipped.
    StreamingAllan d = make(1, tau0, InputKind::Integrated);
    for (size_t k = 0; k < phase.size(); ++k) {
      if (k == 1000)
        d.pushMissing();
      else
        d.push(&phase[k]);
    }
    const DevResult rd = d.curve(0);
    QCOMPARE(rd.gaps, uint64_t{1});
    QCOMPARE(rd.points[0].n, ra.points[0].n - 3);  // x[1000] is in 3 terms at m = 1
    QCOMPARE(rd.points[1].n, ra.points[1].n - 3);
  }

  void memoryDoesNotGrowWithTheSession() {
    StreamingAllan s = make(37, 0.008);
    std::vector<double> frame(37, 0.0);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g;
    for (int k = 0; k < 5000; ++k) {
      for (auto& v : frame) v = g(rng);
      s.push(frame.data());
    }
    const size_t early = s.memoryBytes();
    for (int k = 0; k < 400000; ++k) {
      for (auto& v : frame) v = g(rng);
      s.push(frame.data());
    }
    QCOMPARE(s.memoryBytes(), early);
    // Defaults: 2049 full-ring points + 22 decimated octaves x 129 points,
    // 16 bytes each, per channel: under 100 KB per channel.
    QVERIFY(early < 37u * 100000u);
    QVERIFY(early > 37u * (2049u + 22u * 129u) * 16u);
    const auto c = s.curves();
    QCOMPARE(c.size(), size_t{37});
    QCOMPARE(c[36].points.size(), size_t{17});  // m = 1 .. 65536 <= 405000 / 4
  }

  void refusesBadOptions() {
    StreamingOptions o;
    o.tau0_s = 0.01;
    auto e = StreamingAllan::create(0, o);
    QVERIFY(!e.ok());
    QCOMPARE(QString::fromStdString(e.error().message),
             QString("streaming Allan: expected at least 1 channel, got 0"));
    o.tau0_s = 0;
    QVERIFY(!StreamingAllan::create(1, o).ok());
    o.tau0_s = 0.01;
    o.full_overlap_max_m = 1000;
    e = StreamingAllan::create(1, o);
    QVERIFY(!e.ok());
    QVERIFY(e.error().message.find("powers of two") != std::string::npos);
    o.full_overlap_max_m = 1024;
    o.confidence = 1.5;
    QVERIFY(!StreamingAllan::create(1, o).ok());
    o.confidence = 0;
    auto s = StreamingAllan::create(1, o);
    QVERIFY(s.ok());
    for (int k = 0; k < 100; ++k) {
      const double v = k % 3;
      s->push(&v);
    }
    const DevResult r = s->curve(0);
    QCOMPARE(r.points.size(), size_t{5});  // m = 1 .. 16 <= 100 / 4
    QCOMPARE(r.points[0].edf, 0.0);
    QCOMPARE(r.points[0].lo, r.points[0].dev);
    QCOMPARE(s->curve(5).points.size(), size_t{0});  // no such channel
  }
};

QTEST_APPLESS_MAIN(TestStreaming)
#include "TestStreaming.moc"
