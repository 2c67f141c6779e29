// SPDX-License-Identifier: GPL-3.0-or-later
// computeMany over ChannelSource (issue 19): channels handed over as a length
// and a reader, decoded straight into each worker's phase buffer, give the
// very results of the span overload on the same values: rate, increments and
// integrated input, with gaps, on one and on two threads.
#include <QTest>
#include <bit>
#include <cmath>
#include <cstring>
#include <random>

#include "allan/Deviation.h"

using namespace rimu;
using namespace rimu::allan;

namespace {
bool same(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }
}  // namespace

class TestComputeManySources : public QObject {
  Q_OBJECT

 private slots:
  void sourcesGiveTheSpanResultsBitForBit() {
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0, 1e-3);
    std::vector<std::vector<double>> data(5);
    for (size_t c = 0; c < data.size(); ++c) {
      const size_t n = 40000 + 1000 * c;
      double walk = 0.01 * double(c);
      for (size_t i = 0; i < n; ++i) {
        walk += noise(rng) * 0.01;
        data[c].push_back(0.02 * double(c + 1) + noise(rng) + walk);
      }
    }
    for (size_t i = 1000; i < 1040; ++i) data[1][i] = std::nan("");  // a gap
    data[2][0] = std::nan("");
    data[4].resize(1);  // too short for any tau
    std::vector<std::span<const double>> spans;
    std::vector<ChannelSource> sources;
    for (const auto& d : data) {
      spans.emplace_back(d);
      sources.push_back({d.size(), [&d](double* out) {
                           std::memcpy(out, d.data(), d.size() * sizeof(double));
                         }});
    }
    DeviationOptions opt;
    for (const InputKind kind : {InputKind::Rate, InputKind::Increments, InputKind::Integrated})
      for (const DevType type : {DevType::OADEV, DevType::MDEV})
        for (const unsigned threads : {1u, 2u}) {
          opt.type = type;
          const auto a = computeMany(spans, kind, 0.008, opt, threads);
          const auto b = computeMany(sources, kind, 0.008, opt, threads);
          QCOMPARE(a.size(), b.size());
          bool anyPoint = false;
          for (size_t c = 0; c < a.size(); ++c) {
            QCOMPARE(a[c].samples, b[c].samples);
            QCOMPARE(a[c].gaps, b[c].gaps);
            QCOMPARE(a[c].points.size(), b[c].points.size());
            for (size_t k = 0; k < a[c].points.size(); ++k) {
              const DevPoint &p = a[c].points[k], &q = b[c].points[k];
              QVERIFY(same(p.dev, q.dev) && same(p.lo, q.lo) && same(p.hi, q.hi) &&
                      same(p.edf, q.edf) && p.n == q.n && p.m == q.m);
              anyPoint = true;
            }
          }
          QVERIFY(anyPoint);
          QVERIFY(a[4].points.empty());
        }
  }
};

QTEST_APPLESS_MAIN(TestComputeManySources)
#include "TestComputeManySources.moc"
