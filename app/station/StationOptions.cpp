// SPDX-License-Identifier: GPL-3.0-or-later
#include "station/StationOptions.h"

#include <cmath>

#include "station/Views.h"

namespace rimu::station {

namespace {
// QGuiApplication's options that take a value (Qt 6.4 QGuiApplication docs).
const QStringList kQtWithValue = {"-platform",        "-platformpluginpath",
                                  "-platformtheme",   "-plugin",
                                  "-qwindowgeometry", "-qwindowicon",
                                  "-qwindowtitle",    "-style",
                                  "-stylesheet",      "-display",
                                  "-geometry",        "-title",
                                  "-session"};

Error err(const QString& what) {
  return Error{("rimu-station: " + what + " (see rimu-station --help)").toStdString()};
}
}  // namespace

const QStringList& stationViewNames() {
  static const QStringList names = [] {
    QStringList n;
    for (const StationView& v : stationViews()) n << QString::fromLatin1(v.name);
    return n;
  }();
  return names;
}

QString stationUsage() {
  return QStringLiteral(
      "Usage: rimu-station [--demo | --port PATH | --replay FILE] [OPTIONS]\n"
      "RIMU Station: live view, health and device panels for the RIMU cube.\n\n"
      "  --demo                 connect to the built-in demo device (the virtual cube)\n"
      "  --port PATH            connect to a serial port or pseudo-terminal by path, or to\n"
      "                         tcp://HOST:PORT or udp://HOST:PORT\n"
      "  --replay FILE          play a RIMU recording back\n"
      "  --speed X              demo and replay: X times real time (0.01..1000, default 1)\n"
      "  --profile P            demo motion: static, turntable, tumble, flight (default);\n"
      "                         characterize on static (e.g. --demo --profile static)\n"
      "  --sim-config FILE      demo: the simulator configuration JSON (docs/sim-config.md,\n"
      "                         rimu simulate --config) instead of the defaults, e.g. one\n"
      "                         board mounted wrong for Tools > Check mounting (e.g. --demo\n"
      "                         --profile turntable --sim-config flipped-b3.json)\n"
      "  --settings FILE        keep preferences and layout in this INI file\n"
      "  --view NAME            open on a view: %1\n"
      "                         (e.g. --demo --view psd)\n"
      "  --tool NAME            open a tool window at start: mounting (Tools > Check\n"
      "                         mounting: the axis-sign wizard), e.g. --demo --profile\n"
      "                         turntable --tool mounting\n"
      "  --characterize H       start an Allan session of H hours (0.001..240) at once,\n"
      "                         warm-up skipped (e.g. --demo --speed 50 --characterize 1)\n"
      "  --benchmark-live S     fill a 10 min window from the demo device, run the live\n"
      "                         view for S seconds at 1600x1000, print fps= ui_busy=\n"
      "  --calibration CAL      apply the board calibration CAL.json (rimu calibrate: bias\n"
      "                         mg / deg/s, scale ppm, alignment mrad) to every frame before\n"
      "                         the plots, the fusion and the characterization\n"
      "                         (e.g. --demo --calibration cube7.json); File > Load calibration\n"
      "  --weights W            open the weight file W (json, C header or blob) in the\n"
      "                         weights view, to inspect, edit, export or upload it\n"
      "                         (e.g. --port /dev/ttyACM0 --weights w.json --view weights)\n"
      "  --no-opengl            accepted for scripts that pass it: the station draws\n"
      "                         with QPainter and never uses OpenGL, so it changes nothing\n"
      "  --version              print the version\n"
      "  --help                 this text\n\n"
      "Log: $XDG_STATE_HOME/rimu/rimu-station.log (default ~/.local/state/rimu/);\n"
      "File > Open log (Ctrl+L). More detail: QT_LOGGING_RULES=\"rimu.*.debug=true\".\n")
      .arg(stationViewNames().join(", "));
}

Result<StationOptions> parseStationOptions(const QStringList& args) {
  StationOptions o;
  int sources = 0;
  for (int i = 0; i < args.size(); ++i) {
    const QString& a = args[i];
    auto value = [&](QString* out) -> bool {
      if (i + 1 >= args.size() || args[i + 1].startsWith("--")) return false;
      *out = args[++i];
      return true;
    };
    auto number = [&](double lo, double hi, double* out) -> Status {
      QString v;
      if (!value(&v)) return err(a + " needs a value");
      bool ok = false;
      const double x = v.toDouble(&ok);
      if (!ok || !std::isfinite(x) || x < lo || x > hi)
        return err(QStringLiteral("%1: expected a number from %2 to %3, got '%4'")
                       .arg(a)
                       .arg(lo)
                       .arg(hi)
                       .arg(v));
      *out = x;
      return okStatus();
    };
    if (a == "--demo") {
      o.start = StationOptions::Start::Demo;
      ++sources;
    } else if (a == "--port" || a == "--replay") {
      if (!value(&o.path) || o.path.isEmpty()) return err(a + " needs a path");
      o.start = a == "--port" ? StationOptions::Start::Port : StationOptions::Start::Replay;
      ++sources;
    } else if (a == "--speed") {
      if (auto s = number(0.01, 1000, &o.speed); !s) return s.error();
      o.speed_given = true;
    } else if (a == "--profile") {
      if (!value(&o.profile) ||
          !QStringList{"static", "turntable", "tumble", "flight"}.contains(o.profile))
        return err("--profile: expected static, turntable, tumble or flight");
    } else if (a == "--sim-config") {
      if (!value(&o.sim_config) || o.sim_config.isEmpty())
        return err("--sim-config needs a file (a simulator configuration JSON)");
    } else if (a == "--calibration") {
      if (!value(&o.calibration) || o.calibration.isEmpty())
        return err("--calibration needs a file (CAL.json from rimu calibrate)");
    } else if (a == "--weights") {
      if (!value(&o.weights) || o.weights.isEmpty())
        return err("--weights needs a file (a weight table: json, C header or blob)");
    } else if (a == "--settings") {
      if (!value(&o.settings) || o.settings.isEmpty()) return err("--settings needs a file");
    } else if (a == "--view") {
      if (!value(&o.view) || !stationViewNames().contains(o.view))
        return err(QStringLiteral("--view: expected one of %1").arg(stationViewNames().join(", ")));
    } else if (a == "--tool") {
      if (!value(&o.tool) || o.tool != "mounting")
        return err("--tool: expected mounting (the mounting and axis-sign check wizard)");
    } else if (a == "--characterize") {
      if (auto s = number(0.001, 240, &o.characterize_h); !s) return s.error();
    } else if (a == "--benchmark-live") {
      if (auto s = number(1, 3600, &o.benchmark_s); !s) return s.error();
    } else if (a == "--no-opengl") {
      o.no_opengl = true;
    } else if (a == "--version") {
      o.version = true;
    } else if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (!a.startsWith("--") && a.startsWith('-') && a.size() > 1) {
      if (kQtWithValue.contains(a)) ++i;  // Qt's option and its value: QApplication's
    } else if (a.startsWith("--")) {
      return err(QStringLiteral("unknown option '%1'").arg(a));
    } else {
      return err(QStringLiteral("unexpected argument '%1'").arg(a));
    }
  }
  if (sources > 1) return err("give only one of --demo, --port and --replay");
  if (o.benchmark_s > 0 && o.start != StationOptions::Start::None &&
      o.start != StationOptions::Start::Demo)
    return err("--benchmark-live runs on the demo device; drop --port/--replay");
  if (!o.profile.isEmpty() && o.start != StationOptions::Start::Demo)
    return err("--profile applies to --demo only");
  if (!o.sim_config.isEmpty() && o.start != StationOptions::Start::Demo)
    return err("--sim-config applies to --demo only");
  if (o.speed_given && (o.start == StationOptions::Start::Port))
    return err("--speed applies to --demo and --replay, not to a serial port");
  return o;
}

}  // namespace rimu::station
