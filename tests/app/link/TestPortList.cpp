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
