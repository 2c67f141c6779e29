// SPDX-License-Identifier: GPL-3.0-or-later
// BROAD (Laidig et al. 2021; tests/data/broad): the ESKF with DEFAULT
// parameters on three trials, through the generic CSV decoder as a user's
// file would go, scored with BROAD's metric (error quaternion q_est (x)
// q_ref^-1 in ENU, RMSE over the movement samples, NaN truth skipped).
// Issue #6 target: mean total RMSE <= 3 deg; VQF's per-trial figures on the
// same trials are 1.38 / 1.36 / 2.57 deg (research note attitude.md sec. 6).
#include <QtTest>
#include <cmath>
#include <fstream>
#include <sstream>

#include "attitude/AttitudeCompare.h"
#include "attitude/AttitudeFeeder.h"
#include "formats/CsvDecoder.h"

using namespace rimu;
using namespace rimu::attitude;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Score {
  double total = 0, heading = 0, incl = 0;
  size_t n = 0;
};

// smoothWindow_s: 0 = the online filter; > 0 = the RTS smoother in blocks of
// that length (overlap a third of it), as rimu attitude --smooth-window.
Score runTrial(const std::string& trial, double smoothWindow_s = 0) {
  const std::string dir = std::string(RIMU_TEST_DATA) + "/broad/";
  std::vector<AttitudeEstimate> est;
  AttitudeFeeder feeder(EskfParams{}, "auto", fusion::Mounting::defaultCube(6));
  if (smoothWindow_s > 0) feeder.setSmoothing(true, smoothWindow_s, smoothWindow_s / 3);
  feeder.setEstimateCallback([&est](const AttitudeEstimate& e) { est.push_back(e); });
  CsvDecoder dec;
  const std::string imu = slurp(dir + trial + ".imu.csv");
  dec.feed(reinterpret_cast<const uint8_t*>(imu.data()), imu.size(), feeder);
  dec.finish(feeder);
  feeder.finish();
  auto truth = parseColumnTable(slurp(dir + trial + ".truth.csv"), trial);
  Score s;
  if (!truth || truth->rows() != est.size() || feeder.source() != "imu") return s;
  auto q = quaternionsOf(*truth);
  const auto& mv = *truth->column("movement");
  std::vector<double> tot, hd, inc;
  for (size_t i = 0; i < est.size(); ++i) {
    if (mv[i] == 0 || !(*q)[i].coeffs().allFinite()) continue;
    const ErrorAngles e = errorAngles(nedToEnu(est[i].q_nb), (*q)[i]);
    tot.push_back(e.total_deg);
    hd.push_back(e.heading_deg);
    inc.push_back(e.inclination_deg);
  }
  s.total = diffStats(tot).rmse;
  s.heading = diffStats(hd).rmse;
  s.incl = diffStats(inc).rmse;
  s.n = tot.size();
  return s;
}

}  // namespace

class TestBroad : public QObject {
  Q_OBJECT
 private slots:
  void threeTrialsWithDefaults() {
    const char* trials[3] = {"02_undisturbed_slow_rotation_B", "12_undisturbed_slow_translation_C",
                             "30_disturbed_stationary_magnet_C"};
    double sum = 0;
    for (const char* t : trials) {
      const Score s = runTrial(t);
      qInfo("%s: total %.2f heading %.2f inclination %.2f deg RMSE (%zu samples)", t, s.total,
            s.heading, s.incl, s.n);
      QVERIFY2(s.n > 20000, t);
      // Each trial well inside the 3 deg mean, none worse than VQF + 1 deg.
      QVERIFY2(s.total < 2.6, t);
      QVERIFY2(s.incl < 2.0, t);
      sum += s.total;
    }
    const double mean = sum / 3;
    qInfo("mean total RMSE %.3f deg (target <= 3, VQF 1.77 on these trials)", mean);
    QVERIFY(mean <= 3.0);
    QVERIFY2(mean < 2.0, qPrintable(QString::number(mean)));  // measured 1.78: regressions show
  }

  void smootherBeatsTheFilter() {
    // The RTS smoother over the whole trial, and in 60 s blocks (each seeing
    // 20 s after it): one estimate per sample, and a better mean than online.
    // Measured (docs/attitude.md): whole-run smoother 0.69 / 0.99 / 2.51 deg
    // against the filter's 1.20 / 1.83 / 1.97; trial 30 is worse smoothed (the
    // backward pass carries the heading of the end back through the magnet).
    const char* trials[3] = {"02_undisturbed_slow_rotation_B", "12_undisturbed_slow_translation_C",
                             "30_disturbed_stationary_magnet_C"};
    double online = 0, whole = 0, blocks = 0;
    for (const char* t : trials) {
      const Score f = runTrial(t), s = runTrial(t, 1e6), b = runTrial(t, 60);
      qInfo("%s: total RMSE online %.3f, smoothed %.3f, smoothed in 60 s blocks %.3f deg", t,
            f.total, s.total, b.total);
      QVERIFY2(s.n == f.n && b.n == f.n, t);  // one estimate per sample, in order
      online += f.total / 3;
      whole += s.total / 3;
      blocks += b.total / 3;
    }
    qInfo("mean: online %.3f, smoothed %.3f, in blocks %.3f deg", online, whole, blocks);
    QVERIFY2(whole < 0.85 * online, qPrintable(QString::number(whole)));
    QVERIFY2(blocks < online, qPrintable(QString::number(blocks)));
  }
};

QTEST_GUILESS_MAIN(TestBroad)
#include "TestBroad.moc"
