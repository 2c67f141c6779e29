// SPDX-License-Identifier: GPL-3.0-or-later
// The live buffers' ring and min/max pyramid: exact envelopes against a
// brute-force scan, window bounds, the newest unfinished block, NaN gaps,
// level choice, fixed memory.
#include <QTest>
#include <cmath>
#include <random>

#include "session/MinMaxPyramid.h"

using rimu::session::MinMaxPyramid;
using rimu::widgets::Envelope;

namespace {
// 128 Hz (near the cube's 125 Hz): sample times and bucket edges are exact in binary.
constexpr double kRate = 128;

struct Samples {
  std::vector<double> t;
  std::vector<float> v;  // two channels, interleaved
};

Samples fill(MinMaxPyramid& p, size_t n, uint32_t seed) {
  Samples s;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-10, 10);
  for (size_t i = 0; i < n; ++i) {
    const double t = double(i) / kRate;
    const float v[2] = {u(rng), float(i)};
    p.push(t, v);
    s.t.push_back(t);
    s.v.push_back(v[0]);
    s.v.push_back(v[1]);
  }
  return s;
}

// Brute force over the samples whose time is in each bucket; a sample goes to
// bucket int((t - t0) * (1 / dt)), the pyramid's rule.
Envelope brute(const Samples& s, int ch, double t0, double dt, int n, size_t from = 0) {
  Envelope e;
  e.reset(t0, dt, size_t(n));
  for (size_t i = from; i < s.t.size(); ++i) {
    if (s.t[i] < t0 || s.t[i] >= t0 + dt * n) continue;
    const auto b = size_t(std::min(n - 1, int((s.t[i] - t0) * (1.0 / dt))));
    e.lo[b] = std::fmin(e.lo[b], s.v[2 * i + size_t(ch)]);
    e.hi[b] = std::fmax(e.hi[b], s.v[2 * i + size_t(ch)]);
  }
  return e;
}

bool same(const Envelope& a, const Envelope& b, QString* why) {
  if (a.size() != b.size()) return *why = "sizes differ", false;
  for (size_t i = 0; i < a.size(); ++i) {
    const bool eq =
        (std::isnan(a.lo[i]) && std::isnan(b.lo[i])) || (a.lo[i] == b.lo[i] && a.hi[i] == b.hi[i]);
    if (!eq) {
      *why = QString("bucket %1: %2..%3 vs %4..%5")
                 .arg(i)
                 .arg(double(a.lo[i]))
                 .arg(double(a.hi[i]))
                 .arg(double(b.lo[i]))
                 .arg(double(b.hi[i]));
      return false;
    }
  }
  return true;
}

MinMaxPyramid::Config cfg(size_t raw = 4096, size_t history = 32768) {
  MinMaxPyramid::Config c;
  c.channels = 2;
  c.raw_capacity = raw;
  c.history_samples = history;
  return c;
}
}  // namespace

class TestMinMaxPyramid : public QObject {
  Q_OBJECT
 private slots:
  void rawLevelIsExactPerBucket() {
    MinMaxPyramid p(cfg());
    const Samples s = fill(p, 3000, 1);
    QString why;
    // Buckets of 0.1 s (12.5 samples: not aligned with samples) over 10 s.
    Envelope e;
    p.envelopeAt(0, 0, 5.0, 0.1, 100, e);
    QVERIFY2(same(e, brute(s, 0, 5.0, 0.1, 100), &why), qPrintable(why));
    // Channel 1 holds the sample index: bucket 0 of [5.0, 5.1) is samples 640..652.
    p.envelopeAt(0, 1, 5.0, 0.1, 100, e);
    QCOMPARE(e.lo[0], 640.0f);
    QCOMPARE(e.hi[0], 652.0f);
  }

  void windowBoundsExcludeOutsideSamples() {
    MinMaxPyramid p(cfg());
    const Samples s = fill(p, 3000, 2);
    Envelope e;
    // [2.0, 2.5): samples 256..319 only.
    p.envelopeAt(0, 1, 2.0, 0.125, 4, e);
    QCOMPARE(e.lo[0], 256.0f);
    QCOMPARE(e.hi[0], 271.0f);
    QCOMPARE(e.lo[3], 304.0f);
    QCOMPARE(e.hi[3], 319.0f);
    // A window partly before the first sample: empty buckets there.
    p.envelopeAt(0, 1, -1.0, 0.5, 4, e);
    QVERIFY(std::isnan(e.lo[0]) && std::isnan(e.lo[1]));
    QCOMPARE(e.lo[2], 0.0f);
    QCOMPARE(e.hi[2], 63.0f);
    QCOMPARE(e.lo[3], 64.0f);
    QCOMPARE(e.hi[3], 127.0f);
  }

  void coarseLevelsAreExactOnAlignedBuckets() {
    MinMaxPyramid p(cfg());
    const Samples s = fill(p, 3000, 3);
    QString why;
    for (int level = 1; level < p.levels(); ++level) {
      const double block_s = double(p.blockSize(level)) / kRate;
      // Buckets of 2 blocks, starting on a block boundary.
      const int n = int(3000 / p.blockSize(level) / 2);
      Envelope e;
      p.envelopeAt(level, 0, 0.0, 2 * block_s, n, e);
      QVERIFY2(same(e, brute(s, 0, 0.0, 2 * block_s, n), &why),
               qPrintable(QString("level %1 %2").arg(level).arg(why)));
    }
  }

  void newestSamplesAreShownBeforeTheirBlockIsComplete() {
    MinMaxPyramid p(cfg());
    fill(p, 1000 + 5, 4);  // 1005: level 3 (512-sample blocks) has one full block + 493
    Envelope e;
    p.envelopeAt(3, 1, 0.0, 100.0, 1, e);
    QCOMPARE(e.lo[0], 0.0f);
    QCOMPARE(e.hi[0], 1004.0f);  // the newest sample, from the unfinished block
    QCOMPARE(p.entries(3), size_t(1));
  }

  void nanSamplesAreSkippedAndEmptyBucketsStayNaN() {
    MinMaxPyramid p(cfg());
    for (int i = 0; i < 64; ++i) {
      const float v[2] = {i < 32 ? float(i) : NAN, NAN};
      p.push(i / kRate, v);
    }
    Envelope e;
    p.envelopeAt(1, 0, 0.0, 8 / kRate, 8, e);  // 8-sample blocks
    QCOMPARE(e.lo[3], 24.0f);
    QCOMPARE(e.hi[3], 31.0f);
    QVERIFY(std::isnan(e.lo[4]) && std::isnan(e.hi[4]));
    p.envelopeAt(0, 1, 0.0, 8 / kRate, 8, e);
    QVERIFY(std::isnan(e.lo[0]));
  }

  void levelChoiceFollowsBucketWidthAndCoverage() {
    MinMaxPyramid p(cfg(4096, 1 << 16));
    fill(p, 20000, 5);  // 156 s; level 0 keeps the last 4096 samples (32 s)
    QCOMPARE(p.entries(0), size_t(4096));
    QCOMPARE(p.oldestTime_s(0), (20000 - 4096) / kRate);
    const double t_end = 19999 / kRate;
    // A 10 s window, 1000 buckets: 1.28 samples per bucket -> raw samples.
    QCOMPARE(p.levelFor(t_end - 10, 0.01), 0);
    // 102 samples per bucket: level 2 (64-sample blocks), which reaches back.
    QCOMPARE(p.levelFor(t_end - 100, 0.8), 2);
    // 5.1 samples per bucket but 150 s back: raw does not reach; level 1 does.
    QCOMPARE(p.levelFor(t_end - 150, 0.04), 1);
  }

  void memoryIsFixedAndOldEntriesAreOverwritten() {
    MinMaxPyramid p(cfg(1024, 8192));
    const size_t before = p.memoryBytes();
    // Raw: 1024 x (8 + 2*4); level l: ceil(8192/8^l) x (8 + 2*2*4) plus partial blocks.
    QVERIFY2(before < 1024 * 16 + (1024 + 128 + 16) * 24 + 4096,
             qPrintable(QString::number(before)));
    fill(p, 100000, 6);
    QCOMPARE(p.memoryBytes(), before);
    QCOMPARE(p.entries(0), size_t(1024));
    QCOMPARE(p.entries(1), size_t(1024));  // 8192 samples / 8
    QCOMPARE(p.oldestTime_s(0), (100000 - 1024) / kRate);
    QCOMPARE(p.pushed(), uint64_t(100000));
  }

  void timeGoingBackwardsIsRefused() {
    MinMaxPyramid p(cfg());
    const float v[2] = {1, 2};
    QVERIFY(p.push(1.0, v));
    QVERIFY(!p.push(0.5, v));
    QVERIFY(!p.push(std::nan(""), v));
    QVERIFY(p.push(1.0, v));  // equal times are fine
    QCOMPARE(p.pushed(), uint64_t(2));
    p.clear();
    QVERIFY(std::isnan(p.latestTime_s()));
    QVERIFY(p.push(0.5, v));
  }
};

QTEST_APPLESS_MAIN(TestMinMaxPyramid)
#include "TestMinMaxPyramid.moc"
