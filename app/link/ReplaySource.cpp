// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/ReplaySource.h"

#include <QFileInfo>

#include "formats/FormatDetect.h"

namespace rimu::link {

namespace {
constexpr qint64 kChunk = 16 * 1024;
constexpr qint64 kMaxPerTick = 4 * 1024 * 1024;  // bytes per 10 ms tick at most
}  // namespace

ReplaySource::ReplaySource(const SourceSpec& spec, QObject* parent)
    : Source(parent), spec_(spec), file_(spec.path) {
  timer_.setInterval(10);
  connect(&timer_, &QTimer::timeout, this, &ReplaySource::tick);
}

QString ReplaySource::describe() const {
  return tr("replay %1 (x%2)").arg(QFileInfo(spec_.path).fileName()).arg(spec_.speed);
}

void ReplaySource::open() {
  if (!file_.open(QIODevice::ReadOnly)) {
    emit failed(tr("replay %1: cannot open: %2").arg(spec_.path, file_.errorString()));
    return;
  }
  const QByteArray head = file_.peek(64 * 1024);
  const auto fmt = formats::detectFormat(reinterpret_cast<const uint8_t*>(head.constData()),
                                         size_t(head.size()));
  if (fmt != formats::Format::Rimu) {
    file_.close();
    emit failed(tr("replay %1: not a RIMU recording (looks like %2); convert it with rimu decode")
                    .arg(spec_.path, QString::fromStdString(formats::formatName(fmt))));
    return;
  }
  t0_s_ = std::numeric_limits<double>::quiet_NaN();
  clock_.start();
  timer_.start();
  emit opened();
  tick();
}

void ReplaySource::close() {
  timer_.stop();
  file_.close();
}

void ReplaySource::tick() {
  if (!file_.isOpen() || !sink_) return;
  qint64 sent = 0;
  char buf[kChunk];
  while (sent < kMaxPerTick) {
    const double t = sink_->deviceTime_s();
    if (std::isnan(t0_s_) && !std::isnan(t)) {
      t0_s_ = t;
      clock_.restart();
    }
    if (!std::isnan(t0_s_) && t >= t0_s_ + double(clock_.nsecsElapsed()) * 1e-9 * spec_.speed)
      return;  // ahead of the clock
    const qint64 n = file_.read(buf, kChunk);
    if (n <= 0) {
      timer_.stop();
      file_.close();
      emit finished(tr("replay %1: end of file").arg(QFileInfo(spec_.path).fileName()));
      return;
    }
    sink_->onBytes(reinterpret_cast<const uint8_t*>(buf), size_t(n));
    sent += n;
  }
}

}  // namespace rimu::link
