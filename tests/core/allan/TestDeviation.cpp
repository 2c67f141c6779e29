// SPDX-License-Identifier: GPL-3.0-or-later
// The deviation engine (core/allan/Deviation.h) against NIST SP 1065's NBS14
// values, Stable32's result tables (AllanTools' test data, see
// tests/data/allan-reference/README.md), the gap-resistant ADEV, and its own
// invariants (input kinds, tau sets, stop ratios, gaps, all channels).
#include <QTest>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "allan/Deviation.h"

using namespace rimu::allan;

namespace {

const std::string kRef = std::string(RIMU_TEST_DATA) + "/allan-reference/";

// One value per line, '#' comments, "nan" for a gap.
std::vector<double> readColumn(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> v;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.find("nan") != std::string::npos) {
      v.push_back(std::numeric_limits<double>::quiet_NaN());
    } else {
      v.push_back(std::stod(line));
    }
  }
  return v;
}

// Stable32 table: AF Tau # Alpha MinSigma Sigma MaxSigma.
struct Row {
  int64_t m;
  double tau;
  uint64_t n;
  double dev;
};

std::vector<Row> readStable32(const std::string& path) {
  std::ifstream in(path);
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Row r{};
    double alpha = 0, lo = 0, hi = 0;
    s >> r.m >> r.tau >> r.n >> alpha >> lo >> r.dev >> hi;
    if (s) rows.push_back(r);
  }
  return rows;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

DeviationOptions opts(DevType t, TauSpec::Kind k, bool limit = true) {
  DeviationOptions o;
  o.type = t;
  o.taus.kind = k;
  o.taus.stable32_limit = limit;
  o.confidence = 0;  // deviations only: bounds are TestConfidence's
  return o;
}

DeviationOptions listOpts(DevType t, const std::vector<double>& taus, bool limit = true) {
  DeviationOptions o = opts(t, TauSpec::List, limit);
  o.taus.list_s = taus;
  return o;
}

const DevPoint* findM(const DevResult& r, int64_t m) {
  for (const auto& p : r.points) {
    if (p.m == m) return &p;
  }
  return nullptr;
}

// SP 1065 sec. 12.4: the 1000-point NBS14 set, n0 = 1234567890,
// n(i+1) = 16807 n(i) mod 2147483647, y = n / 2147483647.
std::vector<double> nbs14Thousand() {
  std::vector<double> y(1000);
  uint64_t n = 1234567890;
  for (auto& v : y) {
    v = static_cast<double>(n) / 2147483647.0;
    n = (16807 * n) % 2147483647;
  }
  return y;
}

// Deterministic test noise (xorshift64*, Box-Muller).
struct Noise {
  uint64_t s;
  explicit Noise(uint64_t seed) : s(seed * 2685821657736338717ull + 1) {}
  double uniform() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return static_cast<double>((s * 2685821657736338717ull) >> 11) * 0x1.0p-53;
  }
  double normal() {
    const double u = uniform() + 1e-300, v = uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

// Brute-force deviations of rate data with NaN gaps, by definition: a term is
// valid when its whole window of samples is finite; frequency averages.
struct Brute {
  double dev;
  uint64_t n;
};
Brute bruteRate(const std::vector<double>& y, int64_t m, DevType t) {
  const auto N = static_cast<int64_t>(y.size());
  auto avg = [&](int64_t i, bool& ok) {  // mean of y[i .. i+m-1]
    double s = 0;
    for (int64_t k = i; k < i + m; ++k) {
      if (!std::isfinite(y[k])) ok = false;
      s += y[k];
    }
    return s / static_cast<double>(m);
  };
  double sum = 0;
  uint64_t n = 0;
  if (t == DevType::OADEV) {
    for (int64_t i = 0; i + 2 * m <= N; ++i) {
      bool ok = true;
      const double d = avg(i + m, ok) - avg(i, ok);
      if (ok) {
        sum += d * d;
        ++n;
      }
    }
    return {std::sqrt(sum / (2.0 * static_cast<double>(n))), n};
  }
  // MDEV: mean over j of [ (1/m) sum_{i=j}^{j+m-1} (ybar(i+m) - ybar(i)) ]^2 / 2
  for (int64_t j = 0; j + 3 * m - 1 <= N; ++j) {
    bool ok = true;
    double s = 0;
    for (int64_t i = j; i < j + m; ++i) s += avg(i + m, ok) - avg(i, ok);
    s /= static_cast<double>(m);
    if (ok) {
      sum += s * s;
      ++n;
    }
  }
  return {std::sqrt(sum / (2.0 * static_cast<double>(n))), n};
}

}  // namespace

class TestDeviation : public QObject {
  Q_OBJECT

 private slots:
  // NIST SP 1065 Table 29/30 (NBS Monograph 140 Annex 8.E), 9 frequency
  // values or the 10 phase values, tau0 = 1 s.
  void nbs14TenPoint_data() {
    QTest::addColumn<int>("type");  // 0..3 DevType, 4 = HDEV
    QTest::addColumn<double>("tau1");
    QTest::addColumn<double>("tau2");
    QTest::newRow("ADEV") << int(DevType::ADEV) << 91.22945 << 115.8082;
    QTest::newRow("OADEV") << int(DevType::OADEV) << 91.22945 << 85.95287;
    QTest::newRow("MDEV") << int(DevType::MDEV) << 91.22945 << 74.78849;
    QTest::newRow("OHDEV") << int(DevType::OHDEV) << 70.80607 << 85.61487;
    QTest::newRow("HDEV") << 4 << 70.80607 << 116.7980;
  }
  void nbs14TenPoint() {
    QFETCH(int, type);
    QFETCH(double, tau1);
    QFETCH(double, tau2);
    const auto f = readColumn(kRef + "nbs14/nbs14_10point_frequency.txt");
    const auto x = readColumn(kRef + "nbs14/nbs14_10point_phase.txt");
    QCOMPARE(f.size(), size_t(9));
    QCOMPARE(x.size(), size_t(10));
    for (const auto kind : {InputKind::Rate, InputKind::Integrated}) {
      const auto& data = kind == InputKind::Rate ? f : x;
      Phase p;
      QVERIFY(toPhase(data, kind, 1.0, p).ok());
      QCOMPARE(p.samples, uint64_t(9));
      auto r = type == 4 ? detail::hadamardNonOverlapping(
                               p, opts(DevType::OHDEV, TauSpec::Octave, false).taus)
                         : deviation(p, opts(DevType(type), TauSpec::Octave, false));
      QVERIFY(r.ok());
      QVERIFY(r->points.size() >= 2);
      QCOMPARE(r->points[0].m, int64_t(1));
      QCOMPARE(r->points[1].m, int64_t(2));
      // 7 printed digits; the phase column is rounded to 1e-5.
      QVERIFY2(rel(r->points[0].dev, tau1) < 2e-7,
               qPrintable(QString::number(r->points[0].dev, 'g', 10)));
      QVERIFY2(rel(r->points[1].dev, tau2) < 2e-7,
               qPrintable(QString::number(r->points[1].dev, 'g', 10)));
    }
  }

  // SP 1065 sec. 12.4 / Table 31: the 1000-point set at tau = 1, 10, 100 s.
  void nbs14ThousandPoint_data() {
    QTest::addColumn<int>("type");
    QTest::addColumn<double>("t1");
    QTest::addColumn<double>("t10");
    QTest::addColumn<double>("t100");
    QTest::newRow("ADEV") << int(DevType::ADEV) << 2.922319e-01 << 9.965736e-02 << 3.897804e-02;
    QTest::newRow("OADEV") << int(DevType::OADEV) << 2.922319e-01 << 9.159953e-02 << 3.241343e-02;
    QTest::newRow("MDEV") << int(DevType::MDEV) << 2.922319e-01 << 6.172376e-02 << 2.170921e-02;
    QTest::newRow("OHDEV") << int(DevType::OHDEV) << 2.943883e-01 << 9.581083e-02 << 3.237638e-02;
    QTest::newRow("HDEV") << 4 << 2.943883e-01 << 1.052754e-01 << 3.910860e-02;
  }
  void nbs14ThousandPoint() {
    QFETCH(int, type);
    QFETCH(double, t1);
    QFETCH(double, t10);
    QFETCH(double, t100);
    const auto y = nbs14Thousand();
    QCOMPARE(static_cast<int64_t>(std::llround(y[1] * 2147483647.0)), int64_t(395529916));
    Phase p;
    QVERIFY(toPhase(y, InputKind::Rate, 1.0, p).ok());
    const auto o = listOpts(type == 4 ? DevType::OHDEV : DevType(type), {1, 10, 100});
    auto r = type == 4 ? detail::hadamardNonOverlapping(p, o.taus) : deviation(p, o);
    QVERIFY(r.ok());
    QCOMPARE(r->points.size(), size_t(3));
    const double want[3] = {t1, t10, t100};
    for (int k = 0; k < 3; ++k) {
      QVERIFY2(
          rel(r->points[k].dev, want[k]) < 2e-7,
          qPrintable(
              QString("tau %1: %2").arg(r->points[k].tau_s).arg(r->points[k].dev, 0, 'g', 10)));
    }
  }

  // Stable32 1.60 "all tau" tables of the OCXO (ocxo_frequency.003: fractional
  // frequency (f - 1e7) / 1e7): every tau, dev to 1e-4 and n exactly.
  void ocxoAllTau_data() {
    QTest::addColumn<int>("type");
    QTest::addColumn<QString>("file");
    QTest::newRow("ADEV") << int(DevType::ADEV) << "stable32_adev_alltau.txt";
    QTest::newRow("OADEV") << int(DevType::OADEV) << "stable32_oadev_alltau.txt";
    QTest::newRow("MDEV") << int(DevType::MDEV) << "stable32_mdev_alltau.txt";
    QTest::newRow("OHDEV") << int(DevType::OHDEV) << "stable32_ohdev_alltau.txt";
    QTest::newRow("HDEV") << 4 << "stable32_hdev_alltau.txt";
  }
  void ocxoAllTau() {
    QFETCH(int, type);
    QFETCH(QString, file);
    auto f = readColumn(kRef + "ocxo/ocxo_frequency.txt");
    QCOMPARE(f.size(), size_t(19982));
    for (auto& v : f) v = (v - 1.0e7) / 1.0e7;
    checkTable(f, 1.0, type, kRef + "ocxo/" + file.toStdString(), 1e-4);
  }

  // The octave tables (ocxo_frequency.001). Stable32 ran them on f / 1e7
  // (header: average 1.000000) instead of (f - 1e7) / 1e7, and its roundoff
  // on values ~1 shows (all three effects reproduced below):
  //  - OADEV, MDEV, OHDEV come from the phase integral of values ~1 without
  //    the mean removed: rounding eps x 2e4 s ~ 4e-12 s per point against
  //    second differences ~1e-10 s inflates them by 4e-4 .. 1.2e-3 (OADEV at
  //    m = 1 must equal ADEV at m = 1; in the .001 tables it does not).
  //    Feeding that same phase, cumsum(f / 1e7) in double, as integrated data
  //    reproduces the OADEV and MDEV tables to 1e-4. OHDEV: Stable32 forms
  //    x3 - 3 x2 + 3 x1 - x0, whose products by 3 add their own rounding;
  //    the engine's differences of differences do not, which leaves up to
  //    2.4e-4 against that table (checked at 3e-4) while the textbook form
  //    on the same phase reproduces it to 3e-5 (checked here).
  //  - ADEV, HDEV come from frequency averages and equal the .003 values,
  //    except at m = 2048 where the sequential sum of 2048 values ~1 rounds
  //    (1.1e-4, 1.5e-4; checked at 2e-4, and reproduced to 1e-5 here).
  // The mean-removed rate path matches the .003 tables (ocxoAllTau) to 1e-4.
  void ocxoOctave_data() {
    QTest::addColumn<int>("type");
    QTest::addColumn<QString>("file");
    QTest::newRow("ADEV") << int(DevType::ADEV) << "adev_octave.txt";
    QTest::newRow("HDEV") << 4 << "hdev_octave.txt";
    QTest::newRow("OADEV") << int(DevType::OADEV) << "oadev_octave.txt";
    QTest::newRow("MDEV") << int(DevType::MDEV) << "mdev_octave.txt";
    QTest::newRow("OHDEV") << int(DevType::OHDEV) << "ohdev_octave.txt";
  }
  void ocxoOctave() {
    QFETCH(int, type);
    QFETCH(QString, file);
    const auto f = readColumn(kRef + "ocxo/ocxo_frequency.txt");
    const std::string path = kRef + "ocxo/" + file.toStdString();
    const auto rows = readStable32(path);
    std::vector<double> y(f.size());
    for (size_t i = 0; i < f.size(); ++i) y[i] = (f[i] - 1.0e7) / 1.0e7;
    const bool overlapping = type != 4 && DevType(type) != DevType::ADEV;
    if (!overlapping) {
      checkTable(y, 1.0, type, path, 1e-4, TauSpec::Octave, InputKind::Rate, 2048, 2e-4);
      // Stable32's value at m = 2048: sequential sums of f / 1e7.
      const int64_t m = 2048;
      std::vector<double> avg;
      for (size_t k = 0; (k + 1) * m <= f.size(); ++k) {
        double s = 0;
        for (size_t i = k * m; i < (k + 1) * m; ++i) s += f[i] / 1.0e7;
        avg.push_back(s / static_cast<double>(m));
      }
      double sum = 0;
      size_t n = 0;
      const size_t d = type == 4 ? 2 : 1;  // difference order of the averages
      for (size_t k = 0; k + d < avg.size(); ++k, ++n) {
        const double v = d == 1 ? avg[k + 1] - avg[k] : avg[k + 2] - 2 * avg[k + 1] + avg[k];
        sum += v * v;
      }
      const double s32 = std::sqrt(sum / (static_cast<double>(n) * (d == 1 ? 2.0 : 6.0)));
      QCOMPARE(rows[11].m, m);
      QVERIFY2(rel(s32, rows[11].dev) < 1e-5, qPrintable(QString::number(s32, 'g', 8)));
      return;
    }
    std::vector<double> x{0.0};  // x[i + 1] = x[i] + f[i] / 1e7, sequentially
    x.reserve(f.size() + 1);
    for (size_t i = 0; i < f.size(); ++i) x.push_back(x.back() + f[i] / 1.0e7);
    const bool hadamard = DevType(type) == DevType::OHDEV;
    checkTable(x, 1.0, type, path, hadamard ? 3e-4 : 1e-4, TauSpec::Octave, InputKind::Integrated);
    if (hadamard) {
      const auto N = static_cast<int64_t>(x.size());
      for (const auto& row : rows) {
        const int64_t m = row.m;
        double sum = 0;
        for (int64_t i = 0; i + 3 * m < N; ++i) {
          const double t = x[i + 3 * m] - 3 * x[i + 2 * m] + 3 * x[i + m] - x[i];
          sum += t * t;
        }
        const double dev = std::sqrt(sum / (6.0 * static_cast<double>(N - 3 * m))) / m;
        QVERIFY2(rel(dev, row.dev) < 3e-5, qPrintable(QString::number(m)));
      }
    }
    // The mean-removed rate path gives the .003 (exact) values, which differ.
    auto r = deviation(y, InputKind::Rate, 1.0, opts(DevType(type), TauSpec::Octave));
    QVERIFY(r.ok());
    QVERIFY(rel(r->points[0].dev, rows[0].dev) > 3e-4);  // Stable32's roundoff, see above
    QVERIFY(rel(r->points[0].dev, rows[0].dev) < 2e-3);
    QVERIFY(rel(r->points[0].dev, 7.6106e-11 * (hadamard ? 7.9695 / 7.6106 : 1.0)) < 1e-4);
  }

  // Stable32 1.60 on the simulated flicker-FM set with tau0 = 42 s ("all"
  // tables) and tau0 = 1 s (the octave OADEV table).
  void pinkFrequency_data() {
    QTest::addColumn<int>("type");
    QTest::addColumn<QString>("file");
    QTest::addColumn<double>("tau0");
    QTest::addColumn<int>("kind");
    QTest::newRow("ADEV all") << int(DevType::ADEV) << "adev.txt" << 42.0 << int(TauSpec::List);
    QTest::newRow("OADEV all") << int(DevType::OADEV) << "oadev.txt" << 42.0 << int(TauSpec::List);
    QTest::newRow("MDEV all") << int(DevType::MDEV) << "mdev.txt" << 42.0 << int(TauSpec::List);
    QTest::newRow("OHDEV all") << int(DevType::OHDEV) << "ohdev.txt" << 42.0 << int(TauSpec::List);
    QTest::newRow("HDEV all") << 4 << "hdev.txt" << 42.0 << int(TauSpec::List);
    QTest::newRow("OADEV octave") << int(DevType::OADEV) << "s32_oadev_octave.txt" << 1.0
                                  << int(TauSpec::Octave);
  }
  void pinkFrequency() {
    QFETCH(int, type);
    QFETCH(QString, file);
    QFETCH(double, tau0);
    QFETCH(int, kind);
    const auto y = readColumn(kRef + "pink_frequency/pink_frequency.txt");
    QCOMPARE(y.size(), size_t(10000));
    checkTable(y, tau0, type, kRef + "pink_frequency/" + file.toStdString(), 1e-4,
               TauSpec::Kind(kind));
  }

  // AllanTools' gradev vectors: y.dat as phase, y_gap.dat the same with
  // points 400..599 missing. Values from the gradev definition (NumPy:
  // nansum of squared second differences over the count of finite ones).
  void gradevReference() {
    const auto y = readColumn(kRef + "gradev/y.dat");
    const auto g = readColumn(kRef + "gradev/y_gap.dat");
    QCOMPARE(y.size(), size_t(1000));
    QCOMPARE(g.size(), size_t(1000));
    std::vector<double> taus;
    for (int t = 1; t <= 1000; ++t) taus.push_back(t);
    auto ry = deviation(y, InputKind::Integrated, 1.0, listOpts(DevType::OADEV, taus, false));
    auto rg = deviation(g, InputKind::Integrated, 1.0, listOpts(DevType::OADEV, taus, false));
    QVERIFY(ry.ok());
    QVERIFY(rg.ok());
    QCOMPARE(ry->gaps, uint64_t(0));
    QCOMPARE(rg->gaps, uint64_t(200));
    QCOMPARE(ry->points.size(), size_t(499));  // m = 1 .. 499 (n = 1000 - 2m >= 1)
    QCOMPARE(ry->points.back().n, uint64_t(2));
    struct Ref {
      int64_t m;
      double dev, dev_gap;
      uint64_t n, n_gap;  // n_gap 0: dropped
    };
    const Ref refs[] = {
        {1, 1.768918239898029e+00, 1.751200415562284e+00, 998, 796},
        {2, 8.981663499337302e-01, 8.871608643239824e-01, 996, 792},
        {10, 1.785893682246044e-01, 1.726569902926941e-01, 980, 760},
        {100, 1.728165776331300e-02, 1.799414359933367e-02, 800, 400},
        {150, 1.139987327455798e-02, 1.107719882653211e-02, 700, 200},
        {200, 8.970816985839883e-03, 0, 600, 0},
        {250, 7.136904378510476e-03, 6.677433534965614e-03, 500, 100},
        {300, 5.984510870789986e-03, 5.826924033500780e-03, 400, 200},
        {400, 4.516625734947421e-03, 0, 200, 0},
        {499, 1.135381009298627e-03, 0, 2, 0},
    };
    for (const auto& ref : refs) {
      const DevPoint* a = findM(*ry, ref.m);
      QVERIFY(a);
      QCOMPARE(a->n, ref.n);
      QVERIFY2(rel(a->dev, ref.dev) < 1e-12, qPrintable(QString::number(ref.m)));
      const DevPoint* b = findM(*rg, ref.m);
      if (ref.n_gap == 0) {
        QVERIFY2(!b, qPrintable(QString("m %1 has no valid term").arg(ref.m)));
        continue;
      }
      QVERIFY(b);
      QCOMPARE(b->n, ref.n_gap);
      QVERIFY2(rel(b->dev, ref.dev_gap) < 1e-12, qPrintable(QString::number(ref.m)));
    }
    // AllanTools' own (loose) check: the gapped curve stays near the full one.
    for (const auto& b : rg->points) {
      const DevPoint* a = findM(*ry, b.m);
      QVERIFY(a);
      QVERIFY(std::log(a->dev / b.dev) < 1);
    }
    // Overlapping Hadamard and MDEV skip the gap too (n by counting).
    auto h = deviation(g, InputKind::Integrated, 1.0, listOpts(DevType::OHDEV, {10}, false));
    QVERIFY(h.ok());
    // starts 0 .. 969; invalid: i, i+10, i+20 or i+30 in 400..599 -> 370..599
    QCOMPARE(h->points[0].n, uint64_t(970 - 230));
  }

  // Rate data with gaps against a brute-force definition on frequency
  // averages: terms whose window holds a missing sample are skipped.
  void gapsRate() {
    Noise rng(7);
    std::vector<double> y(3000);
    for (auto& v : y) v = 5.0 + rng.normal();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    y[100] = nan;                                  // a single dropped sample
    for (int i = 1200; i < 1260; ++i) y[i] = nan;  // a reconnect
    y[2999] = nan;                                 // the last one
    Phase p;
    QVERIFY(toPhase(y, InputKind::Rate, 1.0, p).ok());
    QCOMPARE(p.gaps, uint64_t(62));
    QCOMPARE(p.runs.size(), size_t(3));
    QCOMPARE(p.runs[1].first, int64_t(1200));
    QCOMPARE(p.runs[1].last, int64_t(1259));
    QVERIFY(std::isnan(p.x[1201]));  // inside the reconnect
    QVERIFY(std::isfinite(p.x[1200]));
    QVERIFY(std::isfinite(p.x[1260]));
    for (const auto t : {DevType::OADEV, DevType::MDEV}) {
      // (the brute-force MDEV is O(N m^2): up to m = 128)
      auto r = deviation(p, t == DevType::OADEV ? opts(t, TauSpec::Octave)
                                                : listOpts(t, {1, 2, 4, 8, 16, 32, 64, 128}));
      QVERIFY(r.ok());
      QCOMPARE(r->gaps, uint64_t(62));
      QVERIFY(r->points.size() >= 8);
      for (const auto& pt : r->points) {
        const Brute b = bruteRate(y, pt.m, t);
        QCOMPARE(pt.n, b.n);
        QVERIFY2(rel(pt.dev, b.dev) < 1e-10, qPrintable(QString("m %1").arg(pt.m)));
      }
    }
    // Joining the pieces would give a different answer: the gap is not ignored.
    std::vector<double> joined;
    for (double v : y) {
      if (std::isfinite(v)) joined.push_back(v);
    }
    auto a = deviation(y, InputKind::Rate, 1.0, opts(DevType::OADEV, TauSpec::Octave));
    auto j = deviation(joined, InputKind::Rate, 1.0, opts(DevType::OADEV, TauSpec::Octave));
    QVERIFY(a.ok() && j.ok());
    QVERIFY(a->points[4].n != j->points[4].n);
    // Increments with the same gaps: identical numbers.
    std::vector<double> inc(y.size());
    for (size_t i = 0; i < y.size(); ++i) inc[i] = y[i] * 0.5;
    auto ri = deviation(inc, InputKind::Increments, 0.5, opts(DevType::OADEV, TauSpec::Octave));
    auto rr = deviation(y, InputKind::Rate, 0.5, opts(DevType::OADEV, TauSpec::Octave));
    QVERIFY(ri.ok() && rr.ok());
    QCOMPARE(ri->points.size(), rr->points.size());
    for (size_t k = 0; k < rr->points.size(); ++k) {
      QCOMPARE(ri->points[k].n, rr->points[k].n);
      QVERIFY(rel(ri->points[k].dev, rr->points[k].dev) < 1e-12);
    }
  }

  // The same signal as rate (with a large MEMS-like bias), as its integral
  // and as per-sample increments gives the same deviations, every type.
  void inputKindsEquivalent() {
    Noise rng(11);
    const double tau0 = 1.0 / 125;
    std::vector<double> rate(20000), integ{0.0}, inc(20000);
    double walk = 0;
    for (size_t i = 0; i < rate.size(); ++i) {
      walk += 1e-4 * rng.normal();
      rate[i] = 0.3 + 0.01 * rng.normal() + walk;  // bias >> noise
      inc[i] = rate[i] * tau0;
      integ.push_back(integ.back() + inc[i]);
    }
    for (const auto t : {DevType::OADEV, DevType::ADEV, DevType::MDEV, DevType::OHDEV}) {
      auto a = deviation(rate, InputKind::Rate, tau0, opts(t, TauSpec::Octave));
      auto b = deviation(integ, InputKind::Integrated, tau0, opts(t, TauSpec::Octave));
      auto c = deviation(inc, InputKind::Increments, tau0, opts(t, TauSpec::Octave));
      QVERIFY(a.ok() && b.ok() && c.ok());
      QCOMPARE(a->samples, uint64_t(20000));
      QCOMPARE(b->samples, uint64_t(20000));
      QCOMPARE(c->samples, uint64_t(20000));
      QCOMPARE(a->points.size(), b->points.size());
      QCOMPARE(a->points.size(), c->points.size());
      QCOMPARE(a->points.back().m, int64_t(t == DevType::ADEV ? 2048 : 4096));
      for (size_t k = 0; k < a->points.size(); ++k) {
        QCOMPARE(a->points[k].n, b->points[k].n);
        QCOMPARE(a->points[k].tau_s, a->points[k].m * tau0);
        QVERIFY2(rel(b->points[k].dev, a->points[k].dev) < 1e-9,
                 qPrintable(QString("m %1").arg(a->points[k].m)));
        QVERIFY(rel(c->points[k].dev, a->points[k].dev) < 1e-10);
      }
    }
  }

  void tauSets() {
    auto f = [](TauSpec s, uint64_t n, DevType t = DevType::OADEV, double tau0 = 1.0) {
      auto r = averagingFactors(s, n, tau0, t);
      return r.ok() ? *r : std::vector<int64_t>{-1};
    };
    TauSpec s;
    s.kind = TauSpec::Octave;
    QCOMPARE(f(s, 1000), (std::vector<int64_t>{1, 2, 4, 8, 16, 32, 64, 128}));  // <= 250
    s.kind = TauSpec::Decade;
    QCOMPARE(f(s, 1000), (std::vector<int64_t>{1, 2, 4, 10, 20, 40, 100, 200}));
    QCOMPARE(f(s, 1000, DevType::ADEV), (std::vector<int64_t>{1, 2, 4, 10, 20, 40, 100, 200}));
    s.kind = TauSpec::LogN;
    s.per_decade = 4;  // 10^(k/4): 1 1.78 3.16 5.62 10 17.8 31.6 56.2 100 ...
    QCOMPARE(f(s, 1000), (std::vector<int64_t>{1, 2, 3, 6, 10, 18, 32, 56, 100, 178}));
    s.per_decade = 10;  // 1 1.26 1.58 2.0 2.5 3.2 4.0 5.0 6.3 7.9 10 -> unique
    QCOMPARE(f(s, 40), (std::vector<int64_t>{1, 2, 3, 4, 5, 6, 8, 10}));
    s.kind = TauSpec::All;
    QCOMPARE(f(s, 20), (std::vector<int64_t>{1, 2, 3, 4, 5}));
    s.kind = TauSpec::List;
    s.list_s = {0.5, 0.26, 0.1, 0.04, 0.26, 2.0, 100.0};  // tau0 = 0.1 s
    QCOMPARE(f(s, 100, DevType::OADEV, 0.1), (std::vector<int64_t>{1, 3, 5, 20}));
    s.stable32_limit = false;
    QCOMPARE(f(s, 100, DevType::OADEV, 0.1), (std::vector<int64_t>{1, 3, 5, 20}));
    s.list_s = {100.0};
    QCOMPARE(f(s, 10000, DevType::OADEV, 0.1), (std::vector<int64_t>{1000}));
    // Errors.
    s.list_s = {1.0, std::nan("")};
    auto bad = averagingFactors(s, 100, 1.0, DevType::OADEV);
    QVERIFY(!bad.ok());
    QCOMPARE(QString::fromStdString(bad.error().message),
             QString("allan: tau list entry 2 is not a finite number, expected a tau in seconds"));
    s.kind = TauSpec::LogN;
    s.per_decade = 0;
    QVERIFY(!averagingFactors(s, 100, 1.0, DevType::OADEV).ok());
    s.kind = TauSpec::Octave;
    QVERIFY(!averagingFactors(s, 100, 0.0, DevType::OADEV).ok());
    QVERIFY(!averagingFactors(s, 100, std::nan(""), DevType::OADEV).ok());
  }

  // Stable32's stop ratios and, without them, the last m with one term.
  void stopRatios() {
    QCOMPARE(stopRatio(DevType::OADEV), 4);
    QCOMPARE(stopRatio(DevType::ADEV), 5);
    QCOMPARE(stopRatio(DevType::MDEV), 4);
    QCOMPARE(stopRatio(DevType::OHDEV), 4);
    TauSpec all;
    all.kind = TauSpec::All;
    // OCXO record: 19982 samples; Stable32's all-tau tables end at m = 4929
    // (OADEV) and 3932 (ADEV), below the limits 4995 and 3996.
    QCOMPARE(averagingFactors(all, 19982, 1.0, DevType::OADEV)->back(), int64_t(4995));
    QCOMPARE(averagingFactors(all, 19982, 1.0, DevType::ADEV)->back(), int64_t(3996));
    QCOMPARE(averagingFactors(all, 19982, 1.0, DevType::MDEV)->back(), int64_t(4995));
    QCOMPARE(averagingFactors(all, 19982, 1.0, DevType::OHDEV)->back(), int64_t(4995));
    all.stable32_limit = false;
    QCOMPARE(averagingFactors(all, 1000, 1.0, DevType::OADEV)->back(), int64_t(500));
    QCOMPARE(averagingFactors(all, 1000, 1.0, DevType::ADEV)->back(), int64_t(500));
    QCOMPARE(averagingFactors(all, 1000, 1.0, DevType::MDEV)->back(), int64_t(333));
    QCOMPARE(averagingFactors(all, 1000, 1.0, DevType::OHDEV)->back(), int64_t(333));
    // ... and their last points have termStarts terms: 1001 - 2m, floor(1000/m) - 1,
    // 1001 - 3m + 1, 1001 - 3m.
    std::vector<double> y(1000);
    Noise rng(3);
    for (auto& v : y) v = rng.normal();
    for (const auto t : {DevType::OADEV, DevType::ADEV, DevType::MDEV, DevType::OHDEV}) {
      DeviationOptions o = opts(t, TauSpec::All, false);
      auto r = deviation(y, InputKind::Rate, 1.0, o);
      QVERIFY(r.ok());
      const uint64_t want = t == DevType::MDEV ? 3 : (t == DevType::OHDEV ? 2 : 1);
      QCOMPARE(r->points.back().n, want);
      QVERIFY(r->points.back().dev > 0);
    }
    // Octave on 21.6 M samples (48 h at 125 Hz): 2^22 is the last (<= N/4).
    TauSpec oct;
    QCOMPARE(averagingFactors(oct, 21600000, 0.008, DevType::OADEV)->size(), size_t(23));
  }

  // All channels on all cores equals channel by channel; a bad channel does
  // not spoil the others.
  void computeManyMatchesSingle() {
    Noise rng(5);
    std::vector<std::vector<double>> data(5, std::vector<double>(5000));
    for (auto& ch : data) {
      for (auto& v : ch) v = rng.normal();
    }
    data[2].resize(1);  // too short for any tau
    data[3][17] = std::nan("");
    std::vector<std::span<const double>> spans(data.begin(), data.end());
    for (const auto t : {DevType::OADEV, DevType::MDEV}) {
      const DeviationOptions o = opts(t, TauSpec::Decade);
      for (const unsigned threads : {0u, 1u, 3u}) {
        auto many = computeMany(spans, InputKind::Rate, 0.01, o, threads);
        QCOMPARE(many.size(), size_t(5));
        for (size_t c = 0; c < 5; ++c) {
          auto one = deviation(data[c], InputKind::Rate, 0.01, o);
          QVERIFY(one.ok());
          QCOMPARE(many[c].samples, one->samples);
          QCOMPARE(many[c].gaps, one->gaps);
          QCOMPARE(many[c].points.size(), one->points.size());
          for (size_t k = 0; k < one->points.size(); ++k) {
            QCOMPARE(many[c].points[k].dev, one->points[k].dev);
            QCOMPARE(many[c].points[k].n, one->points[k].n);
          }
        }
        QVERIFY(many[2].points.empty());
        QCOMPARE(many[3].gaps, uint64_t(1));
      }
    }
    // With confidence on, the bounds bracket the deviation (Confidence.h).
    DeviationOptions o = opts(DevType::OADEV, TauSpec::Octave);
    o.confidence = 0.683;
    auto many = computeMany(spans, InputKind::Rate, 0.01, o);
    QVERIFY(!many[0].points.empty());
    for (const auto& p : many[0].points) {
      QVERIFY(p.edf > 0);
      QVERIFY(p.lo < p.dev && p.dev < p.hi);
    }
  }

  // The inner loop against the textbook expression, odd lengths and offsets.
  void kernel() {
    Noise rng(9);
    std::vector<double> x(500);
    for (auto& v : x) v = 1e3 + rng.normal();
    for (const int order : {2, 3}) {
      for (const int64_t m : {1, 3, 17}) {
        for (const int64_t i0 : {0, 5}) {
          for (const int64_t len : {0, 1, 7, 8, 9, 31, 200}) {
            double want = 0;
            for (int64_t i = i0; i < i0 + len; ++i) {
              const double d = order == 2 ? x[i + 2 * m] - 2 * x[i + m] + x[i]
                                          : x[i + 3 * m] - 3 * x[i + 2 * m] + 3 * x[i + m] - x[i];
              want += d * d;
            }
            const double got = detail::sumSquaredDifferences(x.data(), m, i0, i0 + len, order);
            QVERIFY(std::abs(got - want) <= 1e-9 * (want + 1e-300));
          }
        }
      }
    }
  }

  // The fused pass's multi-factor kernel gives each factor the single-factor
  // kernel's sum bit for bit (the CLI prints the shortest round trip of every
  // deviation): every length 0..300 (all tail lengths), offsets, both orders.
  void multiKernelEqualsSingle() {
    Noise rng(11);
    // Mixed signs and magnitudes, so that every subtraction rounds.
    std::vector<double> x(2600);
    for (auto& v : x) v = rng.normal() * std::exp(3 * rng.normal());
    int compared = 0;
    for (const int order : {2, 3}) {
      for (const int count : {2, 4}) {
        const int64_t sets[3][4] = {{1, 2, 4, 8}, {3, 17, 40, 100}, {64, 5, 128, 1}};
        for (const auto& m : sets) {
          for (const int64_t i0 : {0, 3, 8}) {
            for (int64_t len = 0; len <= 300; ++len) {
              double got[4] = {-1, -1, -1, -1};
              detail::sumSquaredDifferencesMulti(x.data(), m, count, i0, i0 + len, order, got);
              for (int q = 0; q < count; ++q) {
                const double want = detail::sumSquaredDifferences(x.data(), m[q], i0, i0 + len, order);
                if (std::memcmp(&got[q], &want, sizeof want) != 0)
                  QFAIL(qPrintable(QString("order %1 m %2 i0 %3 len %4: %5 vs %6")
                                       .arg(order).arg(m[q]).arg(i0).arg(len)
                                       .arg(got[q], 0, 'g', 17).arg(want, 0, 'g', 17)));
                ++compared;
              }
            }
          }
        }
      }
    }
    QCOMPARE(compared, 2 * (2 + 4) * 3 * 3 * 301);
    // The octave kernels (streams shared; AVX-512 only) against the single one.
    compared = 0;
    for (const int count : {2, 3, 4, 5, 6, 7, 8}) {
      for (const int64_t m0 : {1, 3, 8}) {
        for (const int64_t i0 : {0, 5, 16}) {
          for (int64_t len = 0; len <= 300; ++len) {
            double got[8];
            std::fill(got, got + 8, -1.0);
            if (!detail::sumSquaredDifferencesOctave(x.data(), m0, count, i0, i0 + len, got))
              QSKIP("no AVX-512 octave kernel on this CPU or build");
            for (int q = 0; q < count; ++q) {
              const double want = detail::sumSquaredDifferences(x.data(), m0 << q, i0, i0 + len, 2);
              if (std::memcmp(&got[q], &want, sizeof want) != 0)
                QFAIL(qPrintable(QString("octave count %1 m0 %2 q %3 i0 %4 len %5: %6 vs %7")
                                     .arg(count).arg(m0).arg(q).arg(i0).arg(len)
                                     .arg(got[q], 0, 'g', 17).arg(want, 0, 'g', 17)));
              ++compared;
            }
          }
        }
      }
    }
    QCOMPARE(compared, (2 + 3 + 4 + 5 + 6 + 7 + 8) * 3 * 3 * 301);
  }

  // Factors beyond the block order's reach (m > 32768) are summed in residue
  // order (blocks r, r + S, ...) and, on two threads, shared out by residue;
  // each factor's sum must still be its pieces (valid term starts within
  // each block of 1024, block by block, segment by segment) added in block
  // order, as for the nearer factors: bit for bit what the CLI prints. The
  // reference here walks the blocks itself, with the single-factor kernel.
  void farFactorsInBlockOrder() {
    Noise rng(21);
    const size_t N = 600000;  // octave factors up to 131072: two far ones
    std::vector<double> x(N);
    double walk = 1e4;  // a large offset, so that every subtraction rounds
    for (auto& v : x) v = (walk += rng.normal());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    x[100000] = nan;                                     // one missing point
    for (size_t i = 250000; i < 250700; ++i) x[i] = nan;  // a run
    x[N - 1] = nan;
    constexpr int64_t kBlock = 1024;
    for (const auto t : {DevType::OADEV, DevType::OHDEV}) {
      const int order = t == DevType::OADEV ? 2 : 3;
      const auto ms = averagingFactors(TauSpec{}, N - 1, 1.0, t);
      QVERIFY(ms.ok());
      QVERIFY(ms->back() > 65536);
      // Valid term starts of each factor as segments; the grid of blocks
      // from the first valid start of any factor to the last.
      std::vector<std::vector<std::pair<int64_t, int64_t>>> segs(ms->size());
      int64_t begin = std::numeric_limits<int64_t>::max(), end = 0;
      for (size_t l = 0; l < ms->size(); ++l) {
        const int64_t m = (*ms)[l];
        for (int64_t i = 0; i + order * m < static_cast<int64_t>(N); ++i) {
          bool ok = true;
          for (int k = 0; k <= order; ++k) ok = ok && std::isfinite(x[i + k * m]);
          if (!ok) continue;
          if (!segs[l].empty() && segs[l].back().second == i) {
            ++segs[l].back().second;
          } else {
            segs[l].push_back({i, i + 1});
          }
        }
        begin = std::min(begin, segs[l].front().first);
        end = std::max(end, segs[l].back().second);
      }
      std::vector<double> want(ms->size());
      for (size_t l = 0; l < ms->size(); ++l) {
        const int64_t m = (*ms)[l];
        double sum = 0;
        uint64_t n = 0;
        for (int64_t i0 = begin; i0 < end; i0 += kBlock) {
          const int64_t i1 = std::min(end, i0 + kBlock);
          for (const auto& [s, e] : segs[l]) {
            const int64_t lo = std::max(s, i0), hi = std::min(e, i1);
            if (lo < hi) sum += detail::sumSquaredDifferences(x.data(), m, lo, hi, order);
          }
        }
        for (const auto& [s, e] : segs[l]) n += static_cast<uint64_t>(e - s);
        const double tau = static_cast<double>(m);
        want[l] = std::sqrt(sum / ((order == 2 ? 2.0 : 6.0) * tau * tau * static_cast<double>(n)));
      }
      auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
      // One thread (the fused pass), then two (the far factors' residues
      // taken by either thread as it gets to them), three, and from the
      // samples with a phase per thread.
      DeviationOptions o = opts(t, TauSpec::Octave);
      for (const unsigned threads : {1u, 2u, 3u}) {
        for (const double confidence : {0.0, 0.683}) {
          o.threads = threads;
          o.confidence = confidence;
          auto r = deviation(x, InputKind::Integrated, 1.0, o);
          QVERIFY(r.ok());
          QCOMPARE(r->points.size(), ms->size());
          for (size_t l = 0; l < ms->size(); ++l)
            QVERIFY2(same(r->points[l].dev, want[l]),
                     qPrintable(QString("type %1 threads %2 m %3: %4 vs %5")
                                    .arg(int(t)).arg(threads).arg(r->points[l].m)
                                    .arg(r->points[l].dev, 0, 'g', 17).arg(want[l], 0, 'g', 17)));
        }
      }
      // Rate input (the increments of x): its phase is x less the mean
      // slope, built on each of two threads; the same on one thread.
      std::vector<double> rate(N - 1);
      for (size_t i = 0; i + 1 < N; ++i) rate[i] = x[i + 1] - x[i];
      o.confidence = 0.683;
      o.threads = 1;
      Phase p1, p2;
      auto r1 = deviation(rate, InputKind::Rate, 1.0, o, p1);
      o.threads = 2;
      auto r2 = deviation(rate, InputKind::Rate, 1.0, o, p2);
      QVERIFY(r1.ok() && r2.ok());
      QCOMPARE(r2->points.size(), r1->points.size());
      for (size_t l = 0; l < r1->points.size(); ++l) {
        QVERIFY(same(r1->points[l].dev, r2->points[l].dev));
        QCOMPARE(r1->points[l].n, r2->points[l].n);
      }
    }
  }

  void badInput() {
    const std::vector<double> none;
    auto r = deviation(none, InputKind::Rate, 1.0, DeviationOptions{});
    QVERIFY(!r.ok());
    QCOMPARE(QString::fromStdString(r.error().message),
             QString("allan: 0 samples, expected at least 1"));
    const std::vector<double> one{1.0};
    r = deviation(one, InputKind::Integrated, 1.0, DeviationOptions{});
    QVERIFY(!r.ok());
    QCOMPARE(QString::fromStdString(r.error().message),
             QString("allan: 1 phase points, expected at least 2"));
    const std::vector<double> nans(10, std::nan(""));
    r = deviation(nans, InputKind::Rate, 1.0, DeviationOptions{});
    QVERIFY(!r.ok());
    QCOMPARE(QString::fromStdString(r.error().message),
             QString("allan: no finite value in 10 samples"));
    r = deviation(one, InputKind::Rate, -1.0, DeviationOptions{});
    QVERIFY(!r.ok());
    QVERIFY(
        QString::fromStdString(r.error().message).startsWith("allan: sample interval tau0 = -1"));
    // Too short for any tau: a valid, empty result.
    r = deviation(std::vector<double>{1.0, 2.0}, InputKind::Rate, 1.0, DeviationOptions{});
    QVERIFY(r.ok());
    QVERIFY(r->points.empty());
    QCOMPARE(r->samples, uint64_t(2));
    // Infinities count as gaps.
    std::vector<double> y(100, 1.0);
    for (size_t i = 0; i < y.size(); ++i) y[i] += (i % 3) * 0.1;
    y[50] = std::numeric_limits<double>::infinity();
    r = deviation(y, InputKind::Rate, 1.0, opts(DevType::OADEV, TauSpec::Octave));
    QVERIFY(r.ok());
    QCOMPARE(r->gaps, uint64_t(1));
    QCOMPARE(r->points[0].n, uint64_t(99 - 2));
    for (const auto& p : r->points) QVERIFY(std::isfinite(p.dev));
  }

 private:
  void checkTable(const std::vector<double>& data, double tau0, int type, const std::string& path,
                  double tol, TauSpec::Kind kind = TauSpec::List, InputKind input = InputKind::Rate,
                  int64_t loose_m = 0, double loose_tol = 0) {
    const auto rows = readStable32(path);
    QVERIFY2(rows.size() >= 10, path.c_str());
    std::vector<double> taus;
    for (const auto& row : rows) taus.push_back(row.tau);
    Phase p;
    QVERIFY(toPhase(data, input, tau0, p).ok());
    DeviationOptions o = listOpts(type == 4 ? DevType::OHDEV : DevType(type), taus);
    o.taus.kind = kind;
    auto r = type == 4 ? detail::hadamardNonOverlapping(p, o.taus) : deviation(p, o);
    QVERIFY(r.ok());
    QCOMPARE(r->points.size(), rows.size());
    double worst = 0;
    for (size_t k = 0; k < rows.size(); ++k) {
      const DevPoint& pt = r->points[k];
      QCOMPARE(pt.m, rows[k].m);
      QVERIFY2(rel(pt.tau_s, rows[k].tau) < 1e-4, qPrintable(QString::number(pt.tau_s)));
      QVERIFY2(pt.n == rows[k].n,
               qPrintable(QString("m %1: n %2, Stable32 %3").arg(pt.m).arg(pt.n).arg(rows[k].n)));
      worst = std::max(worst, rel(pt.dev, rows[k].dev));
      QVERIFY2(
          rel(pt.dev, rows[k].dev) < (pt.m == loose_m ? loose_tol : tol),
          qPrintable(
              QString("m %1: %2, Stable32 %3").arg(pt.m).arg(pt.dev, 0, 'g', 8).arg(rows[k].dev)));
    }
    qDebug("%s: %zu taus, worst relative deviation %.2e", path.substr(path.rfind('/') + 1).c_str(),
           rows.size(), worst);
  }
};

QTEST_APPLESS_MAIN(TestDeviation)
#include "TestDeviation.moc"
