// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A serial port by path: a USB virtual COM port (/dev/ttyACM0), a
// pseudo-terminal or its symlink (rimu simulate --pty --link PATH).
// QSerialPortInfo does not list pseudo-terminals, so the path is opened by
// name (setPortName keeps paths that start with '/'). The baud rate is set
// but means nothing to a USB VCP or a pty.
//
// When the device goes away (USB unplugged, the simulator restarted: a
// ResourceError or ReadError) or goes silent (no byte for
// SourceSpec::silence_s: the data-silence watchdog; the device sends
// DEVICE_INFO at least once a second) the source says so once
// (reconnecting()) and, with SourceSpec::reconnect, tries the same path again
// every 0.5 s, quietly, until it opens (opened()); a pty link re-created
// behind the same name is picked up the same way. One status message per
// loss, never a storm.
#include <QElapsedTimer>
#include <QSerialPort>
#include <QTimer>

#include "link/Source.h"

namespace rimu::link {

class SerialSource final : public Source {
  Q_OBJECT
 public:
  explicit SerialSource(const SourceSpec& spec, QObject* parent = nullptr);
  void open() override;
  void close() override;
  QString describe() const override;
  void write(const QByteArray& bytes) override;

  // One line: "serial /dev/ttyACM0: connected", "...: reconnecting (no data for 3 s)".
  QString status() const { return status_; }
  int reconnects() const { return reconnects_; }
  static constexpr int kRetryMs = 500;

 private:
  void onError(QSerialPort::SerialPortError e);
  void linkDown(const QString& why);
  bool tryOpen();
  SourceSpec spec_;
  QSerialPort port_;
  QTimer retry_;
  QTimer watchdog_;
  QElapsedTimer lastData_;
  QString status_;
  int reconnects_ = 0;
};

// One entry of the port list.
struct PortEntry {
  QString path;   // /dev/ttyACM0
  QString label;  // "ttyACM0 - RIMU cube (ST VCP 0483:5740)"
  bool stVcp = false;
};
// What the system says of one port (QSerialPortInfo's fields), so the list
// can be built — and tested — from given descriptions.
struct PortDescription {
  QString portName;        // ttyACM0
  QString systemLocation;  // /dev/ttyACM0
  QString description;     // the USB product string, may be empty
  bool hasIds = false;
  quint16 vid = 0, pid = 0;
};
// The port list of these descriptions: ST virtual COM ports first (in the
// system's order), each labelled "NAME - WHAT" where WHAT is "RIMU cube (ST
// VCP 0483:5740)", else the description, else "vid:pid" in hex, else just NAME.
std::vector<PortEntry> portList(const std::vector<PortDescription>& ports);
// The ports QSerialPortInfo sees, ST virtual COM ports first.
std::vector<PortEntry> listPorts();
// STM32 USB CDC "Virtual COM Port": ST's vendor id 0x0483 and the VCP
// product id 0x5740 (STM32Cube USB device library, usbd_desc.c:
// USBD_VID 1155, USBD_PID_FS 22336), which the SensorTile firmware keeps.
bool isStVcp(quint16 vid, quint16 pid);

}  // namespace rimu::link
