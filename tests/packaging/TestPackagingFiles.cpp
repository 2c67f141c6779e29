// SPDX-License-Identifier: GPL-3.0-or-later
// The files the Debian package installs (packaging/, resources/icons), checked from the source
// tree so a mistake shows in `ctest` and not only in the CI package step (packaging/ci-package.sh
// builds, unpacks and lints the real .deb): the desktop entry and the AppStream metainfo pass
// their validators and agree with each other, the icons have their sizes, the udev rule matches
// the ST virtual COM port and keeps ModemManager off it, the man pages render without warnings,
// rimu(1) names every command `rimu --help` lists, and every version string is the project's.
#include <QDir>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QtTest>

#include "CliRunner.h"

namespace {

QString root() { return QDir(QStringLiteral(RIMU_TEST_DATA "/../..")).absolutePath(); }

QByteArray readAll(const QString& rel) {
  QFile f(root() + "/" + rel);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

const QString kAppId = QStringLiteral("org.rimu.Station");

}  // namespace

class TestPackagingFiles : public QObject {
  Q_OBJECT

 private slots:
  void desktopEntryValidates() {
    const QString tool = QStandardPaths::findExecutable("desktop-file-validate");
    if (tool.isEmpty()) QSKIP("desktop-file-validate not installed (desktop-file-utils)");
    const auto r = rimu::test::runProgram(tool, {root() + "/packaging/" + kAppId + ".desktop"});
    QVERIFY2(r.exitCode == 0 && r.out.isEmpty() && r.err.isEmpty(), qPrintable(r.out + r.err));
  }

  void metainfoValidates() {
    const QString tool = QStandardPaths::findExecutable("appstreamcli");
    if (tool.isEmpty()) QSKIP("appstreamcli not installed (appstream)");
    const auto r = rimu::test::runProgram(
        tool,
        {"validate", "--no-net", "--no-color", root() + "/packaging/" + kAppId + ".metainfo.xml"});
    QVERIFY2(r.exitCode == 0, qPrintable(r.out + r.err));
    // errors and warnings fail; info/pedantic hints are allowed
    QVERIFY2(!r.out.contains(QRegularExpression("^[EW]:", QRegularExpression::MultilineOption)),
             qPrintable(r.out));
  }

  void desktopEntryAndMetainfoAgree() {
    const QString desktop = QString::fromUtf8(readAll("packaging/" + kAppId + ".desktop"));
    const QString meta = QString::fromUtf8(readAll("packaging/" + kAppId + ".metainfo.xml"));
    QVERIFY(!desktop.isEmpty() && !meta.isEmpty());
    QVERIFY(desktop.contains("\nExec=rimu-station"));
    QVERIFY(desktop.contains("\nIcon=" + kAppId + "\n"));
    QVERIFY(meta.contains("<id>" + kAppId + "</id>"));
    QVERIFY(meta.contains("<launchable type=\"desktop-id\">" + kAppId + ".desktop</launchable>"));
    QVERIFY(meta.contains("<binary>rimu-station</binary>"));
    QVERIFY(meta.contains("<binary>rimu</binary>"));
  }

  void iconsHaveTheirSizes() {
    const QByteArray svg = readAll("resources/icons/" + kAppId + ".svg");
    QVERIFY(svg.contains("<svg"));
    for (int size : {48, 64, 128, 256}) {
      const QString rel =
          QString("resources/icons/hicolor/%1x%1/apps/%2.png").arg(size).arg(kAppId);
      const QByteArray png = readAll(rel);
      QVERIFY2(png.size() > 24 && png.startsWith("\x89PNG\r\n\x1a\n"), qPrintable(rel));
      // IHDR: width and height, big-endian, at bytes 16 and 20 (PNG spec, section 11.2.2)
      auto be32 = [&](int at) {
        return (uint32_t(uint8_t(png[at])) << 24) | (uint32_t(uint8_t(png[at + 1])) << 16) |
               (uint32_t(uint8_t(png[at + 2])) << 8) | uint32_t(uint8_t(png[at + 3]));
      };
      QCOMPARE(png.mid(12, 4), QByteArray("IHDR"));
      QCOMPARE(be32(16), uint32_t(size));
      QCOMPARE(be32(20), uint32_t(size));
    }
  }

  void udevRuleGivesTheStVcpToTheUserAndKeepsModemManagerOff() {
    const QString rules = QString::fromUtf8(readAll("packaging/60-rimu.rules"));
    // join continuation lines, drop comments
    QString joined = rules;
    joined.replace(QStringLiteral("\\\n"), QStringLiteral(" "));
    QStringList active;
    for (const QString& l : joined.split('\n'))
      if (!l.trimmed().isEmpty() && !l.trimmed().startsWith('#')) active << l;
    bool tty = false, usb = false;
    for (const QString& l : active) {
      const bool st = l.contains("{idVendor}==\"0483\"") && l.contains("{idProduct}==\"5740\"");
      QVERIFY2(st, qPrintable("a rule for another device: " + l));
      QVERIFY2(l.contains("ENV{ID_MM_DEVICE_IGNORE}=\"1\""), qPrintable(l));
      if (l.contains("SUBSYSTEM==\"tty\"")) {
        tty = true;
        QVERIFY2(l.contains("TAG+=\"uaccess\""), qPrintable(l));
        QVERIFY2(!l.contains("MODE=\"0666\""), "world-writable ports: use uaccess");
        // 60-serial.rules (usb_id) runs after this file: ID_SERIAL* are still
        // empty here, the link must take the USB device's attribute.
        QVERIFY2(!l.contains("$env{ID_SERIAL"), qPrintable("empty serial in the link: " + l));
        QVERIFY2(l.contains("SYMLINK+=\"rimu-cube-$attr{serial}\""), qPrintable(l));
      }
      if (l.contains("SUBSYSTEM==\"usb\"")) usb = true;
    }
    QVERIFY(tty);
    QVERIFY(usb);
    // uaccess is applied by 73-seat-late.rules: the file must sort before 73 (systemd docs)
    QVERIFY(QString("60-rimu.rules") < QString("73-seat-late.rules"));
  }

  void manPagesRenderWithoutWarnings() {
    const QString groff = QStandardPaths::findExecutable("groff");
    if (groff.isEmpty()) QSKIP("groff not installed");
    for (const char* page : {"packaging/rimu.1", "packaging/rimu-station.1"}) {
      const auto r =
          rimu::test::runProgram(groff, {"-man", "-ww", "-z", "-Tutf8", root() + "/" + page});
      QVERIFY2(r.exitCode == 0 && r.err.isEmpty(), qPrintable(QString(page) + ": " + r.err));
    }
  }

  void manPageNamesEveryCommand() {
    const auto help = rimu::test::runCli({"--help"});
    QCOMPARE(help.exitCode, 0);
    const QString man = QString::fromUtf8(readAll("packaging/rimu.1"));
    const qsizetype commands = man.indexOf(".SH COMMANDS");
    QVERIFY(commands > 0);
    const QString section = man.mid(commands, man.indexOf(".SH", commands + 4) - commands);
    bool in = false;
    int n = 0;
    for (const QString& l : help.out.split('\n')) {
      if (l.startsWith("commands:")) {
        in = true;
        continue;
      }
      if (!in || l.trimmed().isEmpty()) {
        if (in) break;
        continue;
      }
      const QString cmd = l.trimmed().section(' ', 0, 0);
      QString escaped = cmd;
      escaped.replace('-', QLatin1String("\\-"));
      QVERIFY2(section.contains(".B " + escaped + " ") || section.contains(".B " + escaped + "\n"),
               qPrintable("packaging/rimu.1 does not describe 'rimu " + cmd +
                          "' (listed by rimu --help): add a .TP entry under .SH COMMANDS"));
      ++n;
    }
    QVERIFY(n >= 8);
  }

  void versionsAreTheProjects() {
    const QString v = QStringLiteral(RIMU_VERSION);
    QVERIFY(!v.isEmpty());
    QVERIFY(readAll("packaging/rimu.1").contains(("\"rimu " + v + "\"").toUtf8()));
    QVERIFY(readAll("packaging/rimu-station.1").contains(("\"rimu-station " + v + "\"").toUtf8()));
    QVERIFY(readAll("packaging/changelog").startsWith(("rimu (" + v + ") ").toUtf8()));
    QVERIFY(readAll("packaging/" + kAppId + ".metainfo.xml")
                .contains(("<release version=\"" + v + "\"").toUtf8()));
    const auto r = rimu::test::runCli({"--version"});
    QCOMPARE(r.out, "rimu " + v + "\n");
  }
};

QTEST_GUILESS_MAIN(TestPackagingFiles)
#include "TestPackagingFiles.moc"
