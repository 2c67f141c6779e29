// SPDX-License-Identifier: GPL-3.0-or-later
// The serial port list: the ST virtual COM port is recognised by its USB
// ids, and pseudo-terminals are not listed (so the station lets the user
// type a path).
#include <fcntl.h>
#include <QTest>

#include <unistd.h>
#include <cstdlib>

#include "link/SerialSource.h"

using namespace rimu::link;

class TestPortList : public QObject {
  Q_OBJECT
 private slots:
  void recognisesTheStVirtualComPort() {
    QVERIFY(isStVcp(0x0483, 0x5740));
    QVERIFY(!isStVcp(0x0483, 0x374B));  // ST-LINK/V2-1, same vendor
    QVERIFY(!isStVcp(0x1A86, 0x5740));  // another vendor, same product id
  }

  // Issue 16: the order and the labels, on given descriptions (a CI machine
  // has no serial port, so listPorts() alone would test nothing).
  void putsTheCubeFirstAndLabelsEveryPort() {
    auto port = [](const char* name, const char* desc, bool ids, quint16 vid, quint16 pid) {
      PortDescription d;
      d.portName = name;
      d.systemLocation = QStringLiteral("/dev/") + name;
      d.description = desc;
      d.hasIds = ids;
      d.vid = vid;
      d.pid = pid;
      return d;
    };
    const std::vector<PortEntry> list = portList({
        port("ttyS0", "", false, 0, 0),                             // a built-in UART
        port("ttyUSB0", "CP2102 USB to UART", true, 0x10C4, 0xEA60),  // an adapter
        port("ttyACM0", "STM32 Virtual ComPort", true, 0x0483, 0x5740),
        port("ttyACM1", "", true, 0x0483, 0x374B),  // ST-LINK, same vendor
        port("ttyACM2", "Virtual COM", true, 0x0483, 0x5740),
    });
    QCOMPARE(int(list.size()), 5);
    // The two cubes first, in the system's order; the rest keep theirs.
    QCOMPARE(list[0].path, QString("/dev/ttyACM0"));
    QCOMPARE(list[1].path, QString("/dev/ttyACM2"));
    QCOMPARE(list[2].path, QString("/dev/ttyS0"));
    QCOMPARE(list[3].path, QString("/dev/ttyUSB0"));
    QCOMPARE(list[4].path, QString("/dev/ttyACM1"));
    QVERIFY(list[0].stVcp && list[1].stVcp && !list[2].stVcp && !list[3].stVcp && !list[4].stVcp);
    QCOMPARE(list[0].label, QString("ttyACM0 - RIMU cube (ST VCP 0483:5740)"));
    QCOMPARE(list[1].label, QString("ttyACM2 - RIMU cube (ST VCP 0483:5740)"));
    QCOMPARE(list[2].label, QString("ttyS0"));                            // nothing known
    QCOMPARE(list[3].label, QString("ttyUSB0 - CP2102 USB to UART"));    // its description
    QCOMPARE(list[4].label, QString("ttyACM1 - 0483:374b"));             // only its ids
  }

  void listsNoPseudoTerminals() {
    const int master = posix_openpt(O_RDWR | O_NOCTTY);
    QVERIFY(master >= 0);
    QVERIFY(grantpt(master) == 0 && unlockpt(master) == 0);
    const QString slave = QString::fromLocal8Bit(ptsname(master));
    QVERIFY(slave.startsWith("/dev/pts/"));
    for (const PortEntry& p : listPorts()) {
      QVERIFY(p.path != slave);
      QVERIFY(!p.label.isEmpty());
    }
    ::close(master);
  }
};

QTEST_GUILESS_MAIN(TestPortList)
#include "TestPortList.moc"
