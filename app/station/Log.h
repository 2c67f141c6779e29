// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// RIMU Station's log (issue 8 item 8): one QLoggingCategory per subsystem
// and a log file. The categories (all at info by default; debug with e.g.
// QT_LOGGING_RULES="rimu.*.debug=true"):
//   rimu.station                    the main window: sources, views, weights
//   rimu.station.characterization   Allan sessions (CharacterizationRunner)
//   rimu.station.commands           device commands, weight uploads
//   rimu.session.pipeline           (app/session) connection states
//   rimu.link.serial                (app/link) serial port open/errors
// installLogFile() adds a message handler that appends every message, with
// UTC time, level and category, to the file (kept under 4 MiB: a full log
// is moved to FILE.1 at start) and passes it on to the previous handler
// (standard error). File > Open log shows it.
#include <QLoggingCategory>
#include <QString>

Q_DECLARE_LOGGING_CATEGORY(lcStation)
Q_DECLARE_LOGGING_CATEGORY(lcCharacterization)
Q_DECLARE_LOGGING_CATEGORY(lcCommands)

namespace rimu::station {

// $XDG_STATE_HOME/rimu/rimu-station.log, or ~/.local/state/rimu/… when
// XDG_STATE_HOME is unset (XDG Base Directory Specification 0.8).
QString defaultLogPath();
// Starts logging to `path` (creating its directory). False with the reason
// when the file cannot be opened; messages then go to standard error only.
bool installLogFile(const QString& path, QString* error = nullptr);
// Stops logging to the file (the previous handler stays).
void uninstallLogFile();
// The file being logged to; empty when none.
QString logFilePath();

inline constexpr qint64 kMaxLogBytes = 4 << 20;

}  // namespace rimu::station
