// SPDX-License-Identifier: GPL-3.0-or-later
// Confidence intervals of the Allan engine: chi-squared quantiles, the
// Greenhall & Riley edf, lag-1 autocorrelation noise identification and the
// chi-squared bounds, against known quantiles and the Stable32 result tables
// of AllanTools' test suite (tests/data/allan-reference, see its README).
#include <QTest>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifdef RIMU_HAVE_ZLIB
#include <zlib.h>
#endif

#include "allan/Confidence.h"
#include "allan/Deviation.h"

using namespace rimu::allan;

namespace {

const std::string kRef = std::string(RIMU_TEST_DATA) + "/allan-reference/";

struct S32Row {
  int64_t m = 0;
  double tau = 0;
  uint64_t n = 0;
  int alpha = 0;
  double lo = 0, dev = 0, hi = 0;
};

std::vector<S32Row> readTable(const std::string& path) {
  std::vector<S32Row> rows;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    S32Row r;
    if (s >> r.m >> r.tau >> r.n >> r.alpha >> r.lo >> r.dev >> r.hi) rows.push_back(r);
  }
  return rows;
}

std::vector<double> readColumn(const std::string& path) {
  std::vector<double> v;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    v.push_back(std::strtod(line.c_str(), nullptr));
  }
  return v;
}

// OCXO: absolute frequency in Hz -> fractional (f - 1e7) / 1e7 (README) ->
// phase in s with tau0 = 1 s, x[0] = 0 (19 983 points).
std::vector<double> ocxoPhase() {
  const std::vector<double> f = readColumn(kRef + "ocxo/ocxo_frequency.txt");
  std::vector<double> x;
  x.reserve(f.size() + 1);
  x.push_back(0);
  for (double v : f) x.push_back(x.back() + (v - 1e7) / 1e7);
  return x;
}

std::vector<double> gpsPhase() {
  std::vector<double> x;
#ifdef RIMU_HAVE_ZLIB
  gzFile g = gzopen((kRef + "gps/gps_1pps_phase_data.txt.gz").c_str(), "rb");
  if (!g) return x;
  char buf[256];
  while (gzgets(g, buf, sizeof buf)) {
    if (buf[0] == '#' || buf[0] == '\n') continue;
    x.push_back(std::strtod(buf, nullptr));
  }
  gzclose(g);
#endif
  return x;
}

struct TableSpec {
  const char* file;
  DevType type;
  int64_t n_phase;  // record length in phase points
};

// Every Stable32 table with bounds. TDEV = tau/sqrt(3) MDEV has the MDEV edf
// (SP1065's TDEV definition), so its bounds are checked as MDEV's.
const TableSpec kTables[] = {
    {"ocxo/adev_octave.txt", DevType::ADEV, 19983},
    {"ocxo/oadev_octave.txt", DevType::OADEV, 19983},
    {"ocxo/mdev_octave.txt", DevType::MDEV, 19983},
    {"ocxo/tdev_octave.txt", DevType::MDEV, 19983},
    {"ocxo/ohdev_octave.txt", DevType::OHDEV, 19983},
    {"pink_frequency/s32_oadev_octave.txt", DevType::OADEV, 10001},
    {"gps/stable32_ADEV_decade.txt", DevType::ADEV, 241218},
    {"gps/stable32_OADEV_octave.txt", DevType::OADEV, 241218},
    {"gps/stable32_MDEV_octave.txt", DevType::MDEV, 241218},
    {"gps/stable32_TDEV_octave.txt", DevType::MDEV, 241218},
    {"gps/stable32_OHDEV_octave.txt", DevType::OHDEV, 241218},
};

DevResult resultFromTable(const std::vector<S32Row>& rows, DevType type, int64_t n_phase,
                          std::vector<int>* alphas) {
  DevResult r;
  r.type = type;
  r.tau0_s = 1;
  r.samples = static_cast<uint64_t>(n_phase - 1);
  for (const S32Row& row : rows) {
    DevPoint p;
    p.tau_s = row.tau;
    p.m = row.m;
    p.dev = row.dev;
    p.n = row.n;
    r.points.push_back(p);
    alphas->push_back(row.alpha);
  }
  return r;
}

double rel(double a, double b) { return std::abs(a / b - 1.0); }

// Deterministic Gaussian noise (mt19937_64 is specified bit-exactly; the
// Box-Muller transform keeps the stream identical across standard libraries).
std::vector<double> gaussian(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> v(n);
  for (size_t i = 0; i < n; i += 2) {
    const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double rr = std::sqrt(-2.0 * std::log(u1));
    v[i] = rr * std::cos(2 * 3.14159265358979323846 * u2);
    if (i + 1 < n) v[i + 1] = rr * std::sin(2 * 3.14159265358979323846 * u2);
  }
  return v;
}

// Phase of a pure power-law noise: alpha 2 white PM (x white), 0 white FM
// (x = cumulative sum of white y), -2 random-walk FM (y a random walk).
std::vector<double> powerLawPhase(int alpha, size_t n, uint64_t seed) {
  const std::vector<double> w = gaussian(n, seed);
  std::vector<double> x(n);
  if (alpha == 2) return w;
  double y = 0, acc = 0;
  for (size_t i = 0; i < n; ++i) {
    if (alpha == 0)
      y = w[i];
    else
      y += w[i];
    x[i] = acc;
    acc += y;
  }
  return x;
}

}  // namespace

class TestConfidence : public QObject {
  Q_OBJECT
 private slots:
  void chi2BoundsBadInput() {
    double lo = 0, hi = 0;
    chi2Bounds(1.0, std::numeric_limits<double>::quiet_NaN(), 0.683, &lo, &hi);
    QVERIFY(std::isnan(lo) && std::isnan(hi));
    chi2Bounds(1.0, 10, 1.5, &lo, &hi);
    QVERIFY(std::isnan(lo) && std::isnan(hi));
    chi2Bounds(2.0, 10, 0.683, &lo, &hi);
    QVERIFY(lo < 2.0 && hi > 2.0);
  }

  // ------------------------------------------------------------- edf -----
  void edfRejectsInvalid() {
    QVERIFY(std::isnan(edfGreenhall(-3, 2, 4, 1000, true, false)));  // alpha + 2d <= 1
    QVERIFY(std::isnan(edfGreenhall(-1, 1, 4, 1000, true, false)));
    QVERIFY(std::isnan(edfGreenhall(3, 2, 4, 1000, true, false)));
    QVERIFY(std::isnan(edfGreenhall(0, 2, 0, 1000, true, false)));
    QVERIFY(std::isnan(edfGreenhall(0, 4, 4, 1000, true, false)));
    QVERIFY(std::isnan(edfGreenhall(0, 2, 10, 20, true, false)));  // N < 2m + 2: no term
    QVERIFY(edfGreenhall(0, 2, 10, 21, true, false) > 0);          // one term
    QVERIFY(edfGreenhall(-4, 3, 4, 1000, true, false) > 0);
  }

  void edfCaseBoundariesAreContinuous() {
    // The algorithm switches from the exact BasicSum (J <= 100) to Greenhall's
    // large-r Tables 1-3 where (d+1) m crosses 100 (overlapping estimators).
    // The two sides must agree to the tables' precision: this checks the
    // transcription of every table entry used.
    int checked = 0;
    for (int d = 2; d <= 3; ++d) {
      const int64_t m_lo = 100 / (d + 1);  // J = (d+1) m <= 100
      const int64_t m_hi = m_lo + 1;
      for (int alpha = 2; alpha + 2 * d > 1; --alpha) {
        for (bool modified : {false, true}) {
          if (modified && d == 3) continue;
          if (alpha == 2 && !modified) continue;  // closed form, no table
          const int64_t N = 200000;
          const double e_lo = edfGreenhall(alpha, d, m_lo, N, true, modified);
          const double e_hi = edfGreenhall(alpha, d, m_hi, N, true, modified);
          // edf ~ r / a0 scales like 1/m between the neighbours.
          const double ratio =
              (e_hi * static_cast<double>(m_hi)) / (e_lo * static_cast<double>(m_lo));
          qInfo("alpha %+d d %d modified %d: edf*m %.1f (BasicSum, m %lld) vs %.1f (table, m %lld)",
                alpha, d, int(modified), e_lo * double(m_lo), (long long)m_lo, e_hi * double(m_hi),
                (long long)m_hi);
          // Measured: within 0.2 % except the unmodified alpha = 0 (3 %, 4.3 %)
          // and alpha = 1 (1 %, 1.3 %) rows, whose BasicSum side still carries
          // the O(1/m) effect of the F = m filter.
          const double tol = (!modified && alpha >= 0) ? 0.05 : 0.005;
          QVERIFY2(std::abs(ratio - 1) < tol, qPrintable(QString("alpha %1 d %2 mod %3: %4 -> %5")
                                                             .arg(alpha)
                                                             .arg(d)
                                                             .arg(modified)
                                                             .arg(e_lo)
                                                             .arg(e_hi)));
          ++checked;
        }
      }
    }
    QCOMPARE(checked, 5 * 2 - 1 + 7 - 1);
  }

  void edfAgreesWithSimpleFormulas() {
    // SP1065 Table 5 (approximations for OADEV) vs the Greenhall algorithm,
    // N = 10001 phase points. Measured agreement, asserted loosely.
    const int64_t N = 10001;
    struct C {
      int alpha;
      int64_t m;
      double tol;
    } cases[] = {// Measured: 2.8 %, 17 % (m = 1: Greenhall's unmodified filter
                 // F = m averages the phase over tau0, the Table 5 white-FM
                 // formula counts point samples), 7.5 %, 0.14 %, 6.8 %, 4.8 %,
                 // 7.4 %, 6.1 %.
                 {2, 10, 0.04},  {0, 1, 0.20},    {0, 10, 0.09},  {0, 100, 0.01},
                 {-1, 10, 0.08}, {-1, 100, 0.06}, {-2, 10, 0.09}, {-2, 100, 0.07}};
    for (const C& c : cases) {
      const double g = edfGreenhall(c.alpha, 2, c.m, N, true, false);
      const double s = edfSimple(c.alpha, c.m, N);
      qInfo("alpha %+d m %4lld: Greenhall edf %.2f, SP1065 Table 5 %.2f", c.alpha,
            static_cast<long long>(c.m), g, s);
      QVERIFY2(rel(g, s) < c.tol, qPrintable(QString("%1 vs %2").arg(g).arg(s)));
    }
    QVERIFY(std::isnan(edfSimple(3, 4, 100)));
  }

  void edfWhitePmClosedForm() {
    // Case 4 (alpha = 2, unmodified): 1/edf = (1/M)(C(4d,2d)/C(2d,d)^2 - d/(2r))
    // for r > d ([GR2003]); a0 = 35/18 (d = 2), 231/100 (d = 3) as in Table 2.
    const int64_t N = 5000, m = 8;
    const double M = static_cast<double>(N - 2 * m), r = M / static_cast<double>(m);
    QVERIFY(rel(edfGreenhall(2, 2, m, N, true, false), 1.0 / ((35.0 / 18 - 1.0 / r) / M)) < 1e-12);
    const double M3 = static_cast<double>(N - 3 * m), r3 = M3 / static_cast<double>(m);
    QVERIFY(rel(edfGreenhall(2, 3, m, N, true, false), 1.0 / ((231.0 / 100 - 1.5 / r3) / M3)) <
            1e-12);
    // Few terms (r <= d): only lags k < r contribute; M = 2 terms at m = 8
    // overlapping means r = 1/4: the two terms are correlated only through
    // lag 0, so edf = M / (1 + 0) = 2.
    QVERIFY(rel(edfGreenhall(2, 2, 8, 2 * 8 + 2, true, false), 2.0) < 1e-12);
  }

  void termsToPhasePoints() {
    // Stable32's "#" column is Greenhall's M; edfPhasePointsForTerms inverts it.
    for (const TableSpec& t : kTables) {
      const std::vector<S32Row> rows = readTable(kRef + t.file);
      QVERIFY2(!rows.empty(), t.file);
      const bool ov = t.type != DevType::ADEV, mod = t.type == DevType::MDEV;
      const int d = t.type == DevType::OHDEV ? 3 : 2;
      for (const S32Row& row : rows) {
        const int64_t N = edfPhasePointsForTerms(row.n, d, row.m, ov, mod);
        if (ov)
          QCOMPARE(N, t.n_phase);
        else
          QVERIFY(N <= t.n_phase && t.n_phase - N < row.m);
      }
    }
    QCOMPARE(edfPhasePointsForTerms(0, 2, 4, true, false), int64_t(0));
  }

  // ------------------------------------------ bounds vs Stable32 tables --
  void boundsMatchStable32() {
    int rows_checked = 0, rows_20 = 0;
    double worst = 0, worst_20 = 0, worst_big = 0, worst_big_emulated = 0;
    for (const TableSpec& t : kTables) {
      const std::vector<S32Row> rows = readTable(kRef + t.file);
      QVERIFY2(rows.size() >= 12, t.file);
      std::vector<int> alphas;
      DevResult r = resultFromTable(rows, t.type, t.n_phase, &alphas);
      fillConfidenceWithAlpha(r, alphas, 0.683);
      QCOMPARE(r.confidence, 0.683);
      for (size_t i = 0; i < rows.size(); ++i) {
        const DevPoint& p = r.points[i];
        QCOMPARE(p.alpha, rows[i].alpha);
        QVERIFY(p.edf > 0);
        const double e = std::max(rel(p.lo, rows[i].lo), rel(p.hi, rows[i].hi));
        worst = std::max(worst, e);
        ++rows_checked;
        const bool enough = static_cast<double>(t.n_phase) / static_cast<double>(p.m) >= 20;
        if (enough) {
          ++rows_20;
          worst_20 = std::max(worst_20, e);
          QVERIFY2(e < 1e-3, qPrintable(QString("%1 m %2: lo %3 (S32 %4) hi %5 (S32 %6) edf %7")
                                            .arg(t.file)
                                            .arg(p.m)
                                            .arg(p.lo)
                                            .arg(rows[i].lo)
                                            .arg(p.hi)
                                            .arg(rows[i].hi)
                                            .arg(p.edf)));
        }
        // Stable32 (1.53, 1.60) evidently evaluates the quantiles for
        // edf > 100 at tail probabilities 0.16 / 0.84 (confidence 0.68)
        // instead of 0.1585 / 0.8415: its intervals there are 0.62 % narrower
        // than the exact ones. Reproducing that confirms the edf itself.
        if (p.edf > 100) {
          double lo = 0, hi = 0;
          chi2Bounds(p.dev, p.edf, 0.68, &lo, &hi);
          worst_big = std::max(worst_big, e);
          worst_big_emulated =
              std::max(worst_big_emulated, std::max(rel(lo, rows[i].lo), rel(hi, rows[i].hi)));
        }
      }
    }
    qInfo(
        "bounds vs Stable32: %d rows (%d with N/m >= 20), worst relative error %.2e (%.2e on "
        "N/m >= 20); rows with edf > 100: %.2e, %.2e with Stable32's 0.16/0.84 quantiles",
        rows_checked, rows_20, worst, worst_20, worst_big, worst_big_emulated);
    QCOMPARE(rows_checked, 12 + 13 + 13 + 13 + 13 + 12 + 15 + 16 + 16 + 16 + 16);
    QVERIFY(worst < 1e-3);  // every row, not only N/m >= 20
    QVERIFY(worst_big_emulated < 0.5 * worst_big);
  }

  void hdevNonOverlappingTable() {
    // HDEV is not a DevType (the engine reports OHDEV); its edf is d = 3
    // non-overlapping: check the Stable32 OCXO and GPS tables directly.
    int n = 0;
    for (auto [file, N] : {std::pair{"ocxo/hdev_octave.txt", int64_t(19983)},
                           std::pair{"gps/stable32_HDEV_octave.txt", int64_t(241218)}}) {
      for (const S32Row& row : readTable(kRef + file)) {
        const double edf = edfGreenhall(row.alpha, 3, row.m, N, false, false);
        double lo = 0, hi = 0;
        chi2Bounds(row.dev, edf, 0.683, &lo, &hi);
        QVERIFY2(rel(lo, row.lo) < 1e-3 && rel(hi, row.hi) < 1e-3,
                 qPrintable(QString("%1 m %2").arg(file).arg(row.m)));
        ++n;
      }
    }
    QCOMPARE(n, 12 + 16);
  }

  // ------------------------------------------------ noise identification --
  void noiseIdMatchesStable32() {
    const std::vector<double> ocxo = ocxoPhase();
    QCOMPARE(ocxo.size(), size_t(19983));
    const std::vector<double> gps = gpsPhase();
#ifdef RIMU_HAVE_ZLIB
    QCOMPARE(gps.size(), size_t(241218));
#endif
    struct Src {
      const char* file;
      const std::vector<double>* x;
      bool overlapping;
      int min_lag1_match;  // asserted: rows with >= 30 points that match
      int lag1_rows;
      int min_fallback_match;  // asserted: measured B1 fallback matches
    } srcs[] = {
        // Measured: every octave row with >= 30 points matches; the OCXO
        // all-tau tables differ at m = 113, 463 (and 672, 685 with exactly 30
        // points, where Stable32, working on frequency data, has 29 averages
        // and uses its fallback).
        {"ocxo/adev_octave.txt", &ocxo, false, 10, 10, 0},
        {"ocxo/oadev_octave.txt", &ocxo, true, 10, 10, 1},
        {"ocxo/mdev_octave.txt", &ocxo, true, 10, 10, 1},
        {"ocxo/ohdev_octave.txt", &ocxo, true, 10, 10, 1},
        {"ocxo/hdev_octave.txt", &ocxo, false, 10, 10, 0},
        {"ocxo/stable32_oadev_alltau.txt", &ocxo, true, 165, 169, 51},
        {"ocxo/stable32_adev_alltau.txt", &ocxo, false, 167, 169, 65},
        {"ocxo/stable32_mdev_alltau.txt", &ocxo, true, 165, 169, 52},
        {"gps/stable32_OADEV_octave.txt", &gps, true, 14, 14, 2},
        {"gps/stable32_ADEV_decade.txt", &gps, false, 12, 12, 2},
        {"gps/stable32_MDEV_octave.txt", &gps, true, 14, 14, 2},
        {"gps/stable32_OHDEV_octave.txt", &gps, true, 14, 14, 2},
    };
    int total_rows = 0, total_match = 0, total_fb = 0, total_fb_match = 0;
    for (const Src& s : srcs) {
      if (s.x->empty()) {
        qInfo("%s: skipped (no zlib to read the gzip phase file)", s.file);
        continue;
      }
      int lag1 = 0, lag1_match = 0, fb = 0, fb_match = 0;
      std::string misses;
      for (const S32Row& row : readTable(kRef + s.file)) {
        bool identified = true;
        const int a = identifyNoise(s.x->data(), static_cast<int64_t>(s.x->size()), row.m, 2,
                                    s.overlapping, &identified);
        const int64_t points = (static_cast<int64_t>(s.x->size()) - 1) / row.m + 1;
        // identified exactly when the decimated record holds >= 30 points.
        QCOMPARE(identified, points >= 30);
        if (identified) {
          ++lag1;
          if (a == row.alpha)
            ++lag1_match;
          else
            misses += " m=" + std::to_string(row.m) + ":" + std::to_string(a) + "/" +
                      std::to_string(row.alpha);
        } else {
          ++fb;
          fb_match += a == row.alpha;
        }
      }
      qInfo("%-32s lag-1: %3d of %3d rows give Stable32's alpha%s; B1 fallback: %d of %d", s.file,
            lag1_match, lag1, misses.c_str(), fb_match, fb);
      QCOMPARE(lag1, s.lag1_rows);
      QVERIFY(lag1_match >= s.min_lag1_match);
      QVERIFY(fb_match >= s.min_fallback_match);
      total_rows += lag1;
      total_match += lag1_match;
      total_fb += fb;
      total_fb_match += fb_match;
    }
    qInfo("noise ID: lag-1 %d of %d rows match Stable32, B1 fallback %d of %d", total_match,
          total_rows, total_fb_match, total_fb);
  }

  void noiseIdSyntheticAndGaps() {
    const size_t n = 32768;
    for (int alpha : {2, 0, -2}) {
      std::vector<double> x = powerLawPhase(alpha, n, 1000 + static_cast<uint64_t>(alpha + 2));
      std::vector<double> gappy = x;
      // 12 gaps of 200 points (7 %): NaN phase, as the deviation engine
      // marks missing samples.
      for (int g = 0; g < 12; ++g)
        for (size_t i = 0; i < 200; ++i)
          gappy[1000 + static_cast<size_t>(g) * 2600 + i] = std::nan("");
      for (int64_t m : {1, 4, 16, 64}) {
        bool id = false, id_gap = false;
        const int a = identifyNoise(x.data(), static_cast<int64_t>(n), m, 2, &id);
        const int a_gap = identifyNoise(gappy.data(), static_cast<int64_t>(n), m, 2, &id_gap);
        QVERIFY(id && id_gap);
        QVERIFY2(a == alpha, qPrintable(QString("alpha %1 m %2: %3").arg(alpha).arg(m).arg(a)));
        QVERIFY2(a_gap == alpha,
                 qPrintable(QString("gaps: alpha %1 m %2: %3").arg(alpha).arg(m).arg(a_gap)));
      }
      // Hadamard (d = 3) identifies the same types.
      QCOMPARE(identifyNoise(x.data(), static_cast<int64_t>(n), 8, 3, nullptr), alpha);
    }
    // Too few points: not identified, a B1 value in the valid range.
    const std::vector<double> x = powerLawPhase(0, 300, 7);
    bool id = true;
    const int a = identifyNoise(x.data(), 300, 20, 2, &id);  // 15 points
    QVERIFY(!id);
    QVERIFY(a >= -2 && a <= 2);
    // Garbage in: no crash, not identified.
    QCOMPARE(identifyNoise(nullptr, 100, 1, 2, &id), 0);
    QVERIFY(!id);
    std::vector<double> nan(500, std::nan(""));
    QCOMPARE(identifyNoise(nan.data(), 500, 1, 2, &id), 0);
    QVERIFY(!id);
    std::vector<double> flat(500, 3.0);
    QCOMPARE(identifyNoise(flat.data(), 500, 1, 2, &id), 0);
    QVERIFY(!id);
  }

  // ------------------------------------------------------ fillConfidence --
  void fillConfidenceEndToEnd() {
    // White FM phase, OADEV points with the engine's n = N - 2m; with gaps n
    // counts the valid terms only and the edf N follows n.
    const size_t n = 20001;
    std::vector<double> x = powerLawPhase(0, n, 42);
    for (DevType type : {DevType::OADEV, DevType::ADEV, DevType::MDEV, DevType::OHDEV}) {
      DevResult r;
      r.type = type;
      r.tau0_s = 1;
      r.samples = n - 1;
      const int d = type == DevType::OHDEV ? 3 : 2;
      const bool ov = type != DevType::ADEV, mod = type == DevType::MDEV;
      for (int64_t m : {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096}) {
        DevPoint p;
        p.m = m;
        p.tau_s = static_cast<double>(m);
        p.dev = 1e-3;
        const int64_t N = static_cast<int64_t>(n);
        const int64_t L = (mod ? m : 1) + d * m;
        p.n = static_cast<uint64_t>(ov ? N - L + 1 : (N - L) / m + 1);
        r.points.push_back(p);
      }
      fillConfidence(r, x.data(), static_cast<int64_t>(n));
      QCOMPARE(r.confidence, 0.683);
      int identified = 0;
      for (const DevPoint& p : r.points) {
        const double edf = edfGreenhall(p.alpha, d, p.m, static_cast<int64_t>(n), ov, mod);
        QCOMPARE(p.edf, edf);
        QVERIFY(p.lo < p.dev && p.hi > p.dev);
        identified += p.alpha_identified;
        // White FM is recognised wherever the decimated record is long
        // (>= 300 points); near 30 points the lag-1 estimate scatters.
        if (p.m <= 64) QCOMPARE(p.alpha, 0);
      }
      // Wider intervals at larger tau where the type is stable (m <= 128).
      for (size_t i = 1; i < 8; ++i)
        QVERIFY(r.points[i].hi - r.points[i].lo > r.points[i - 1].hi - r.points[i - 1].lo);
      QCOMPARE(identified, 10);  // m <= 512: >= 30 decimated points of 20001
    }
    // Gaps: the same record with a NaN block; a point with fewer valid terms
    // gets the edf of a gap-free record of N = n + 2m points.
    for (size_t i = 5000; i < 6000; ++i) x[i] = std::nan("");
    DevResult r;
    r.type = DevType::OADEV;
    r.samples = n - 1;
    r.gaps = 1000;
    DevPoint p;
    p.m = 10;
    p.dev = 1.0;
    p.n = 19981 - 1020;  // N - 2m terms minus those touching the gap
    r.points.push_back(p);
    fillConfidence(r, x.data(), static_cast<int64_t>(n), 0.95);
    QCOMPARE(r.confidence, 0.95);
    QVERIFY(r.points[0].alpha_identified);
    QCOMPARE(r.points[0].alpha, 0);
    QCOMPARE(r.points[0].edf, edfGreenhall(0, 2, 10, static_cast<int64_t>(p.n) + 20, true, false));
    QVERIFY(r.points[0].edf < edfGreenhall(0, 2, 10, static_cast<int64_t>(n), true, false));
    // 95 % is wider than 68.3 %.
    double lo68 = 0, hi68 = 0;
    chi2Bounds(1.0, r.points[0].edf, 0.683, &lo68, &hi68);
    QVERIFY(r.points[0].lo < lo68 && r.points[0].hi > hi68);
  }

  void fillConfidenceWithAlphaFallbackN() {
    // n == 0 (not reported): N = samples + 1 - gaps.
    DevResult r;
    r.type = DevType::OADEV;
    r.samples = 999;
    DevPoint p;
    p.m = 4;
    p.dev = 2.0;
    r.points.push_back(p);
    r.points.push_back(p);
    fillConfidenceWithAlpha(r, {-1});
    QCOMPARE(r.points[0].alpha, -1);
    QVERIFY(r.points[0].alpha_identified);
    QCOMPARE(r.points[0].edf, edfGreenhall(-1, 2, 4, 1000, true, false));
    QCOMPARE(r.points[1].alpha, 0);  // beyond the vector: kept
    QCOMPARE(r.points[1].edf, edfGreenhall(0, 2, 4, 1000, true, false));
    // An alpha the estimator cannot take gives no interval (NaN), no crash.
    fillConfidenceWithAlpha(r, {-3, 2});
    QVERIFY(std::isnan(r.points[0].edf) && std::isnan(r.points[0].lo) &&
            std::isnan(r.points[0].hi));
    QVERIFY(r.points[1].edf > 0);
  }

  // identifyNoiseLag1 decides every point the lag-1 method can (the batched
  // records, and through identifyNoise's own path those with gaps or a third
  // difference) and leaves only the B1 fallback (fewer than 30 decimated
  // points, which needs the deviation) to fillConfidence.
  void lag1LeavesOnlyB1Undecided() {
    std::mt19937_64 g(11);
    std::normal_distribution<double> nd;
    std::vector<double> y(40000);
    double rw = 0;
    for (auto& v : y) {
      rw += 0.05 * nd(g);
      v = 0.1 * nd(g) + rw;  // random walk: long taus need a third difference
    }
    for (bool gap : {false, true}) {
      if (gap) y[12345] = std::nan("");
      Phase ph;
      QVERIFY(toPhase(y, InputKind::Rate, 0.01, ph));
      const auto n = static_cast<int64_t>(ph.x.size());
      std::vector<int64_t> ms;
      for (int64_t m = 1; m <= 10000; m *= 2) ms.push_back(m);
      const auto ids = identifyNoiseLag1(DevType::OADEV, ms, ph.x.data(), n);
      QCOMPARE(ids.size(), ms.size());
      int b1 = 0, third = 0;
      for (size_t i = 0; i < ms.size(); ++i) {
        const int64_t points = (n - 1) / ms[i] + 1;
        if (points - (gap ? 1 : 0) < 30) {
          QVERIFY2(!ids[i].decided, qPrintable(QString("m %1").arg(ms[i])));
          ++b1;
          continue;
        }
        QVERIFY2(ids[i].decided, qPrintable(QString("m %1").arg(ms[i])));
        bool ok = false;
        QCOMPARE(ids[i].alpha, identifyNoise(ph.x.data(), n, ms[i], 2, &ok));
        QCOMPARE(ids[i].identified, ok);
        if (ids[i].alpha == -2) ++third;  // dd = 2: identifyNoise's own path
      }
      QVERIFY(b1 >= 3);
      QVERIFY(third >= 1);
    }
  }

  // The gap-free kernels' lag-1 autocorrelations (z and its differences,
  // eight partial sums in vectors) against the general path's (gaps, a third
  // difference): the same additions in the same order, so the same bits,
  // for every length (all tails), offsets and magnitudes that make every
  // subtraction round. A record with a missing value is the general path's.
  void lag1KernelsEqualGeneralPath() {
    std::mt19937_64 g(13);
    std::normal_distribution<double> nd;
    std::vector<int64_t> lengths;
    for (int64_t n = 3; n <= 300; ++n) lengths.push_back(n);
    for (int64_t n : {int64_t(1000), int64_t(4099), int64_t(1) << 18}) lengths.push_back(n);
    int compared = 0;
    for (int64_t n : lengths) {
      std::vector<double> z(static_cast<size_t>(n));
      double walk = 1e3 * nd(g);
      for (auto& v : z) v = (walk += std::exp(2 * nd(g)) * nd(g));
      double a = 0, b = 0;
      QVERIFY(detail::lag1AutocorrelationPair(z.data(), n, &a, &b));
      std::vector<double> dz(z.size() - 1);
      for (size_t i = 0; i + 1 < z.size(); ++i) dz[i] = z[i + 1] - z[i];
      const double wa = detail::lag1Autocorrelation(z.data(), n);
      const double wb = detail::lag1Autocorrelation(dz.data(), n - 1);
      if (std::memcmp(&a, &wa, sizeof a) != 0 || std::memcmp(&b, &wb, sizeof b) != 0)
        QFAIL(qPrintable(QString("n %1: %2 %3 vs %4 %5").arg(n).arg(a, 0, 'g', 17)
                             .arg(b, 0, 'g', 17).arg(wa, 0, 'g', 17).arg(wb, 0, 'g', 17)));
      ++compared;
    }
    QCOMPARE(compared, static_cast<int>(lengths.size()));
    std::vector<double> gap(100, 1.0);
    for (size_t i = 0; i < gap.size(); ++i) gap[i] = std::sin(0.3 * static_cast<double>(i));
    gap[40] = std::nan("");
    double a = 0, b = 0;
    QVERIFY(!detail::lag1AutocorrelationPair(gap.data(), 100, &a, &b));
    QVERIFY(std::isfinite(detail::lag1Autocorrelation(gap.data(), 100)));
    QVERIFY(!detail::lag1AutocorrelationPair(gap.data(), 2, &a, &b));  // too short
  }

  // fillConfidence identifies the noise of several taus at once (lag1Job)
  // and of the rest through identifyNoise's own path: every
  // point the lag-1 method identifies must get identifyNoise's alpha, for
  // each estimator, record lengths above and below the 2^18-point window,
  // white PM / white FM / random walk / constant data and a gap, and one,
  // two (deviation from the samples, two phases) or three threads must give
  // the same results bit for bit.
  void batchedNoiseIdEqualsIdentifyNoise() {
    std::mt19937_64 g(7);
    std::normal_distribution<double> nd;
    struct Case {
      const char* name;
      size_t n;
      int kind;  // 0 white FM + random walk, 1 white PM (rate = differences), 2 constant, 3 flicker-ish
    };
    // 1.7 M: the m = 8 record (N/8 points) is identified in the same batch
    // as the 2^18-point records of m = 1, 2, 4 (unequal lengths).
    const Case cases[] = {{"white FM + RW, 1.5 M", 1500000, 0},
                          {"white FM + RW, 1.7 M", 1700000, 0},
                          {"white PM, 300 k", 300000, 1},
                          {"constant, 70 k", 70000, 2},
                          {"random walk heavy, 600 k", 600000, 3}};
    int compared = 0;
    for (const Case& c : cases) {
      std::vector<double> y(c.n);
      double rw = 0, prev = nd(g);
      for (auto& v : y) {
        const double w = nd(g);
        switch (c.kind) {
          case 0: rw += 1e-4 * nd(g); v = 1.0 + w + rw; break;
          case 1: v = w - prev; prev = w; break;
          case 2: v = 0.25; break;
          default: rw += 0.05 * nd(g); v = 0.1 * w + rw; break;
        }
      }
      for (bool gap : {false, true}) {
        std::vector<double> yy = y;
        if (gap) for (size_t i = c.n / 3; i < c.n / 3 + 500; ++i) yy[i] = std::nan("");
        Phase ph, own;
        QVERIFY(toPhase(yy, InputKind::Rate, 0.01, ph));
        for (DevType type : {DevType::OADEV, DevType::ADEV, DevType::MDEV, DevType::OHDEV}) {
          for (const char* taus : {"octave", "log:7"}) {
            DeviationOptions o;
            o.type = type;
            o.taus = *parseTauSpec(taus);
            auto one = deviation(ph, o);
            QVERIFY(one);
            o.threads = 3;
            auto three = deviation(ph, o);
            QVERIFY(three);
            QCOMPARE(three->points.size(), one->points.size());
            // From the samples on two threads: each builds its own phase,
            // the second also sums the largest factors and computes the
            // quantiles ahead (twoSided).
            o.threads = 2;
            auto two = deviation(yy, InputKind::Rate, 0.01, o, own);
            QVERIFY(two);
            QCOMPARE(two->points.size(), one->points.size());
            const int d = type == DevType::OHDEV ? 3 : 2;
            auto same = [](double a, double b) {
              return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
            };
            for (size_t i = 0; i < one->points.size(); ++i) {
              const DevPoint& p = one->points[i];
              const DevPoint& t = two->points[i];
              if (!same(p.dev, t.dev) || !same(p.lo, t.lo) || !same(p.hi, t.hi))
                qWarning("%s gap %d type %d taus %s m %lld, two threads: dev %.17g lo %.17g hi %.17g vs %.17g %.17g %.17g",
                         c.name, int(gap), int(type), taus, (long long)p.m, t.dev, t.lo, t.hi, p.dev, p.lo, p.hi);
              QVERIFY(same(p.dev, t.dev));
              QVERIFY(same(p.edf, t.edf));
              QVERIFY(same(p.lo, t.lo));
              QVERIFY(same(p.hi, t.hi));
              QCOMPARE(t.alpha, p.alpha);
              QCOMPARE(t.alpha_identified, p.alpha_identified);
              QCOMPARE(t.n, p.n);
              const DevPoint& q = three->points[i];
              QVERIFY(same(p.lo, q.lo));
              QVERIFY(same(p.hi, q.hi));
              if (std::memcmp(&p.dev, &q.dev, sizeof p.dev) != 0) qWarning("%s gap %d type %d taus %s m %lld: dev %.17g vs %.17g", c.name, int(gap), int(type), taus, (long long)p.m, p.dev, q.dev);
              QVERIFY(std::memcmp(&p.dev, &q.dev, sizeof p.dev) == 0);
              QVERIFY(std::memcmp(&p.edf, &q.edf, sizeof p.edf) == 0 || (std::isnan(p.edf) && std::isnan(q.edf)));
              QCOMPARE(q.alpha, p.alpha);
              bool ok = false;
              const int ref = identifyNoise(ph.x.data(), static_cast<int64_t>(ph.x.size()), p.m, d,
                                            type != DevType::ADEV, &ok);
              if (!ok) continue;  // the B1 fallback (its Allan variance comes from the point)
              if (p.alpha != ref || !p.alpha_identified)
                qWarning("%s gap %d type %d taus %s m %lld: alpha %d, identifyNoise %d", c.name,
                         int(gap), int(type), taus, (long long)p.m, p.alpha, ref);
              QCOMPARE(p.alpha, ref);
              QVERIFY(p.alpha_identified);
              ++compared;
            }
          }
        }
      }
    }
    qInfo("%d identified points compared", compared);
    QVERIFY(compared > 300);
  }
};

QTEST_APPLESS_MAIN(TestConfidence)
#include "TestConfidence.moc"
