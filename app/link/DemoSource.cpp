// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/DemoSource.h"

#include <algorithm>

#include "sim/VirtualDevice.h"

namespace rimu::link {

namespace {
// Device seconds produced per step, and wall time one tick may spend
// catching up (the prefill): the pipeline thread stays responsive to close().
constexpr double kStep_s = 0.25;
constexpr qint64 kTickBudget_ms = 40;
}  // namespace

DemoSource::DemoSource(const SourceSpec& spec, QObject* parent) : Source(parent), spec_(spec) {
  timer_.setTimerType(Qt::PreciseTimer);
  timer_.setInterval(10);
  connect(&timer_, &QTimer::timeout, this, &DemoSource::tick);
}

DemoSource::~DemoSource() = default;

QString DemoSource::describe() const {
  return tr("demo device (%1 profile, x%2)").arg(spec_.profile).arg(spec_.speed);
}

void DemoSource::open() {
  sim::SimConfig cfg = sim::defaultConfig();
  if (!spec_.sim_config_json.empty()) {
    auto c = sim::parseConfig(spec_.sim_config_json);
    if (!c) {
      emit failed(tr("demo device: simulator configuration: %1")
                      .arg(QString::fromStdString(c.error().message)));
      return;
    }
    cfg = std::move(*c);
  }
  sim::SimOptions opt;
  opt.profile = spec_.profile.toStdString();
  opt.seed = spec_.seed;
  opt.faults = spec_.faults;
  opt.duration_s = spec_.duration_s > 0 ? spec_.duration_s : 24 * 3600.0;
  auto simulator = sim::Simulator::create(cfg, opt);
  if (!simulator) {
    emit failed(tr("demo device: %1").arg(QString::fromStdString(simulator.error().message)));
    return;
  }
  dev_ = std::make_unique<sim::VirtualDevice>(std::move(*simulator), cfg, opt);
  clock_.start();
  timer_.start();
  emit opened();
  tick();
}

void DemoSource::close() {
  timer_.stop();
  dev_.reset();
}

void DemoSource::write(const QByteArray& bytes) {
  if (dev_)
    dev_->receive(reinterpret_cast<const uint8_t*>(bytes.constData()), size_t(bytes.size()));
}

void DemoSource::tick() {
  if (!dev_) return;
  const double target = spec_.prefill_s + double(clock_.nsecsElapsed()) * 1e-9 * spec_.speed;
  QElapsedTimer budget;
  budget.start();
  bool more = true;
  while (more && dev_->time_s() < target && budget.elapsed() < kTickBudget_ms) {
    buf_.clear();
    more = dev_->produce(std::min(target, dev_->time_s() + kStep_s), buf_);
    if (sink_ && !buf_.empty()) sink_->onBytes(buf_.data(), buf_.size());
  }
  if (!more) {
    timer_.stop();
    emit finished(tr("demo device: end of its %1 s run").arg(dev_->simulator().duration_s()));
  }
}

}  // namespace rimu::link
