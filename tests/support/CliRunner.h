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

inline CliResult runCli(const QStringList& args, int timeout_ms = 120000) {
  QProcess p;
  p.start(QStringLiteral(RIMU_CLI), args);
  CliResult r;
  if (!p.waitForStarted(10000)) return r;
  p.waitForFinished(timeout_ms);
  r.exitCode = p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
  r.out = QString::fromUtf8(p.readAllStandardOutput());
  r.err = QString::fromUtf8(p.readAllStandardError());
  return r;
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
