// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/SerialSource.h"

#include <QFileInfo>
#include <QLoggingCategory>
#include <QSerialPortInfo>
#include <algorithm>

namespace rimu::link {

Q_LOGGING_CATEGORY(lcSerial, "rimu.link.serial")

namespace {
constexpr quint16 kStVid = 0x0483;
constexpr quint16 kStVcpPid = 0x5740;
constexpr int kWatchdogMs = 250;
}  // namespace

bool isStVcp(quint16 vid, quint16 pid) { return vid == kStVid && pid == kStVcpPid; }

std::vector<PortEntry> portList(const std::vector<PortDescription>& ports) {
  std::vector<PortEntry> out;
  for (const PortDescription& p : ports) {
    PortEntry e;
    e.path = p.systemLocation;
    e.stVcp = p.hasIds && isStVcp(p.vid, p.pid);
    QString what = e.stVcp ? QObject::tr("RIMU cube (ST VCP 0483:5740)") : p.description;
    if (what.isEmpty() && p.hasIds)
      what = QStringLiteral("%1:%2").arg(p.vid, 4, 16, QChar('0')).arg(p.pid, 4, 16, QChar('0'));
    e.label = what.isEmpty() ? p.portName : p.portName + QStringLiteral(" - ") + what;
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const PortEntry& a, const PortEntry& b) { return a.stVcp > b.stVcp; });
  return out;
}

std::vector<PortEntry> listPorts() {
  std::vector<PortDescription> ports;
  for (const QSerialPortInfo& p : QSerialPortInfo::availablePorts()) {
    PortDescription d;
    d.portName = p.portName();
    d.systemLocation = p.systemLocation();
    d.description = p.description();
    d.hasIds = p.hasVendorIdentifier() && p.hasProductIdentifier();
    d.vid = p.vendorIdentifier();
    d.pid = p.productIdentifier();
    ports.push_back(d);
  }
  return portList(ports);
}

SerialSource::SerialSource(const SourceSpec& spec, QObject* parent)
    : Source(parent), spec_(spec), port_(this) {
  connect(&port_, &QSerialPort::readyRead, this, [this] {
    const QByteArray b = port_.readAll();
    if (!b.isEmpty()) lastData_.restart();
    if (sink_ && !b.isEmpty())
      sink_->onBytes(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()));
  });
  connect(&port_, &QSerialPort::errorOccurred, this, &SerialSource::onError);
  // Reopen attempts after the device went away: often enough to catch a
  // board's USB re-enumeration (about a second), rarely enough to cost nothing.
  retry_.setInterval(kRetryMs);
  connect(&retry_, &QTimer::timeout, this, [this] {
    if (tryOpen()) {
      qCInfo(lcSerial, "%s: open again", qPrintable(spec_.path));
      retry_.stop();
      ++reconnects_;
      status_ = tr("serial %1: connected again").arg(spec_.path);
      emit opened();
    }
  });
  watchdog_.setInterval(kWatchdogMs);
  connect(&watchdog_, &QTimer::timeout, this, [this] {
    if (port_.isOpen() && spec_.silence_s > 0 && lastData_.isValid() &&
        double(lastData_.elapsed()) > spec_.silence_s * 1000.0)
      linkDown(tr("no data for %1 s").arg(spec_.silence_s));
  });
}

QString SerialSource::describe() const { return tr("serial %1").arg(spec_.path); }

bool SerialSource::tryOpen() {
  // Qt reads a name without a leading '/' as one in /dev ("ttyACM0"); a
  // relative path typed by the user ("cube", "./cube", "run/cube") is a file
  // here: make it absolute.
  QString name = spec_.path;
  if (!name.startsWith('/') && (name.contains('/') || QFileInfo::exists(name)))
    name = QFileInfo(name).absoluteFilePath();
  port_.setPortName(name);
  if (!port_.open(QIODevice::ReadWrite)) return false;
  port_.setBaudRate(spec_.baud);  // pty and USB VCP ignore it
  // What the OS queued before we listened is stale (a pty keeps its last
  // few KiB while nobody reads): start with what the device sends now.
  port_.clear(QSerialPort::Input);
  lastData_.start();
  watchdog_.start();
  return true;
}

void SerialSource::open() {
  if (!tryOpen()) {
    status_ = tr("serial %1: cannot open: %2").arg(spec_.path, port_.errorString());
    emit failed(status_);
    return;
  }
  status_ = tr("serial %1: connected").arg(spec_.path);
  emit opened();
}

void SerialSource::close() {
  retry_.stop();
  watchdog_.stop();
  if (port_.isOpen()) port_.close();
}

void SerialSource::write(const QByteArray& bytes) {
  if (port_.isOpen()) port_.write(bytes);
}

void SerialSource::onError(QSerialPort::SerialPortError e) {
  // Pseudo-terminals refuse modem-control ioctls (DTR/RTS, pin status):
  // UnsupportedOperationError is never fatal. Open errors are reported by open().
  if (e == QSerialPort::NoError || e == QSerialPort::UnsupportedOperationError ||
      e == QSerialPort::TimeoutError || !port_.isOpen())
    return;
  // A pulled USB cable is a ResourceError; a pseudo-terminal whose master
  // closed (the simulator quit) fails the next read: a ReadError.
  const bool gone = e == QSerialPort::ResourceError || e == QSerialPort::ReadError;
  const QString why = gone ? tr("the device went away (unplugged?)") : port_.errorString();
  qCInfo(lcSerial, "%s: error %d (%s)", qPrintable(spec_.path), int(e),
         qPrintable(port_.errorString()));
  linkDown(why);
}

void SerialSource::linkDown(const QString& why) {
  watchdog_.stop();
  if (port_.isOpen()) port_.close();
  if (spec_.reconnect) {
    retry_.start();
    status_ =
        tr("serial %1: %2; reconnecting every %3 s").arg(spec_.path, why).arg(kRetryMs / 1000.0);
    emit reconnecting(status_);
  } else {
    status_ = tr("serial %1: %2").arg(spec_.path, why);
    emit failed(status_);
  }
}

}  // namespace rimu::link
