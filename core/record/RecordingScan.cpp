// SPDX-License-Identifier: GPL-3.0-or-later
#include "record/RecordingScan.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "formats/FormatDetect.h"
#include "protocol/rimu_protocol.h"
#include "record/RecordingReader.h"

namespace rimu::record {

namespace {

struct Welford {
  uint64_t n = 0;
  double mean = 0, m2 = 0, mn = 0, mx = 0;
  void add(double x) {
    if (n == 0) mn = mx = x;
    mn = std::min(mn, x);
    mx = std::max(mx, x);
    ++n;
    const double d = x - mean;
    mean += d / double(n);
    m2 += d * (x - mean);
  }
  TempStats stats() const {
    TempStats s;
    s.n = n;
    if (n == 0) return s;
    s.min_degC = mn;
    s.max_degC = mx;
    s.mean_degC = mean;
    s.std_degC = n > 1 ? std::sqrt(m2 / double(n - 1)) : 0.0;
    return s;
  }
};

class ScanSink : public FrameSink {
 public:
  explicit ScanSink(RecordingScan* s) : s_(s) {}
  void onDeviceInfo(const DeviceInfo& info) override {
    if (!s_->have_info) {
      s_->have_info = true;
      s_->info = info;
    }
  }
  void onSensorFrame(const SensorFrame& f) override {
    seen(f.t_s);
    ++s_->frames;
    if (board_.size() < f.boards.size()) {
      board_.resize(f.boards.size());
      raw_.resize(f.boards.size());
    }
    for (size_t b = 0; b < f.boards.size(); ++b) {
      const double T = f.boards[b].temp_degC;
      if (!std::isfinite(T)) continue;
      all_.add(T);
      board_[b].add(T);
      auto& h = raw_[b];
      // One point a second at most; thinned to kHistoryPoints at the end.
      if (h.empty() || f.t_s >= h.back().t_s + 1.0) h.push_back({f.t_s, T});
      if (h.size() >= 4 * kHistoryPoints) thin(h);
    }
  }
  void onStimSample(const StimSample& s) override { seen(s.t_s); }
  void onAhrsSample(const AhrsSample& a) override { seen(a.t_s); }
  void onImuSample(const ImuSample& i) override {
    seen(i.t_s);
    ++s_->frames;
  }
  void finish() {
    s_->all = all_.stats();
    for (auto& w : board_) s_->board.push_back(w.stats());
    for (auto& h : raw_) {
      while (h.size() > kHistoryPoints) thin(h);
      s_->history.push_back(std::move(h));
    }
  }

 private:
  static void thin(std::vector<TempPoint>& h) {
    size_t j = 0;
    for (size_t i = 0; i < h.size(); i += 2) h[j++] = h[i];
    h.resize(j);
  }
  void seen(double t) {
    if (!std::isfinite(t)) return;
    if (!any_) {
      s_->t_first_s = s_->t_last_s = t;
      any_ = true;
    }
    s_->t_first_s = std::min(s_->t_first_s, t);
    s_->t_last_s = std::max(s_->t_last_s, t);
  }
  RecordingScan* s_;
  bool any_ = false;
  Welford all_;
  std::vector<Welford> board_;
  std::vector<std::vector<TempPoint>> raw_;
};

}  // namespace

Result<RecordingScan> scanRecording(const std::string& path) {
  auto in = record::RecordingReader::open(path, formats::Format::Auto, formats::DecoderOptions{});
  if (!in) return in.error();
  RecordingScan scan;
  scan.path = path;
  scan.format = formats::formatName(in->format());
  ScanSink sink(&scan);
  if (auto st = in->decodeInto(sink); !st) return st.error();
  sink.finish();
  scan.stats = in->decoder().stats();
  if (scan.frames == 0 && !(scan.t_last_s > scan.t_first_s))
    return Error{path + ": no data frames decoded"};
  return scan;
}

}  // namespace rimu::record
