// SPDX-License-Identifier: GPL-3.0-or-later
// `rimu X --help` for every command `rimu --help` lists (so commands added later are covered
// without editing this test): exit 0, an example, and every option the command accepts.
//
// "Accepts" is checked two ways, neither of which runs the command:
//  * every --option in the help's options section is known to the parser: `rimu X --opt=v
//    --zz-no-such-option` fails with the unknown option being --zz-no-such-option, never --opt;
//  * every option the command's source file names as a whole string literal ("--csv", the form
//    of the OptionSpec tables and of args.get("--csv")) appears in the help. The source file is
//    the one in app/cli that defines the command's run function, found through main.cpp's
//    kCommands table.
#include <QDir>
#include <QFile>
#include <QRegularExpression>
#include <QtTest>

#include "CliRunner.h"

using rimu::test::runCli;

namespace {

QString sourceRoot() { return QDir(QStringLiteral(RIMU_TEST_DATA "/../..")).absolutePath(); }

QString readText(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll());
}

// "  name   summary" lines under "commands:" in `rimu --help`.
QStringList listedCommands(const QString& help) {
  QStringList out;
  bool in = false;
  static const QRegularExpression line(QStringLiteral("^  ([a-z][a-z0-9-]*)\\s+\\S"));
  for (const QString& l : help.split('\n')) {
    if (l.startsWith(QLatin1String("commands:"))) {
      in = true;
      continue;
    }
    if (!in) continue;
    if (l.trimmed().isEmpty()) break;
    const auto m = line.match(l);
    if (m.hasMatch()) out << m.captured(1);
  }
  return out;
}

// The options section of a command's help: every "--name" that starts an option line.
QStringList helpOptions(const QString& help) {
  QStringList out;
  static const QRegularExpression line(QStringLiteral("^\\s{1,4}(--[a-z0-9][a-z0-9-]*)"));
  for (const QString& l : help.split('\n')) {
    const auto m = line.match(l);
    if (m.hasMatch() && m.captured(1) != QLatin1String("--help")) out << m.captured(1);
  }
  out.removeDuplicates();
  return out;
}

// The same with whether each takes a value: "  --csv OUT   ..." does, "  --stats   ..." (the name,
// then the padding before the text) does not.
QList<QPair<QString, bool>> helpOptionsWithValues(const QString& help) {
  QList<QPair<QString, bool>> out;
  QStringList seen;
  static const QRegularExpression line(QStringLiteral("^\\s{1,4}(--[a-z0-9][a-z0-9-]*)( \\S)?"));
  for (const QString& l : help.split('\n')) {
    const auto m = line.match(l);
    if (!m.hasMatch() || m.captured(1) == QLatin1String("--help") || seen.contains(m.captured(1)))
      continue;
    seen << m.captured(1);
    out.append({m.captured(1), m.capturedLength(2) > 0});
  }
  return out;
}

// The file that declares the command's CommandSpec {"command", ...} (app/cli/Args.h).
QString commandSource(const QString& command, QString* why) {
  const QString cli = sourceRoot() + "/app/cli";
  const QRegularExpression def("\\bconst\\s+CommandSpec\\s+\\w+\\s*\\{\\s*\"" +
                               QRegularExpression::escape(command) + "\"");
  for (const QString& f : QDir(cli).entryList({"*.cpp"}, QDir::Files, QDir::Name)) {
    const QString text = readText(cli + "/" + f);
    if (def.match(text).hasMatch()) return cli + "/" + f;
  }
  *why = "no file in app/cli declares const CommandSpec kX{\"" + command + "\", ...}";
  return {};
}

QStringList sourceOptions(const QString& text) {
  QStringList out;
  static const QRegularExpression lit(QStringLiteral("\"(--[a-z0-9][a-z0-9-]*)\""));
  for (auto it = lit.globalMatch(text); it.hasNext();) {
    const QString o = it.next().captured(1);
    if (o != QLatin1String("--help")) out << o;
  }
  out.removeDuplicates();
  return out;
}

}  // namespace

class TestCliHelp : public QObject {
  Q_OBJECT

  QStringList commands_;
  QMap<QString, rimu::test::CliResult> help_;  // `rimu X --help` of every command, run once
  QString help(const QString& c) const { return help_.value(c).out; }

 private slots:
  void initTestCase() {
    const auto r = runCli({"--help"});
    QCOMPARE(r.exitCode, 0);
    commands_ = listedCommands(r.out);
    // the eight commands of the first release must be there (the parser works)
    for (const char* c :
         {"decode", "simulate", "monitor", "allan", "weights", "export", "check", "fuse"})
      QVERIFY2(commands_.contains(QLatin1String(c)), c);
    qInfo("rimu --help lists %lld commands: %s", qlonglong(commands_.size()),
          qPrintable(commands_.join(' ')));
    for (const QString& c : commands_) {
      help_[c] = runCli({c, "--help"});
    }
  }

  void topLevelHelpAndVersion() {
    const auto v = runCli({"--version"});
    QCOMPARE(v.exitCode, 0);
    QVERIFY(v.out.startsWith("rimu "));
    const auto none = runCli({});
    QCOMPARE(none.exitCode, 2);
    QVERIFY(none.err.contains("usage: rimu COMMAND"));
    const auto bad = runCli({"no-such-command"});
    QCOMPARE(bad.exitCode, 2);
    QCOMPARE(bad.err, QString("rimu: unknown command 'no-such-command' (see 'rimu --help')\n"));
  }

  void everyCommandHasHelpWithAnExample_data() {
    QTest::addColumn<QString>("command");
    for (const QString& c : commands_) QTest::newRow(qPrintable(c)) << c;
  }
  void everyCommandHasHelpWithAnExample() {
    QFETCH(QString, command);
    const auto r = help_.value(command);
    QVERIFY2(r.exitCode == 0, qPrintable("rimu " + command + " --help exited " +
                                         QString::number(r.exitCode) + ": " + r.err));
    QVERIFY2(r.err.isEmpty(), qPrintable(r.err));
    QVERIFY2(r.out.contains("usage: rimu " + command) || r.out.contains("Usage: rimu " + command),
             qPrintable(r.out));
    QVERIFY2(r.out.contains(QLatin1String("example"), Qt::CaseInsensitive),
             qPrintable("rimu " + command + " --help has no example:\n" + r.out));
    // the example is a command line of this command
    QVERIFY2(r.out.contains("rimu " + command + " ") &&
                 r.out.lastIndexOf("rimu " + command + " ") > r.out.indexOf("usage: rimu"),
             qPrintable(r.out));
  }

  void everyHelpOptionIsAccepted_data() { everyCommandHasHelpWithAnExample_data(); }
  void everyHelpOptionIsAccepted() {
    QFETCH(QString, command);
    // the parser refuses a wrong option: exit 2, one line naming it
    const auto wrong = runCli({command, "--zz-no-such-option"});
    QCOMPARE(wrong.exitCode, 2);
    QVERIFY2(wrong.err.contains("--zz-no-such-option"), qPrintable(wrong.err));
    QCOMPARE(wrong.err.count('\n'), 1);
    // One run with every listed option (those with a value as --opt=v, flags bare) and then the
    // wrong one: a parser that knows them all stops at the wrong one, so nothing runs and the
    // error names --zz-no-such-option; an option it does not know is named instead.
    QStringList args{command};
    for (const auto& [name, takesValue] : helpOptionsWithValues(help(command)))
      args << (takesValue ? name + "=v" : name);
    args << "--zz-no-such-option";
    const auto r = runCli(args, 30000);
    QVERIFY2(r.exitCode == 2, qPrintable("rimu " + args.join(' ') + ": exit " +
                                         QString::number(r.exitCode) + " " + r.err));
    QVERIFY2(r.err.contains("'--zz-no-such-option'"),
             qPrintable("rimu " + command + " refuses an option its --help lists: " + r.err +
                        "(rimu " + args.join(' ') + ")"));
  }

  void everyOptionOfTheSourceIsInTheHelp_data() { everyCommandHasHelpWithAnExample_data(); }
  void everyOptionOfTheSourceIsInTheHelp() {
    QFETCH(QString, command);
    QString why;
    const QString src = commandSource(command, &why);
    QVERIFY2(!src.isEmpty(), qPrintable(why));
    const QStringList listed = helpOptions(help(command));
    const QStringList fromSource = sourceOptions(readText(src));
    // a scan that finds nothing would pass silently
    QVERIFY2(listed.isEmpty() || !fromSource.isEmpty(),
             qPrintable("no \"--option\" literal found in " + src));
    for (const QString& o : fromSource)
      QVERIFY2(listed.contains(o),
               qPrintable(QDir(sourceRoot()).relativeFilePath(src) + " reads option " + o +
                          " but 'rimu " + command + " --help' does not list it"));
  }

  void helpMentionsUnitsOfNumericOptions_data() { everyCommandHasHelpWithAnExample_data(); }
  void helpMentionsUnitsOfNumericOptions() {
    // Options whose value is a duration, a rate or an angle say so: S -> seconds, HZ -> Hz,
    // DEG -> degrees.
    QFETCH(QString, command);
    static const QRegularExpression line(
        QStringLiteral("^\\s{1,4}(--[a-z0-9-]+) (S|HZ|DEG)\\s+(.*)$"));
    for (const QString& l : help(command).split('\n')) {
      const auto m = line.match(l);
      if (!m.hasMatch()) continue;
      const QString kind = m.captured(2), text = m.captured(3);
      // "S" may also name a choice ("--source S: fused | bN | imu"): then no unit is due
      const bool ok = kind == "S"    ? text.contains(QRegularExpression("\\bs\\b|second|\\|"))
                      : kind == "HZ" ? text.contains(QLatin1String("Hz"))
                                     : text.contains(QLatin1String("deg"));
      QVERIFY2(ok, qPrintable("rimu " + command + " " + m.captured(1) + " " + kind +
                              ": no unit in '" + text + "'"));
    }
  }
};

QTEST_GUILESS_MAIN(TestCliHelp)
#include "TestCliHelp.moc"
