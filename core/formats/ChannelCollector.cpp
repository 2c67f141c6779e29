// SPDX-License-Identifier: GPL-3.0-or-later
#include "formats/ChannelCollector.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "common/Statistics.h"
#include "formats/FrameTable.h"
#include "protocol/RimuDecoder.h"

namespace rimu::formats {

namespace {
const char* const kAxes[3] = {"x", "y", "z"};
constexpr int kRateProbe = 17;  // time stamps used to estimate an unknown rate

enum Which { kCube = 0, kStim = 1, kAhrs = 2, kImu = 3, kFused = 4 };
const char* const kSourceName[5] = {"cube boards", "STIM300", "AHRS", "IMU", "fused IMU"};

void triad(std::vector<std::string>& names, std::vector<std::string>& units,
           const std::string& prefix, const char* unit) {
  for (const char* a : kAxes) {
    names.push_back(prefix + "." + a);
    units.push_back(unit);
  }
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

bool globMatch(const std::string& pattern, const std::string& name) {
  // Iterative wildcard matching with backtracking to the last '*'.
  size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p;
      ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = n;
    } else if (star != std::string::npos) {
      p = star + 1;
      n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

Result<std::vector<std::string>> parseGlobs(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = list.find(',', start);
    std::string g =
        list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t a = g.find_first_not_of(" \t"), b = g.find_last_not_of(" \t");
    g = a == std::string::npos ? std::string() : g.substr(a, b - a + 1);
    if (g.empty())
      return Error{"channel list \"" + list +
                   "\": empty pattern (expected comma-separated globs like b*.gyr.*)"};
    out.push_back(g);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

struct ChannelCollector::Source {
  int which = 0;
  std::vector<std::string> names, units;
  std::vector<int> selected;  // indices into names
  std::vector<Column> cols;   // one per selected
  double period = 0;          // 0: unknown yet
  bool started = false, ended = false;
  double tFirst = 0, tLast = 0;
  int64_t slot = -1;
  std::vector<double> pendingT;
  std::vector<double> pendingV;  // selected values, row-major
};

ChannelCollector::ChannelCollector(CollectorOptions opt) : opt_(std::move(opt)) {
  auto g = parseGlobs(opt_.channels);
  if (g)
    globs_ = std::move(*g);
  else
    globError_ = g.error().message;
}

ChannelCollector::~ChannelCollector() {
  for (Source* s : sources_) delete s;
}

ChannelCollector::Source& ChannelCollector::source(int which, const std::vector<std::string>& names,
                                                   const std::vector<std::string>& units,
                                                   double nominal_hz,
                                                   const std::vector<double>& lsb) {
  for (Source* s : sources_)
    if (s->which == which) return *s;
  auto* s = new Source;
  sources_.push_back(s);
  s->which = which;
  s->names = names;
  s->units = units;
  for (size_t i = 0; i < names.size(); ++i) {
    bool sel = false;
    for (const auto& g : globs_) sel = sel || globMatch(g, names[i]);
    if (!sel) continue;
    s->selected.push_back(static_cast<int>(i));
    Column c;
    c.values = CompactSamples(i < lsb.size() ? lsb[i] : 0.0);
    c.name = names[i];
    c.unit = units[i];
    s->cols.push_back(std::move(c));
  }
  const double hz = opt_.rate_hz > 0 ? opt_.rate_hz : nominal_hz;
  if (hz > 0 && std::isfinite(hz)) s->period = 1.0 / hz;
  return *s;
}

void ChannelCollector::add(Source& s, double t, const double* v) {
  if (!std::isfinite(t)) {
    ++dropped_;
    return;
  }
  if (!haveT0_) {
    haveT0_ = true;
    t0_ = t;
  }
  if (t < t0_ + opt_.skip_s) return;
  if (s.selected.empty() || s.ended) return;
  if (s.period > 0) {
    place(s, t, v);
    return;
  }
  s.pendingT.push_back(t);
  for (int i : s.selected) s.pendingV.push_back(v[i]);
  if (static_cast<int>(s.pendingT.size()) >= kRateProbe) settle(s);
}

void ChannelCollector::settle(Source& s) {
  if (s.period <= 0) {
    const double period = medianPositiveStep(s.pendingT);
    if (std::isnan(period)) return;
    s.period = period;
  }
  // Re-place what was held; the rows were stored as selected values.
  const size_t w = s.selected.size();
  std::vector<double> t = std::move(s.pendingT);
  std::vector<double> v = std::move(s.pendingV);
  s.pendingT.clear();
  s.pendingV.clear();
  std::vector<double> row(s.names.size(), kNaN);
  for (size_t r = 0; r < t.size(); ++r) {
    for (size_t j = 0; j < w; ++j) row[static_cast<size_t>(s.selected[j])] = v[r * w + j];
    place(s, t[r], row.data());
  }
}

void ChannelCollector::place(Source& s, double t, const double* v) {
  if (s.ended) return;
  if (!s.started) {
    s.started = true;
    s.tFirst = t;
    s.slot = 0;
  } else {
    // Relative to the previous sample, so a clock a few ppm off the nominal
    // rate never accumulates into false gaps.
    const double steps = std::round((t - s.tLast) / s.period);
    if (!(steps >= 1)) {
      ++dropped_;
      return;
    }
    if ((steps - 1) * s.period > opt_.max_gap_s) {
      s.ended = true;
      warnings_.push_back(std::string(kSourceName[s.which]) + ": time jumps by " +
                          fmt(t - s.tLast) + " s at t = " + fmt(s.tLast) +
                          " s (more than max_gap_s = " + fmt(opt_.max_gap_s) +
                          " s); the rest of this source is ignored");
      return;
    }
    const auto missing = static_cast<uint64_t>(steps) - 1;
    for (Column& c : s.cols) {
      c.values.pushMissing(missing);
      c.missing += missing;
    }
    s.slot += static_cast<int64_t>(steps);
  }
  s.tLast = t;
  for (size_t j = 0; j < s.selected.size(); ++j)
    s.cols[j].values.push_back(v[static_cast<size_t>(s.selected[j])]);
}

void ChannelCollector::onDeviceInfo(const DeviceInfo& info) {
  if (!haveInfo_) {
    info_ = info;
    haveInfo_ = true;
    return;
  }
  if (info.rate_hz != info_.rate_hz && opt_.rate_hz <= 0) {
    for (Source* s : sources_) {
      if ((s->which == kCube || s->which == kStim) && s->started && !s->ended) {
        s->ended = true;
        warnings_.push_back(std::string(kSourceName[s->which]) + ": the rate changes from " +
                            fmt(info_.rate_hz) + " to " + fmt(info.rate_hz) + " Hz at t = " +
                            fmt(info.t_s) + " s; the rest of this source is ignored");
      }
    }
  }
}

void ChannelCollector::onSensorFrame(const SensorFrame& f) {
  if (!haveInfo_) {
    // Formats without DEVICE_INFO (ST DataLog, RIMU tables): the boards the
    // frame has; the rate comes from the time stamps.
    info_ = DeviceInfo{};
    info_.boards.resize(static_cast<size_t>(f.n_boards));
    haveInfo_ = true;
  }
  const int nb = static_cast<int>(info_.boards.size());
  Source* s = nullptr;
  for (Source* q : sources_)
    if (q->which == kCube) s = q;
  if (!s) {
    std::vector<std::string> names, units;
    std::vector<double> lsb;  // the counts' LSB of each channel (0: none, doubles)
    for (int b = 0; b < nb; ++b) {
      const std::string p = "b" + std::to_string(b + 1);
      triad(names, units, p + ".gyr", "rad/s");
      triad(names, units, p + ".acc", "m/s^2");
      triad(names, units, p + ".mag", "uT");
      names.push_back(p + ".temp");
      units.push_back("degC");
      const BoardLsb l = boardLsb(info_.boards[static_cast<size_t>(b)]);
      for (double v : {l.gyr_radps, l.acc_mps2, l.mag_uT}) lsb.insert(lsb.end(), 3, v);
      lsb.push_back(0.0);
    }
    s = &source(kCube, names, units, info_.rate_hz, lsb);
    for (const auto& n : names) available_.push_back(n);
  }
  std::vector<double>& row = row_;
  row.assign(static_cast<size_t>(nb) * 10, kNaN);
  for (int b = 0; b < nb && b < f.n_boards; ++b) {
    const BoardSample& bs = f.boards[static_cast<size_t>(b)];
    for (int k = 0; k < 3; ++k) {
      row[static_cast<size_t>(b * 10 + k)] = bs.gyr_radps[static_cast<size_t>(k)];
      row[static_cast<size_t>(b * 10 + 3 + k)] = bs.acc_mps2[static_cast<size_t>(k)];
      row[static_cast<size_t>(b * 10 + 6 + k)] = bs.mag_uT[static_cast<size_t>(k)];
    }
    row[static_cast<size_t>(b * 10 + 9)] = bs.temp_degC;
  }
  add(*s, f.t_s, row.data());
}

void ChannelCollector::onStimSample(const StimSample& st) {
  Source* s = nullptr;
  for (Source* q : sources_)
    if (q->which == kStim) s = q;
  const bool incl = !std::isnan(st.incl[0]);
  if (!s) {
    const bool incG = st.gyr_output == StimOutput::Increment;
    const bool incA = st.acc_output == StimOutput::Increment;
    const bool incI = st.incl_output == StimOutput::Increment;
    std::vector<std::string> names = stimChannelNames(incG, incA, incl);
    std::vector<std::string> units;
    for (int k = 0; k < 3; ++k) units.push_back(incG ? "rad" : "rad/s");
    for (int k = 0; k < 3; ++k) units.push_back(incA ? "m/s" : "m/s^2");
    if (incl)
      for (int k = 0; k < 3; ++k) units.push_back(incI ? "m/s" : "m/s^2");
    units.push_back("degC");
    s = &source(kStim, names, units, haveInfo_ ? info_.rate_hz : 0.0);
    for (const auto& n : names) available_.push_back(n);
  }
  double row[10];
  size_t i = 0;
  for (double v : st.gyr) row[i++] = v;
  for (double v : st.acc) row[i++] = v;
  if (s->names.size() == 10)
    for (double v : st.incl) row[i++] = v;
  row[i] = st.meanGyroTempDegC();
  add(*s, st.t_s, row);
}

void ChannelCollector::onAhrsSample(const AhrsSample& a) {
  Source* s = nullptr;
  for (Source* q : sources_)
    if (q->which == kAhrs) s = q;
  if (!s) {
    std::vector<std::string> names = {"ahrs.heading", "ahrs.pitch", "ahrs.roll"};
    std::vector<std::string> units = {"deg", "deg", "deg"};
    triad(names, units, "ahrs.mag", "uT");
    s = &source(kAhrs, names, units, haveInfo_ ? info_.ahrs_rate_hz : 0.0);
    for (const auto& n : names) available_.push_back(n);
  }
  const double row[6] = {a.heading_deg, a.pitch_deg, a.roll_deg,
                         a.mag_uT[0],   a.mag_uT[1], a.mag_uT[2]};
  add(*s, a.t_s, row);
}

void ChannelCollector::onImuSample(const ImuSample& im) {
  Source* s = nullptr;
  for (Source* q : sources_)
    if (q->which == kImu) s = q;
  if (!s) {
    std::vector<std::string> names, units;
    triad(names, units, "imu.gyr", "rad/s");
    triad(names, units, "imu.acc", "m/s^2");
    triad(names, units, "imu.mag", "uT");
    names.push_back("imu.temp");
    units.push_back("degC");
    s = &source(kImu, names, units, 0.0);
    for (const auto& n : names) available_.push_back(n);
  }
  double row[10];
  for (int k = 0; k < 3; ++k) {
    row[k] = im.gyr_radps[static_cast<size_t>(k)];
    row[3 + k] = im.acc_mps2[static_cast<size_t>(k)];
    row[6 + k] = im.mag_uT[static_cast<size_t>(k)];
  }
  row[9] = im.temp_degC;
  add(*s, im.t_s, row);
}

void ChannelCollector::onFusedSample(const FusedSample& fs) {
  Source* s = nullptr;
  for (Source* q : sources_)
    if (q->which == kFused) s = q;
  if (!s) {
    std::vector<std::string> names, units;
    triad(names, units, "fused.gyr", "rad/s");
    triad(names, units, "fused.acc", "m/s^2");
    triad(names, units, "fused.mag", "uT");
    s = &source(kFused, names, units, haveInfo_ ? info_.rate_hz : 0.0);
    for (const auto& n : names) available_.push_back(n);
  }
  double row[9];
  for (int k = 0; k < 3; ++k) {
    row[k] = fs.gyr_radps[static_cast<size_t>(k)];
    row[3 + k] = fs.acc_mps2[static_cast<size_t>(k)];
    row[6 + k] = fs.mag_uT[static_cast<size_t>(k)];
  }
  add(*s, fs.t_s, row);
}

Status ChannelCollector::finish() {
  if (!globError_.empty()) return Error{globError_};
  std::vector<Source*> order = sources_;
  std::sort(order.begin(), order.end(), [](Source* a, Source* b) { return a->which < b->which; });
  columns_.clear();
  bool anySelected = false;
  for (Source* s : order) {
    if (!s->pendingT.empty()) settle(s[0]);
    if (!s->selected.empty()) anySelected = true;
    if (!s->pendingT.empty())
      return Error{std::string(kSourceName[s->which]) +
                   ": cannot tell the sample rate from the time stamps (fewer than two "
                   "distinct times); give the rate"};
    if (!s->started) continue;
    for (Column& c : s->cols) {
      c.rate_hz = 1.0 / s->period;
      c.t0_s = s->tFirst;
      columns_.push_back(std::move(c));
    }
    s->cols.clear();
  }
  if (available_.empty()) return Error{"no samples were decoded"};
  if (!anySelected) {
    std::string all;
    for (const auto& n : available_) all += (all.empty() ? "" : ", ") + n;
    return Error{"no channel matches \"" + opt_.channels + "\" (the stream has: " + all + ")"};
  }
  if (columns_.empty())
    return Error{"no sample left after skipping the first " + fmt(opt_.skip_s) + " s"};
  return okStatus();
}

}  // namespace rimu::formats
