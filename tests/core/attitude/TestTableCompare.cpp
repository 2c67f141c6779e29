// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu compare`'s engine (core/attitude/TableCompare.h): which columns are
// compared, the time offset found and applied, the rows a mask and --skip
// leave, the heading offset removed, the mounting estimated and removed,
// Table 6 windows. The CLI's output on the same tables is the e2e test's.
#include <QtTest>
#include <cmath>
#include <numbers>

#include "attitude/TableCompare.h"

using namespace rimu::attitude;

namespace {
constexpr double kDeg = std::numbers::pi / 180;
// 100 Hz, 60 s: heading sweeping +-40 deg, pitch +-15 deg, a movement flag
// off for the first 10 s.
ColumnTable table(double t_shift_s, double heading_offset_deg, const Eigen::Quaterniond& mount,
                  bool quats = true) {
  ColumnTable t;
  t.names = {"t_s", "heading", "pitch", "speed", "movement"};
  if (quats) t.names.insert(t.names.end(), {"qw", "qx", "qy", "qz"});
  t.columns.resize(t.names.size());
  for (int i = 0; i < 6000; ++i) {
    const double ts = 0.01 * i, x = ts - t_shift_s;
    const double h = 40 * std::sin(2 * std::numbers::pi * 0.05 * x) + heading_offset_deg,
                 p = 15 * std::sin(2 * std::numbers::pi * 0.11 * x);
    t.columns[0].push_back(ts);
    t.columns[1].push_back(std::remainder(h, 360.0));
    t.columns[2].push_back(p);
    t.columns[3].push_back(2 * x + 1);
    t.columns[4].push_back(ts >= 10 ? 1 : 0);
    if (quats) {
      const Eigen::Quaterniond q =
          (Eigen::AngleAxisd(h * kDeg, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(p * kDeg, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(0.5 * p * kDeg, Eigen::Vector3d::UnitX())) *
          mount;
      t.columns[5].push_back(q.w());
      t.columns[6].push_back(q.x());
      t.columns[7].push_back(q.y());
      t.columns[8].push_back(q.z());
    }
  }
  return t;
}
const Eigen::Quaterniond kId = Eigen::Quaterniond::Identity();
}  // namespace

class TestTableCompare : public QObject {
  Q_OBJECT
 private slots:
  void columnRules() {
    QVERIFY(isAngleColumn("Heading") && isAngleColumn("roll_deg") && isAngleColumn("yaw [deg]"));
    QVERIFY(!isAngleColumn("speed"));
    QVERIFY(isHeadingColumn("YAW") && !isHeadingColumn("pitch"));
    QVERIFY(isBookkeepingColumn("T_S") && isBookkeepingColumn("qw") && !isBookkeepingColumn("qw2"));
  }

  void pairsByDefaultAndByList() {
    const ColumnTable a = table(0, 0, kId), b = table(0, 0, kId, false);
    auto all = channelPairs(a, b, nullptr, "A.csv", "B.csv");
    QVERIFY(all.ok());
    QCOMPARE(all->size(), size_t(3));  // heading, pitch, speed: not t_s, movement, q*
    QCOMPARE((*all)[2].label(), std::string("speed"));
    const std::string list = "heading,pitch:speed";
    auto named = channelPairs(a, b, &list, "A.csv", "B.csv");
    QVERIFY(named.ok());
    QCOMPARE((*named)[1].label(), std::string("pitch:speed"));
    const std::string bad = "heading,,pitch", missing = "pitch:qw";
    QCOMPARE(channelPairs(a, b, &bad, "A.csv", "B.csv").error().message,
             std::string("\"heading,,pitch\": expected a or a:b items"));
    QCOMPARE(channelPairs(a, b, &missing, "A.csv", "B.csv").error().message,
             std::string("B.csv has no column \"qw\""));
  }

  // B runs 0.25 s late: the offset to add to B's time is -0.25 s, from the
  // quaternions when both have them, else from the first channel.
  void timeOffsetFoundAndApplied() {
    const ColumnTable a = table(0, 0, kId), b = table(0.25, 0, kId);
    const auto pairs = *channelPairs(a, b, nullptr, "A", "B");
    const auto q = searchTimeOffset(a, b, pairs, 2);
    QVERIFY(q.offset_s.ok());
    QCOMPARE(q.signal, std::string("angular rate magnitude"));
    QVERIFY2(std::abs(*q.offset_s + 0.25) < 0.005, qPrintable(QString::number(*q.offset_s)));
    const ColumnTable an = table(0, 0, kId, false), bn = table(0.25, 0, kId, false);
    const auto c = searchTimeOffset(an, bn, pairs, 2);
    QCOMPARE(c.signal, std::string("heading"));
    QVERIFY(std::abs(*c.offset_s + 0.25) < 0.005);

    TableCompareOptions o;
    auto late = compareTables(a, b, pairs, o);
    o.b_time_offset_s = *q.offset_s;
    auto aligned = compareTables(a, b, pairs, o);
    QVERIFY(late.ok() && aligned.ok());
    QVERIFY(late->channels[0].diff.rmse > 0.5);
    QVERIFY2(aligned->channels[0].diff.rmse < 0.02,
             qPrintable(QString::number(aligned->channels[0].diff.rmse)));
    QVERIFY(aligned->total.rmse < 0.05);
  }

  // "movement" (B's) leaves the first 10 s out; skip_s more; a named mask;
  // a mask neither table has.
  void rowsByMaskAndSkip() {
    const ColumnTable a = table(0, 0, kId), b = table(0, 0, kId);
    const auto pairs = *channelPairs(a, b, nullptr, "A", "B");
    TableCompareOptions o;
    auto r = compareTables(a, b, pairs, o);
    QVERIFY(r.ok());
    QCOMPARE(r->mask_name, std::string("movement"));
    QCOMPARE(r->mask_from, 'B');
    QCOMPARE(r->channels[0].diff.n, size_t(5000));
    QCOMPARE(r->t_first_s, 10.0);
    o.skip_s = 20;
    QCOMPARE(compareTables(a, b, pairs, o)->channels[0].diff.n, size_t(4000));
    o.mask = "qw";  // positive everywhere
    o.skip_s = 0;
    QCOMPARE(compareTables(a, b, pairs, o)->channels[0].diff.n, size_t(6000));
    o.mask = "nope";
    QCOMPARE(compareTables(a, b, pairs, o).error().message,
             std::string("mask column \"nope\": neither table has it"));
  }

  // A reads 3 deg more heading: reported, and removed on request from the
  // BROAD errors and the heading channel (not from pitch).
  void headingOffsetRemoved() {
    const ColumnTable a = table(0, 3, kId), b = table(0, 0, kId);
    const auto pairs = *channelPairs(a, b, nullptr, "A", "B");
    TableCompareOptions o;
    auto kept = compareTables(a, b, pairs, o);
    QVERIFY(std::abs(kept->heading_offset_deg - 3) < 1e-6);
    QVERIFY(std::abs(kept->heading.rmse - 3) < 1e-6);
    QVERIFY(std::abs(kept->channels[0].diff.mean - 3) < 1e-9);
    QVERIFY(!kept->channels[0].removed_heading_offset_deg);
    o.remove_heading_offset = true;
    auto removed = compareTables(a, b, pairs, o);
    QVERIFY(removed->heading.rmse < 1e-6);
    QVERIFY(std::abs(*removed->channels[0].removed_heading_offset_deg - 3) < 1e-9);
    QVERIFY(std::abs(removed->channels[0].diff.rmse) < 1e-9);
    QVERIFY(!removed->channels[1].removed_heading_offset_deg);
  }

  // B's sensor sits 5 deg about x in its body: estimated and removed.
  void mountingEstimatedAndRemoved() {
    const Eigen::Quaterniond m(Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitX()));
    const ColumnTable a = table(0, 0, kId), b = table(0, 0, m);
    const std::vector<ChannelPair> none;
    TableCompareOptions o;
    auto kept = compareTables(a, b, none, o);
    QVERIFY(kept->mounting.ok());
    QVERIFY2(std::abs(kept->mounting->angle_deg - 5) < 0.01,
             qPrintable(QString::number(kept->mounting->angle_deg)));
    QVERIFY(kept->total.rmse > 4);
    o.remove_mounting = true;
    auto removed = compareTables(a, b, none, o);
    QVERIFY2(removed->total.rmse < 0.01, qPrintable(QString::number(removed->total.rmse)));
    o.remove_mounting = false;
    o.mounting = m.conjugate();  // given instead of estimated
    QVERIFY(compareTables(a, b, none, o)->total.rmse < 1e-6);
  }

  void windowsAndTrends() {
    const ColumnTable a = table(0, 0, kId), b = table(0, 0, kId);
    const std::string list = "speed";
    const auto pairs = *channelPairs(a, b, &list, "A", "B");
    TableCompareOptions o;
    o.window_s = 10;
    auto r = compareTables(a, b, pairs, o);
    const auto& c = r->channels[0];
    QVERIFY(!c.angle);
    QVERIFY(std::abs(c.trend_a - 2) < 1e-9 && std::abs(c.trend_b - 2) < 1e-9);
    QCOMPARE(c.windows.size(), size_t(5));  // 10..60 s of movement
    QVERIFY(std::abs(c.windows[0].a.mean - (2 * 14.995 + 1)) < 1e-6);
  }
};

QTEST_GUILESS_MAIN(TestTableCompare)
#include "TestTableCompare.moc"
