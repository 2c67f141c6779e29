// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/Log.h"

#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QLoggingCategory>
#include <QFileInfo>
#include <cstdio>
#include <mutex>

Q_LOGGING_CATEGORY(lcStation, "rimu.station", QtInfoMsg)
Q_LOGGING_CATEGORY(lcCharacterization, "rimu.station.characterization", QtInfoMsg)
Q_LOGGING_CATEGORY(lcCommands, "rimu.station.commands", QtInfoMsg)

namespace rimu::station {

namespace {
std::mutex mu;
std::FILE* file = nullptr;  // under mu
QString path;               // under mu
QtMessageHandler previous = nullptr;
bool installed = false;

const char* levelName(QtMsgType t) {
  switch (t) {
    case QtDebugMsg:
      return "debug";
    case QtInfoMsg:
      return "info";
    case QtWarningMsg:
      return "warning";
    case QtCriticalMsg:
      return "critical";
    case QtFatalMsg:
      return "fatal";
  }
  return "?";
}

void handler(QtMsgType type, const QMessageLogContext& ctx, const QString& msg) {
  {
    std::lock_guard lock(mu);
    if (file) {
      const QByteArray line =
          (QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs) + QLatin1Char(' ') +
           QLatin1String(levelName(type)) + QLatin1Char(' ') +
           QLatin1String(ctx.category ? ctx.category : "default") + QStringLiteral(": ") + msg +
           QLatin1Char('\n'))
              .toUtf8();
      std::fwrite(line.constData(), 1, size_t(line.size()), file);
      std::fflush(file);
    }
  }
  if (previous) previous(type, ctx, msg);
}
}  // namespace

QString defaultLogPath() {
  QString state = qEnvironmentVariable("XDG_STATE_HOME");
  if (state.isEmpty() || QDir::isRelativePath(state))  // the spec: relative paths are invalid
    state = QDir::homePath() + QStringLiteral("/.local/state");
  return state + QStringLiteral("/rimu/rimu-station.log");
}

bool installLogFile(const QString& p, QString* error) {
  const QFileInfo fi(p);
  if (!QDir().mkpath(fi.absolutePath())) {
    if (error) *error = QStringLiteral("cannot create the directory %1").arg(fi.absolutePath());
    return false;
  }
  if (fi.exists() && fi.size() > kMaxLogBytes) {  // keep one old log
    QFile::remove(p + QStringLiteral(".1"));
    QFile::rename(p, p + QStringLiteral(".1"));
  }
  std::FILE* f = std::fopen(QFile::encodeName(p).constData(), "a");
  if (!f) {
    if (error) *error = QStringLiteral("cannot open %1 for appending").arg(p);
    return false;
  }
  {
    std::lock_guard lock(mu);
    if (file) std::fclose(file);
    file = f;
    path = fi.absoluteFilePath();
  }
  if (!installed) {
    previous = qInstallMessageHandler(handler);
    installed = true;
    // The libraries' quiet categories (warnings only by default, so the CLI
    // prints nothing new) say what they do in the station's log;
    // QT_LOGGING_RULES still overrides.
    QLoggingCategory::setFilterRules(QStringLiteral(
        "rimu.catalog.info=true\nrimu.report.info=true\nrimu.link.network.info=true\n"
        "rimu.link.replay.info=true"));
  }
  return true;
}

void uninstallLogFile() {
  std::lock_guard lock(mu);
  if (file) std::fclose(file);
  file = nullptr;
  path.clear();
}

QString logFilePath() {
  std::lock_guard lock(mu);
  return path;
}

}  // namespace rimu::station
