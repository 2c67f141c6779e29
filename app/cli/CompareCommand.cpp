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
#include "attitude/TableCompare.h"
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
    if (!attitude::timeColumn(T[k]))
      return fail("rimu compare: " + path + ": no time column (expected t_s, t or time)");
  }
  const std::string& nameA = args.positional()[0];
  const std::string& nameB = args.positional()[1];

  const auto cols = args.get("--columns");
  auto pairs = attitude::channelPairs(T[0], T[1], cols ? &*cols : nullptr, nameA, nameB);
  if (!pairs) return fail("rimu compare: --columns: " + pairs.error().message, 2);
  const bool quats = attitude::quaternionsOf(T[0]).ok() && attitude::quaternionsOf(T[1]).ok();
  if (pairs->empty() && !quats)
    return fail("rimu compare: " + nameA + " and " + nameB +
                " have no channel in common (name them with --columns a:b)");

  // Time offset.
  attitude::TableCompareOptions o;
  o.b_time_offset_s = *fixedOffset;
  const auto found = attitude::searchTimeOffset(T[0], T[1], *pairs, *maxLag);
  if (found.offset_s) {
    if (args.has("--align")) o.b_time_offset_s = *found.offset_s;
    std::printf("time offset (cross-correlation of %s, |lag| <= %g s): %+.4f s%s\n",
                found.signal.c_str(), *maxLag, *found.offset_s,
                args.has("--align") ? " (applied)" : "");
  } else {
    if (args.has("--align")) return fail("rimu compare: --align: " + found.offset_s.error().message);
    std::printf("time offset: not estimated (%s)\n", found.offset_s.error().message.c_str());
  }
  if (args.has("--time-offset")) std::printf("time offset applied: %+.4f s\n", o.b_time_offset_s);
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
    if (args.has("--stim-align")) o.b_time_offset_s = tm->offset_s;
  }

  o.skip_s = *skip;
  if (const auto m = args.get("--mask")) o.mask = *m;
  o.mounting = qm;
  o.remove_mounting = args.has("--remove-mounting");
  o.remove_heading_offset = args.has("--remove-heading-offset");
  o.window_s = *window;
  auto r = attitude::compareTables(T[0], T[1], *pairs, o);
  if (!r) return fail("rimu compare: " + r.error().message, 2);
  if (!r->mask_name.empty()) std::printf("mask: %s (from %c)\n", r->mask_name.c_str(), r->mask_from);

  if (r->quaternions) {
    if (const auto& me = r->mounting) {
      std::printf(
          "constant mounting rotation q_m and heading offset psi, estimated jointly (q_A ~ "
          "q_h(psi) (x) q_B (x) q_m, q_h about the vertical, %zu samples): %.3f deg, rotation "
          "vector (%+.3f, %+.3f, %+.3f) deg, q_m = (%.6f, %.6f, %.6f, %.6f); heading offset "
          "psi = %+.3f deg; residual %.3f deg RMS; B's vertical moved %.1f deg in B's body "
          "axes%s%s\n",
          me->n, me->angle_deg, me->rotvec_deg.x(), me->rotvec_deg.y(), me->rotvec_deg.z(),
          me->q_m.w(), me->q_m.x(), me->q_m.y(), me->q_m.z(), me->heading_offset_deg,
          me->residual_rms_deg, me->vertical_spread_deg,
          me->separable ? "" : " (< 1 deg: heading offset and mounting not separable, all in q_m)",
          o.remove_mounting ? " (removed)" : "");
    } else if (o.remove_mounting) {
      return fail("rimu compare: --remove-mounting: " + me.error().message);
    }
    std::printf("constant heading offset (A - B): %+.3f deg%s\n", r->heading_offset_deg,
                o.remove_heading_offset ? " (removed)" : "");
    std::printf("error quaternion q_A (x) q_B^-1 (BROAD), %zu samples:\n", r->total.n);
    std::printf("  total RMSE %.3f deg, heading RMSE %.3f deg, inclination RMSE %.3f deg\n",
                r->total.rmse, r->heading.rmse, r->inclination.rmse);
  }

  if (!r->channels.empty()) {
    std::printf("%-16s %8s %10s %10s %10s %10s %12s %12s\n", "channel", "n", "RMSE", "mean", "STD",
                "max|d|", "trend A", "trend B");
  }
  for (const auto& c : r->channels) {
    if (c.removed_heading_offset_deg)
      std::printf("constant heading offset of %s (A - B): %+.3f deg (removed)\n", c.pair.a.c_str(),
                  *c.removed_heading_offset_deg);
    const auto& s = c.diff;
    const double k = c.angle ? 1000 : 1;  // mdeg/s for angles
    std::printf("%-16s %8zu %10.4f %10.4f %10.4f %10.4f %12.5g %12.5g%s\n", c.pair.label().c_str(),
                s.n, s.rmse, s.mean, s.std, s.max_abs, c.trend_a * k, c.trend_b * k,
                c.angle ? "  (deg; trends mdeg/s)" : "");
    if (o.window_s > 0) {
      std::printf("  %-10s %12s %10s %12s %10s %10s\n", "window_s", "mean A", "STD A", "mean B",
                  "STD B", "mean d");
      const bool heading = attitude::isHeadingColumn(c.pair.a);
      auto wrap360 = [&](double m) { return c.angle ? std::fmod(std::fmod(m, 360) + 360, 360) : m; };
      for (const auto& w : c.windows)
        std::printf("  %-10.1f %12.4f %10.4f %12.4f %10.4f %10.4f\n", w.t1_s - r->t_first_s,
                    heading ? wrap360(w.a.mean) : w.a.mean, w.a.std,
                    heading ? wrap360(w.b.mean) : w.b.mean, w.b.std, w.d.mean);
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
