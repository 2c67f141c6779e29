// SPDX-License-Identifier: GPL-3.0-or-later
// rimu compare: two CSV tables (an estimate and a reference, two recordings,
// two enclosures) channel against channel, with alignment first
// (core/attitude/AttitudeCompare.h): the paper's Tables 5-7 statistics, the
// Figure 15a trends, per-window mean/STD (Table 6) and BROAD's error angles.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

#include "Args.h"
#include "Commands.h"
#include "InputFile.h"
#include "NumberList.h"
#include "attitude/Alignment.h"
#include "attitude/AttitudeCompare.h"
#include "common/Files.h"
#include "formats/FormatDetect.h"

namespace rimu::cli {
namespace {

using attitude::ColumnTable;

// The input options (InputFile.h) apply to the --stim recording.
const std::vector<OptionSpec> kSpecs = withInputOptions({
    {"--columns", "LIST",
     "channels to compare: a or a:b pairs separated by commas (A's column a against B's b); "
     "default: every column both tables have"},
    {"--window", "S", "also print mean and STD per window of S seconds (paper Table 6)"},
    {"--mask", "COL",
     "compare only rows where COL (in B, else A) is non-zero "
     "(default: 'movement' when present, as BROAD's metric)"},
    {"--align", "", "shift B's time by the cross-correlation offset before comparing"},
    {"--time-offset", "S", "shift B's time by S seconds (added to B's t_s)"},
    {"--max-lag", "S", "largest time offset searched [s] (default 2)"},
    {"--remove-heading-offset", "",
     "remove the constant heading offset (circular mean of the heading differences)"},
    {"--mounting", "QW,QX,QY,QZ",
     "constant mounting rotation: B's quaternion q_B is compared as q_B (x) q_m"},
    {"--remove-mounting", "",
     "remove the constant mounting rotation q_m and the heading offset q_h, estimated jointly "
     "over the aligned samples (q_A ~ q_h (x) q_B (x) q_m, q_m on the body side, q_h a rotation "
     "about the vertical; always printed in deg when both tables have quaternions): B is "
     "compared as q_h (x) q_B (x) q_m"},
    {"--stim", "REC",
     "the recording B's time stamps come from: print the STIM300 timing from its datagrams "
     "(latency field [ms], sample counter against the device clock: drift [ppm], jitter [ms])"},
    {"--stim-align", "",
     "shift B's time by -latency of the --stim recording (its sampling instants)"},
    {"--skip", "S", "leave out the first S seconds of A (default 0)"},
});

bool isAngleName(const std::string& n) {
  std::string s;
  for (char c : n) s += char(std::tolower(static_cast<unsigned char>(c)));
  for (const char* k : {"heading", "yaw", "pitch", "roll", "_deg", "[deg]"})
    if (s.find(k) != std::string::npos) return true;
  return false;
}
bool isHeadingName(const std::string& n) {
  std::string s;
  for (char c : n) s += char(std::tolower(static_cast<unsigned char>(c)));
  return s.find("heading") != std::string::npos || s.find("yaw") != std::string::npos;
}

const std::vector<double>* timeOf(const ColumnTable& t) {
  for (const char* n : {"t_s", "t", "time", "timestamp"})
    if (const auto* c = t.column(n)) return c;
  return nullptr;
}

bool skipName(const std::string& n) {
  std::string s;
  for (char c : n) s += char(std::tolower(static_cast<unsigned char>(c)));
  for (const char* k : {"t_s", "t", "time", "timestamp", "seq", "qw", "qx", "qy", "qz", "movement"})
    if (s == k) return true;
  return false;
}

struct Pair {
  std::string a, b;
};

// The STIM300 datagrams' time stamps, counters and latency fields of a recording.
struct StimCollector : FrameSink {
  std::vector<attitude::StimTimingSample> s;
  void onStimSample(const StimSample& x) override { s.push_back({x.t_s, x.counter, x.latency_s}); }
};

}  // namespace

namespace {

int runCompare(const Args& args) {
  if (args.positional().size() != 2)
    return fail("rimu compare: expected two tables A.csv B.csv (see 'rimu compare --help')", 2);
  auto window = args.number("--window", 0, 0, 1e9);
  if (!window) return fail(window.error().message, 2);
  auto maxLag = args.number("--max-lag", 2, 0, 1e5);
  if (!maxLag) return fail(maxLag.error().message, 2);
  auto fixedOffset = args.number("--time-offset", 0, -1e9, 1e9);
  if (!fixedOffset) return fail(fixedOffset.error().message, 2);
  auto skip = args.number("--skip", 0, 0, 1e12);
  if (!skip) return fail(skip.error().message, 2);
  if (int(args.has("--align")) + int(args.has("--time-offset")) + int(args.has("--stim-align")) > 1)
    return fail("rimu compare: give one of --align, --time-offset and --stim-align", 2);
  if (args.has("--stim-align") && !args.has("--stim"))
    return fail("rimu compare: --stim-align needs --stim REC (the recording with the STIM300)", 2);
  if (args.has("--mounting") && args.has("--remove-mounting"))
    return fail("rimu compare: give either --mounting or --remove-mounting, not both", 2);
  Eigen::Quaterniond qm = Eigen::Quaterniond::Identity();
  if (const auto m = args.get("--mounting")) {
    auto v = parseNumberList("--mounting", *m, 4, "qw,qx,qy,qz");
    if (!v) return fail("rimu compare: " + v.error().message, 2);
    if (Eigen::Vector4d((*v)[0], (*v)[1], (*v)[2], (*v)[3]).norm() < 1e-9)
      return fail("rimu compare: --mounting: expected a non-zero quaternion", 2);
    qm = Eigen::Quaterniond((*v)[0], (*v)[1], (*v)[2], (*v)[3]).normalized();
  }

  ColumnTable T[2];
  for (int k = 0; k < 2; ++k) {
    const std::string& path = args.positional()[size_t(k)];
    auto text = readWholeFile(path);
    if (!text) return fail("rimu compare: " + text.error().message);
    auto t = attitude::parseColumnTable(*text, path);
    if (!t) return fail("rimu compare: " + t.error().message);
    T[k] = std::move(*t);
    if (!timeOf(T[k]))
      return fail("rimu compare: " + path + ": no time column (expected t_s, t or time)");
  }
  const std::string& nameA = args.positional()[0];
  const std::string& nameB = args.positional()[1];
  const std::vector<double>& ta = *timeOf(T[0]);
  std::vector<double> tb = *timeOf(T[1]);

  // Channel pairs.
  std::vector<Pair> pairs;
  if (const auto cols = args.get("--columns")) {
    size_t i = 0;
    while (i <= cols->size()) {
      const size_t j = std::min(cols->find(',', i), cols->size());
      const std::string item = cols->substr(i, j - i);
      const auto colon = item.find(':');
      Pair p{item.substr(0, colon), colon == std::string::npos ? item : item.substr(colon + 1)};
      if (p.a.empty() || p.b.empty())
        return fail("rimu compare: --columns \"" + *cols + "\": expected a or a:b items", 2);
      if (T[0].find(p.a) < 0)
        return fail("rimu compare: --columns: " + nameA + " has no column \"" + p.a + "\"", 2);
      if (T[1].find(p.b) < 0)
        return fail("rimu compare: --columns: " + nameB + " has no column \"" + p.b + "\"", 2);
      pairs.push_back(p);
      i = j + 1;
    }
  } else {
    for (const auto& n : T[0].names)
      if (!skipName(n) && T[1].find(n) >= 0) pairs.push_back({n, n});
  }
  auto qa = attitude::quaternionsOf(T[0]);
  auto qb = attitude::quaternionsOf(T[1]);
  const bool quats = qa.ok() && qb.ok();
  if (pairs.empty() && !quats)
    return fail("rimu compare: " + nameA + " and " + nameB +
                " have no channel in common (name them with --columns a:b)");

  // Time offset.
  double offset = *fixedOffset;
  {
    std::vector<double> sa, sb;
    std::string what;
    if (quats) {
      sa = attitude::rateMagnitude(ta, *qa);
      sb = attitude::rateMagnitude(tb, *qb);
      what = "angular rate magnitude";
    } else {
      sa = *T[0].column(pairs[0].a);
      sb = *T[1].column(pairs[0].b);
      if (isAngleName(pairs[0].a)) sa = attitude::unwrapDeg(sa), sb = attitude::unwrapDeg(sb);
      what = pairs[0].a;
    }
    auto est = attitude::estimateTimeOffset(ta, sa, tb, sb, *maxLag);
    if (est) {
      if (args.has("--align")) offset = *est;
      std::printf("time offset (cross-correlation of %s, |lag| <= %g s): %+.4f s%s\n", what.c_str(),
                  *maxLag, *est, args.has("--align") ? " (applied)" : "");
    } else {
      if (args.has("--align")) return fail("rimu compare: --align: " + est.error().message);
      std::printf("time offset: not estimated (%s)\n", est.error().message.c_str());
    }
    if (args.has("--time-offset")) std::printf("time offset applied: %+.4f s\n", offset);
  }
  if (const auto rec = args.get("--stim")) {
    auto inOpt = inputOptions("compare", args);
    if (!inOpt) return fail(inOpt.error().message, 2);
    auto input = InputFile::open("compare", *rec, *inOpt);
    if (!input) return fail(input.error().message);
    StimCollector sc;
    if (auto st = input->decodeInto(sc); !st) return fail(st.error().message);
    auto tm = attitude::stimTiming(sc.s);
    if (!tm) return fail("rimu compare: --stim " + *rec + ": " + tm.error().message);
    std::printf(
        "time offset (STIM300 latency field and sample counter of %s, %zu datagrams): %+.3f ms%s\n"
        "  latency %.3f ms mean (STD %.3f, %.3f..%.3f ms); counter step %d (%.1f Hz), %llu gaps; "
        "device clock against the counter: drift %+.1f ppm, jitter %.3f ms RMS (max %.3f ms)\n",
        rec->c_str(), tm->n, tm->offset_s * 1e3, args.has("--stim-align") ? " (applied)" : "",
        tm->latency_mean_s * 1e3, tm->latency_std_s * 1e3, tm->latency_min_s * 1e3,
        tm->latency_max_s * 1e3, tm->counter_step, 2000.0 / tm->counter_step,
        (unsigned long long)tm->gaps, tm->drift_ppm, tm->jitter_rms_s * 1e3,
        tm->jitter_max_s * 1e3);
    if (args.has("--stim-align")) offset = tm->offset_s;
  }
  for (double& t : tb) t += offset;

  // Rows of A used: in time, after --skip, mask true.
  const std::vector<double>* mask = nullptr;
  std::string maskName;
  int maskFrom = -1;
  if (const auto m = args.get("--mask")) {
    maskName = *m;
    if (T[1].find(*m) >= 0)
      maskFrom = 1;
    else if (T[0].find(*m) >= 0)
      maskFrom = 0;
    else
      return fail("rimu compare: --mask: neither table has a column \"" + *m + "\"", 2);
  } else {
    maskName = "movement";
    maskFrom = T[1].find("movement") >= 0 ? 1 : T[0].find("movement") >= 0 ? 0 : -1;
  }
  std::vector<double> maskA;
  if (maskFrom == 0) mask = T[0].column(maskName);
  if (maskFrom == 1) {
    // B's mask at A's times: nearest-below (no interpolation of a flag).
    const auto& mb = *T[1].column(maskName);
    maskA.assign(ta.size(), 0);
    size_t k = 0;
    for (size_t i = 0; i < ta.size(); ++i) {
      while (k + 1 < tb.size() && tb[k + 1] <= ta[i]) ++k;
      if (!tb.empty() && ta[i] >= tb.front() && ta[i] <= tb.back()) maskA[i] = mb[k];
    }
    mask = &maskA;
  }
  const double t0 = ta.empty() ? 0 : ta.front();
  std::vector<char> use(ta.size(), 1);
  for (size_t i = 0; i < ta.size(); ++i) {
    if (!std::isfinite(ta[i]) || ta[i] < t0 + *skip) use[i] = 0;
    if (mask && !((*mask)[i] != 0 && std::isfinite((*mask)[i]))) use[i] = 0;
  }
  if (maskFrom >= 0) std::printf("mask: %s (from %s)\n", maskName.c_str(), maskFrom ? "B" : "A");

  // Quaternions: BROAD errors and the heading offset.
  double headingOffset = std::nan("");
  const bool removeH = args.has("--remove-heading-offset");
  if (quats) {
    auto qbi = attitude::interpolateQuat(tb, *qb, ta);
    Eigen::Quaterniond qh = Eigen::Quaterniond::Identity();
    {
      std::vector<Eigen::Quaterniond> ua, ub;
      for (size_t i = 0; i < ta.size(); ++i)
        if (use[i] && (*qa)[i].coeffs().allFinite() && qbi[i].coeffs().allFinite())
          ua.push_back((*qa)[i]), ub.push_back(qbi[i]);
      // The mounting (body side) and the heading offset of the two earth
      // frames, jointly (core/attitude/Alignment.h).
      auto me = attitude::estimateMountingAndHeading(ua, ub);
      if (me) {
        std::printf(
            "constant mounting rotation q_m and heading offset psi, estimated jointly (q_A ~ "
            "q_h(psi) (x) q_B (x) q_m, q_h about the vertical, %zu samples): %.3f deg, rotation "
            "vector (%+.3f, %+.3f, %+.3f) deg, q_m = (%.6f, %.6f, %.6f, %.6f); heading offset "
            "psi = %+.3f deg; residual %.3f deg RMS; B's vertical moved %.1f deg in B's body "
            "axes%s%s\n",
            me->n, me->angle_deg, me->rotvec_deg.x(), me->rotvec_deg.y(), me->rotvec_deg.z(),
            me->q_m.w(), me->q_m.x(), me->q_m.y(), me->q_m.z(), me->heading_offset_deg,
            me->residual_rms_deg, me->vertical_spread_deg,
            me->separable ? ""
                          : " (< 1 deg: heading offset and mounting not separable, all in q_m)",
            args.has("--remove-mounting") ? " (removed)" : "");
        if (args.has("--remove-mounting")) qm = me->q_m, qh = me->q_h;
      } else if (args.has("--remove-mounting")) {
        return fail("rimu compare: --remove-mounting: " + me.error().message);
      }
    }
    for (auto& q : qbi)
      if (q.coeffs().allFinite()) q = qh * q * qm;
    std::vector<double> hs;
    for (size_t i = 0; i < ta.size(); ++i)
      if (use[i] && (*qa)[i].coeffs().allFinite() && qbi[i].coeffs().allFinite())
        hs.push_back(attitude::errorAngles((*qa)[i], qbi[i]).heading_signed_deg);
    headingOffset = attitude::circularMeanDeg(hs);
    std::vector<double> tot, hd, inc;
    const Eigen::Quaterniond undo(Eigen::AngleAxisd(
        removeH && std::isfinite(headingOffset) ? -headingOffset * std::numbers::pi / 180 : 0,
        Eigen::Vector3d::UnitZ()));
    for (size_t i = 0; i < ta.size(); ++i) {
      if (!use[i] || !(*qa)[i].coeffs().allFinite() || !qbi[i].coeffs().allFinite()) continue;
      const auto e = attitude::errorAngles(undo * (*qa)[i], qbi[i]);
      tot.push_back(e.total_deg);
      hd.push_back(e.heading_deg);
      inc.push_back(e.inclination_deg);
    }
    const auto st = attitude::diffStats(tot), sh = attitude::diffStats(hd),
               si = attitude::diffStats(inc);
    std::printf("constant heading offset (A - B): %+.3f deg%s\n", headingOffset,
                removeH ? " (removed)" : "");
    std::printf("error quaternion q_A (x) q_B^-1 (BROAD), %zu samples:\n", st.n);
    std::printf("  total RMSE %.3f deg, heading RMSE %.3f deg, inclination RMSE %.3f deg\n",
                st.rmse, sh.rmse, si.rmse);
  }

  // Channels.
  if (!pairs.empty()) {
    std::printf("%-16s %8s %10s %10s %10s %10s %12s %12s\n", "channel", "n", "RMSE", "mean", "STD",
                "max|d|", "trend A", "trend B");
  }
  std::vector<double> tu;
  for (size_t i = 0; i < ta.size(); ++i)
    if (use[i]) tu.push_back(ta[i]);
  for (const auto& p : pairs) {
    const bool angle = isAngleName(p.a) || isAngleName(p.b);
    std::vector<double> a = *T[0].column(p.a), b = *T[1].column(p.b);
    if (angle) a = attitude::unwrapDeg(a), b = attitude::unwrapDeg(b);
    const std::vector<double> bi = attitude::interpolate(tb, b, ta);
    std::vector<double> d, au, bu;
    for (size_t i = 0; i < ta.size(); ++i) {
      if (!use[i]) continue;
      double x = a[i] - bi[i];
      if (angle) x = attitude::wrap180(x);
      d.push_back(x);
      au.push_back(a[i]);
      bu.push_back(bi[i]);
    }
    if (isHeadingName(p.a) && removeH) {
      const double off = attitude::circularMeanDeg(d);
      std::printf("constant heading offset of %s (A - B): %+.3f deg (removed)\n", p.a.c_str(), off);
      for (double& x : d) x = attitude::wrap180(x - off);
    }
    const auto s = attitude::diffStats(d);
    const double k = angle ? 1000 : 1;  // mdeg/s for angles
    std::printf("%-16s %8zu %10.4f %10.4f %10.4f %10.4f %12.5g %12.5g%s\n",
                (p.a == p.b ? p.a : p.a + ":" + p.b).c_str(), s.n, s.rmse, s.mean, s.std, s.max_abs,
                attitude::linearTrend(tu, au) * k, attitude::linearTrend(tu, bu) * k,
                angle ? "  (deg; trends mdeg/s)" : "");
    if (*window > 0) {
      const auto ws = attitude::windowStats(tu, au, bu, d, *window);
      std::printf("  %-10s %12s %10s %12s %10s %10s\n", "window_s", "mean A", "STD A", "mean B",
                  "STD B", "mean d");
      for (const auto& w : ws) {
        const double wrapA = angle ? std::fmod(std::fmod(w.a.mean, 360) + 360, 360) : w.a.mean;
        const double wrapB = angle ? std::fmod(std::fmod(w.b.mean, 360) + 360, 360) : w.b.mean;
        std::printf("  %-10.1f %12.4f %10.4f %12.4f %10.4f %10.4f\n", w.t1_s - tu.front(),
                    isHeadingName(p.a) ? wrapA : w.a.mean, w.a.std,
                    isHeadingName(p.a) ? wrapB : w.b.mean, w.b.std, w.d.mean);
      }
    }
  }
  return 0;
}

}  // namespace

const CommandSpec kCompareCommand{
    "compare",
    "two tables channel against channel: RMSE/mean/STD, trends, windows, BROAD errors",
    "rimu compare A.csv B.csv [OPTIONS]",
    "Compares A against B (differences are A - B) at A's time stamps (B "
    "interpolated; angles unwrapped, quaternions normalised-lerped). Prints the "
    "time offset found by cross-correlation, the constant heading offset, "
    "BROAD's total / heading / inclination errors when both tables have "
    "qw,qx,qy,qz, and per channel RMSE, mean, STD, max |diff| of the "
    "differences (angles in deg, heading wrapped to +-180) and each table's "
    "linear trend (units/s; mdeg/s for angles). With quaternions it also "
    "prints the constant mounting rotation (body side) and the heading offset "
    "of the two earth frames, estimated jointly (deg; separable only when B's "
    "vertical moves in B's body axes, i.e. with roll or pitch); with --stim "
    "the STIM300's own timing (ms). Tables: CSV with a header row and a time "
    "column t_s.",
    kSpecs,
    "rimu compare est.csv trial.truth.csv --remove-heading-offset --window 60",
    runCompare};

}  // namespace rimu::cli
