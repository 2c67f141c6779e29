// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/MagCalCollector.h"

#include <QDateTime>
#include <QMetaObject>
#include <QTimer>

namespace rimu::station {

namespace {
constexpr int kWorkMs = 500;         // snapshot rebuild period
constexpr int64_t kAutoFitMs = 2000;  // automatic fit period while points arrive
Eigen::Vector3d v3(const Vec3& v) { return {v[0], v[1], v[2]}; }
}  // namespace

MagCalCollector::MagCalCollector(QObject* parent) : QObject(parent) {
  worker_ = new QObject;
  auto* timer = new QTimer(worker_);  // moves with its parent
  timer->setInterval(kWorkMs);
  worker_->moveToThread(&thread_);
  connect(timer, &QTimer::timeout, worker_, [this] { work(fitRequested_.exchange(false)); });
  connect(&thread_, &QThread::started, timer, qOverload<>(&QTimer::start));
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  thread_.setObjectName("magcal");
  thread_.start(QThread::LowPriority);
}

MagCalCollector::~MagCalCollector() {
  thread_.quit();
  thread_.wait();
}

void MagCalCollector::onDeviceInfo(const DeviceInfo& info) {
  std::lock_guard lock(mu_);
  const int n = int(info.boards.size());  // once a second: cheap to redo
  auto m = fusion::Mounting::fromDeviceInfo(info);
  mounting_ = m ? *m : fusion::Mounting::defaultCube(n);
}

void MagCalCollector::add(size_t index, const std::string& name, const Eigen::Vector3d& v) {
  if (sources_.size() <= index) sources_.resize(index + 1);
  Source& s = sources_[index];
  if (s.name.empty()) s.name = name;
  if (!s.pts.empty() && (s.pts.back() - v).norm() < kMinSpacing_uT) return;
  if (s.pts.size() >= kMaxPoints) {  // thin by half: the coverage stays
    size_t j = 0;
    for (size_t i = 0; i < s.pts.size(); i += 2) s.pts[j++] = s.pts[i];
    s.pts.resize(j);
  }
  s.pts.push_back(v);
  ++s.added;
}

void MagCalCollector::onSensorFrame(const SensorFrame& f) {
  std::lock_guard lock(mu_);
  if (mounting_.boards.size() < size_t(f.n_boards))
    mounting_ = fusion::Mounting::defaultCube(f.n_boards);
  for (int b = 0; b < f.n_boards; ++b) {
    const BoardSample& s = f.boards[size_t(b)];
    const Eigen::Vector3d m = v3(s.mag_uT);
    if (!s.has(kMagFresh) || s.has(kBoardError) || s.has(kMagClip) || !m.allFinite()) continue;
    add(size_t(b), "b" + std::to_string(b + 1), mounting_.boards[size_t(b)].R_bm * m);
  }
}

void MagCalCollector::onAhrsSample(const AhrsSample& s) {
  const Eigen::Vector3d m = v3(s.mag_uT);
  if (!(s.status & 0x02) || !m.allFinite()) return;  // bit1: field valid (Frames.h)
  std::lock_guard lock(mu_);
  add(size_t(kMaxBoards), "ahrs", m);  // after every possible board
}

void MagCalCollector::requestFit() {
  fitRequested_ = true;
  QMetaObject::invokeMethod(worker_, [this] { work(fitRequested_.exchange(false)); },
                            Qt::QueuedConnection);
}

void MagCalCollector::clear() {
  {
    std::lock_guard lock(mu_);
    for (auto& s : sources_) {
      s.pts.clear();
      ++s.added;
    }
  }  // the worker drops the fits of emptied sources
  QMetaObject::invokeMethod(worker_, [this] { work(false); }, Qt::QueuedConnection);
}

void MagCalCollector::setThresholds(const attitude::MagCalThresholds& th) {
  std::lock_guard lock(mu_);
  th_ = th;
}

widgets::MagCalSnapshot MagCalCollector::snapshot() const {
  std::lock_guard lock(snapMu_);
  return snap_;
}

void MagCalCollector::work(bool fitNow) {
  std::vector<Source> copy;
  attitude::MagCalThresholds th;
  {
    std::lock_guard lock(mu_);
    bool changed = shownAt_.size() != sources_.size();
    for (size_t i = 0; i < sources_.size() && !changed; ++i)
      changed = sources_[i].added != shownAt_[i];
    if (!changed && !fitNow) return;
    copy = sources_;
    th = th_;
  }
  const int64_t now = QDateTime::currentMSecsSinceEpoch();
  const bool autoFit = now - lastFit_ms_ >= kAutoFitMs;
  fits_.resize(copy.size());
  shownAt_.assign(copy.size(), 0);
  widgets::MagCalSnapshot snap;
  snap.thresholds = th;
  for (size_t i = 0; i < copy.size(); ++i) {
    const Source& src = copy[i];
    shownAt_[i] = src.added;
    if (src.name.empty()) continue;  // a board index never seen
    Fit& fit = fits_[i];
    if (src.pts.empty()) {
      fit = Fit{};
    } else if (fitNow || (autoFit && fit.at != src.added)) {
      auto r = attitude::fitMagCalibration(src.pts, th);
      fit.at = src.added;
      fit.have = bool(r);
      if (r) {
        fit.cal = *r;
        fit.error.clear();
      } else {
        fit.error = r.error().message;
      }
    }
    widgets::MagSourceSnapshot s;
    s.name = src.name;
    s.samples = src.pts.size();
    s.have_fit = fit.have;
    s.cal = fit.cal;
    s.error = fit.error;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    if (fit.have) {
      centre = fit.cal.hard_iron_uT;
    } else if (!src.pts.empty()) {
      for (const auto& p : src.pts) centre += p;
      centre /= double(src.pts.size());
    }
    size_t hit = 0;
    // Unresolved directions (a field that never turned) visit no cell.
    const bool resolved = !fit.have || fit.cal.directions_resolved;
    for (const auto& p : src.pts) {
      if (!resolved) break;
      const Eigen::Vector3d d = fit.have ? fit.cal.apply(p) : Eigen::Vector3d(p - centre);
      if (d.norm() < 1e-9) continue;
      uint32_t& c = s.cells[size_t(attitude::sphereCell(d.normalized()))];
      if (c++ == 0) ++hit;
    }
    s.live_coverage_pct = 100.0 * double(hit) / double(s.cells.size());
    const size_t step = std::max<size_t>(1, (src.pts.size() + kMaxDisplay - 1) / kMaxDisplay);
    for (size_t k = 0; k < src.pts.size(); k += step) {
      s.raw_uT.push_back(src.pts[k]);
      if (fit.have) s.corrected_uT.push_back(fit.cal.apply(src.pts[k]));
    }
    snap.sources.push_back(std::move(s));
  }
  if (fitNow || autoFit) lastFit_ms_ = now;
  snap.version = ++version_;
  std::lock_guard lock(snapMu_);
  snap_ = std::move(snap);
}

}  // namespace rimu::station
