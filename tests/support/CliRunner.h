// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Runs the `rimu` command line from tests, as a user would.
#include <QProcess>
#include <QString>
#include <QStringList>

namespace rimu::test {

struct CliResult {
  int exitCode = -1;
  QString out, err;
};

// Any program (a compiled example, a validator); exitCode -1 when it did not start, crashed or
// timed out.
inline CliResult runProgram(const QString& program, const QStringList& args,
                            int timeout_ms = 120000) {
  QProcess p;
  p.start(program, args);
  CliResult r;
  if (!p.waitForStarted(10000)) return r;
  const bool finished = p.waitForFinished(timeout_ms);
  if (!finished) {  // still running: a timeout, not a result
    p.kill();
    p.waitForFinished(5000);
  }
  r.exitCode = finished && p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
}

inline CliResult runCli(const QStringList& args, int timeout_ms = 120000) {
  return runProgram(QStringLiteral(RIMU_CLI), args, timeout_ms);
}

// The `frames=N crc_errors=N ...` line as a map.
inline QMap<QString, qulonglong> statsOf(const QString& out) {
  QMap<QString, qulonglong> m;
  const QStringList lines = out.trimmed().split('\n');
  if (lines.isEmpty()) return m;
  for (const QString& kv : lines.last().split(' ', Qt::SkipEmptyParts)) {
    const auto parts = kv.split('=');
    if (parts.size() == 2) m[parts[0]] = parts[1].toULongLong();
  }
  return m;
}

}  // namespace rimu::test
