// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/ReplaySource.h"

#include <QDir>
#include <QFileInfo>
#include <QLoggingCategory>
#include <algorithm>

#include "formats/FormatDetect.h"
#include "record/RecordingReader.h"

namespace rimu::link {

namespace {
Q_LOGGING_CATEGORY(lcReplay, "rimu.link.replay", QtWarningMsg)

constexpr qint64 kChunk = 4 * 1024;
constexpr qint64 kMaxPerTick = 4 * 1024 * 1024;  // bytes per 10 ms tick at most
constexpr qint64 kProbe = 256 * 1024;

// The device times of what a decoder emits.
class TimeSink final : public FrameSink {
 public:
  double first = std::numeric_limits<double>::quiet_NaN();
  double last = std::numeric_limits<double>::quiet_NaN();
  void see(double t) {
    if (!(t >= first)) first = std::isnan(first) ? t : std::min(first, t);
    if (!(t <= last)) last = std::isnan(last) ? t : std::max(last, t);
  }
  void onDeviceInfo(const DeviceInfo& i) override { see(i.t_s); }
  void onSensorFrame(const SensorFrame& f) override { see(f.t_s); }
  void onStimSample(const StimSample& s) override { see(s.t_s); }
  void onAhrsSample(const AhrsSample& a) override { see(a.t_s); }
  void onImuSample(const ImuSample& s) override { see(s.t_s); }
};

QString resolve(const QString& path) {
  // A session directory's manifest names the stream; a directory may hold one
  // recording (record/RecordingReader.h, as every reader resolves it).
  if (auto r = record::resolveRecording(path.toStdString()))
    return QString::fromStdString(r->stream);
  // A session directory with a damaged manifest: its stream is still there.
  if (QFileInfo(path).isDir()) return QDir(path).filePath(QString::fromLatin1(record::kStreamName));
  return path;
}
}  // namespace

ReplaySource::ReplaySource(const SourceSpec& spec, QObject* parent)
    : Source(parent), spec_(spec), path_(resolve(spec.path)), file_(path_), speed_(spec.speed) {
  timer_.setInterval(10);
  connect(&timer_, &QTimer::timeout, this, &ReplaySource::tick);
}

ReplaySource::~ReplaySource() = default;

QString ReplaySource::describe() const {
  const QString x = speed_ > 0 && std::isfinite(speed_) ? QStringLiteral("x%1").arg(speed_)
                                                        : QStringLiteral("max speed");
  return tr("replay %1 (%2)").arg(QFileInfo(path_).fileName(), x);
}

std::unique_ptr<Decoder> ReplaySource::makeDecoder() const {
  return formats::makeDecoder(format_, formats::DecoderOptions{});
}

void ReplaySource::newClock() {
  clockDec_ = makeDecoder();
  if (!header_.isEmpty()) {
    TimeSink none;
    clockDec_->feed(reinterpret_cast<const uint8_t*>(header_.constData()), size_t(header_.size()),
                    none);
  }
}

double ReplaySource::probe(qint64 offset, bool last) {
  QFile f(path_);
  if (!f.open(QIODevice::ReadOnly) || !f.seek(offset)) return std::nan("");
  QByteArray b = f.read(kProbe);
  if (!header_.isEmpty() && offset > 0) {
    // A text format from the middle: the header, then from the next line on.
    const int nl = b.indexOf('\n');
    b = nl < 0 ? QByteArray() : header_ + b.mid(nl + 1);
  }
  auto d = makeDecoder();
  TimeSink s;
  d->feed(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()), s);
  d->finish(s);
  return last ? s.last : s.first;
}

void ReplaySource::open() {
  if (!file_.open(QIODevice::ReadOnly)) {
    emit failed(tr("replay %1: cannot open: %2").arg(path_, file_.errorString()));
    return;
  }
  const QByteArray head = file_.peek(64 * 1024);
  const auto* h = reinterpret_cast<const uint8_t*>(head.constData());
  const auto fmt = formats::identifyFormat(h, size_t(head.size()), formats::Format::Auto);
  if (!fmt) {
    file_.close();
    emit failed(tr("replay %1: %2").arg(path_, QString::fromStdString(fmt.error().message)));
    return;
  }
  format_ = *fmt;
  header_ = head.left(qsizetype(formats::textHeaderLength(format_, h, size_t(head.size()))));
  sendHeader_ = false;
  if (format_ == formats::Format::Stim300) {
    start_s_ = 0;  // no absolute time: the counter's, from the first datagram
    end_s_ = std::numeric_limits<double>::quiet_NaN();
  } else {
    start_s_ = probe(0, false);
    end_s_ = probe(std::max<qint64>(0, file_.size() - kProbe), true);
  }
  newClock();
  t_s_ = anchor_s_ = std::numeric_limits<double>::quiet_NaN();
  clock_.start();
  if (!paused_) timer_.start();
  qCInfo(lcReplay, "%s: %s, %.3f .. %.3f s", qPrintable(path_),
         formats::formatName(format_).c_str(), start_s_, end_s_);
  emit opened();
  if (!paused_) tick();
}

void ReplaySource::close() {
  timer_.stop();
  file_.close();
  atEnd_ = false;
}

void ReplaySource::reanchor() {
  anchor_s_ = t_s_;
  clock_.restart();
}

void ReplaySource::play() {
  if (atEnd_) {  // after the end: again from the beginning
    paused_ = false;
    seek(std::isfinite(start_s_) ? start_s_ : 0.0);
    return;
  }
  if (!paused_) return;
  paused_ = false;
  reanchor();
  if (file_.isOpen()) timer_.start();
}

void ReplaySource::pause() {
  paused_ = true;
  timer_.stop();
}

void ReplaySource::setSpeed(double x) {
  speed_ = x;
  reanchor();
}

void ReplaySource::seek(double t_s) {
  if (!file_.isOpen() || std::isnan(t_s) || format_ == formats::Format::Stim300) return;
  // The last offset whose first packet is at or before t_s.
  qint64 lo = 0, hi = file_.size();
  while (hi - lo > 4096) {
    const qint64 mid = lo + (hi - lo) / 2;
    const double t = probe(mid, false);
    if (std::isnan(t) || t > t_s)
      hi = mid;
    else
      lo = mid;
  }
  file_.seek(lo);
  if (!header_.isEmpty()) {
    // Text: from the next whole line (the first one when lo is 0), after the header.
    if (lo == 0) {
      file_.seek(header_.size());
    } else {
      file_.readLine();
    }
    sendHeader_ = true;
  }
  atEnd_ = false;
  newClock();
  t_s_ = std::nan("");
  anchor_s_ = std::nan("");
  emit seeked(t_s);
  if (!paused_) timer_.start();
}

void ReplaySource::tick() {
  if (!file_.isOpen() || !sink_ || paused_ || atEnd_) return;
  const bool paced = speed_ > 0 && std::isfinite(speed_);
  qint64 sent = 0;
  char buf[kChunk];
  TimeSink ts;
  if (sendHeader_) {  // a fresh decoder after a seek: the text format's header first
    sendHeader_ = false;
    sink_->onBytes(reinterpret_cast<const uint8_t*>(header_.constData()), size_t(header_.size()));
  }
  while (sent < kMaxPerTick) {
    if (std::isnan(anchor_s_) && !std::isnan(t_s_)) reanchor();
    if (paced && !std::isnan(anchor_s_) &&
        t_s_ >= anchor_s_ + double(clock_.nsecsElapsed()) * 1e-9 * speed_)
      return;  // ahead of the clock
    const qint64 n = file_.read(buf, kChunk);
    if (n <= 0) {
      // The file stays open: a seek or play goes on after the end.
      timer_.stop();
      atEnd_ = true;
      emit finished(tr("replay %1: end of file").arg(QFileInfo(path_).fileName()));
      return;
    }
    clockDec_->feed(reinterpret_cast<const uint8_t*>(buf), size_t(n), ts);
    if (!std::isnan(ts.last)) t_s_ = ts.last;
    sink_->onBytes(reinterpret_cast<const uint8_t*>(buf), size_t(n));
    sent += n;
  }
}

}  // namespace rimu::link
