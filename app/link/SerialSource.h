// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// A serial port by path: a USB virtual COM port (/dev/ttyACM0), a
// pseudo-terminal or its symlink (rimu simulate --pty --link PATH).
// QSerialPortInfo does not list pseudo-terminals, so the path is opened by
// name (setPortName keeps paths that start with '/'). The baud rate is set
// but means nothing to a USB VCP or a pty.
//
// When the device goes away (USB unplugged, the simulator restarted: a
// ResourceError) the source says so once and, with SourceSpec::reconnect,
// tries the same path again every second, quietly, until it opens; a pty
// link re-created behind the same name is picked up the same way.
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

 private:
  void onError(QSerialPort::SerialPortError e);
  bool tryOpen();
  SourceSpec spec_;
  QSerialPort port_;
  QTimer retry_;
};

// One entry of the port list.
struct PortEntry {
  QString path;   // /dev/ttyACM0
  QString label;  // "ttyACM0 - RIMU cube (ST VCP 0483:5740)"
  bool stVcp = false;
};
// The ports QSerialPortInfo sees, ST virtual COM ports first.
std::vector<PortEntry> listPorts();
// STM32 USB CDC "Virtual COM Port": ST's vendor id 0x0483 and the VCP
// product id 0x5740 (STM32Cube USB device library, usbd_desc.c:
// USBD_VID 1155, USBD_PID_FS 22336), which the SensorTile firmware keeps.
bool isStVcp(quint16 vid, quint16 pid);

}  // namespace rimu::link
