// SPDX-License-Identifier: GPL-3.0-or-later
#include "link/SerialSource.h"

#include <QLoggingCategory>
#include <QSerialPortInfo>
#include <algorithm>

namespace rimu::link {

Q_LOGGING_CATEGORY(lcSerial, "rimu.link.serial")

namespace {
constexpr quint16 kStVid = 0x0483;
constexpr quint16 kStVcpPid = 0x5740;
// Reopen attempts after the device went away: often enough to catch a
// board's USB re-enumeration (about a second), rarely enough to cost nothing.
constexpr int kRetryMs = 1000;
}  // namespace

bool isStVcp(quint16 vid, quint16 pid) { return vid == kStVid && pid == kStVcpPid; }

std::vector<PortEntry> listPorts() {
  std::vector<PortEntry> out;
  for (const QSerialPortInfo& p : QSerialPortInfo::availablePorts()) {
    PortEntry e;
    e.path = p.systemLocation();
    e.stVcp = p.hasVendorIdentifier() && p.hasProductIdentifier() &&
              isStVcp(p.vendorIdentifier(), p.productIdentifier());
    QString what = e.stVcp ? QObject::tr("RIMU cube (ST VCP 0483:5740)") : p.description();
    if (what.isEmpty() && p.hasVendorIdentifier())
      what = QStringLiteral("%1:%2")
                 .arg(p.vendorIdentifier(), 4, 16, QChar('0'))
                 .arg(p.productIdentifier(), 4, 16, QChar('0'));
    e.label = what.isEmpty() ? p.portName() : p.portName() + QStringLiteral(" - ") + what;
    out.push_back(e);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const PortEntry& a, const PortEntry& b) { return a.stVcp > b.stVcp; });
  return out;
}

SerialSource::SerialSource(const SourceSpec& spec, QObject* parent)
    : Source(parent), spec_(spec), port_(this) {
  connect(&port_, &QSerialPort::readyRead, this, [this] {
    const QByteArray b = port_.readAll();
    if (sink_ && !b.isEmpty())
      sink_->onBytes(reinterpret_cast<const uint8_t*>(b.constData()), size_t(b.size()));
  });
  connect(&port_, &QSerialPort::errorOccurred, this, &SerialSource::onError);
  retry_.setInterval(kRetryMs);
  connect(&retry_, &QTimer::timeout, this, [this] {
    if (tryOpen()) {
      qCInfo(lcSerial, "%s: open again", qPrintable(spec_.path));
      retry_.stop();
      emit opened();
    }
  });
}

QString SerialSource::describe() const { return tr("serial %1").arg(spec_.path); }

bool SerialSource::tryOpen() {
  port_.setPortName(spec_.path);
  if (!port_.open(QIODevice::ReadWrite)) return false;
  port_.setBaudRate(spec_.baud);  // pty and USB VCP ignore it
  return true;
}

void SerialSource::open() {
  if (!tryOpen()) {
    emit failed(tr("serial %1: cannot open: %2").arg(spec_.path, port_.errorString()));
    return;
  }
  emit opened();
}

void SerialSource::close() {
  retry_.stop();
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
  port_.close();
  if (spec_.reconnect) {
    retry_.start();
    emit reconnecting(tr("serial %1: %2; reconnecting").arg(spec_.path, why));
  } else {
    emit failed(tr("serial %1: %2").arg(spec_.path, why));
  }
}

}  // namespace rimu::link
