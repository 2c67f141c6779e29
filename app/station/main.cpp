// SPDX-License-Identifier: GPL-3.0-or-later
// rimu-station: the desktop ground station. Options are parsed before the
// QApplication exists, so --help, --version and bad options need no display.
#include <QApplication>
#include <QFile>
#include <QSettings>
#include <QTemporaryDir>
#include <cstdio>
#include <memory>

#include "data/CharacterizationData.h"
#include "link/Source.h"
#include "sim/SimConfig.h"
#include "station/Benchmark.h"
#include "station/Log.h"
#include "station/MainWindow.h"
#include "weights/WeightsView.h"
#include "station/SessionControls.h"
#include "station/StationOptions.h"
#include "station/Translations.h"

using namespace rimu::station;

int main(int argc, char** argv) {
  QStringList args;
  for (int i = 1; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);
  auto opt = parseStationOptions(args);
  if (!opt) {
    std::fprintf(stderr, "%s\n", opt.error().message.c_str());
    return 2;
  }
  if (opt->help) {
    std::fputs(stationUsage().toUtf8().constData(), stdout);
    return 0;
  }
  if (opt->version) {
    std::printf("rimu-station %s\n", RIMU_VERSION);
    return 0;
  }

  QApplication app(argc, argv);
  QApplication::setOrganizationName(QStringLiteral("RIMU"));
  QApplication::setApplicationName(QStringLiteral("RIMU Station"));
  QApplication::setApplicationVersion(QStringLiteral(RIMU_VERSION));
  installTranslators(app, QLocale());  // Italian under LANG=it_IT.UTF-8
  QString logError;
  if (!installLogFile(defaultLogPath(), &logError))
    std::fprintf(stderr, "rimu-station: no log file (%s); logging to standard error only\n",
                 qPrintable(logError));
  qCInfo(lcStation, "RIMU Station %s started", RIMU_VERSION);

  // The benchmark starts from the default layout unless told otherwise.
  QTemporaryDir tmp;
  std::unique_ptr<QSettings> settings;
  if (!opt->settings.isEmpty())
    settings = std::make_unique<QSettings>(opt->settings, QSettings::IniFormat);
  else if (opt->benchmark_s > 0)
    settings = std::make_unique<QSettings>(tmp.filePath("bench.ini"), QSettings::IniFormat);
  else
    settings = std::make_unique<QSettings>();

  if (opt->benchmark_s > 0) {
    const BenchmarkResult r = runLiveBenchmark(opt->benchmark_s, *settings);
    if (!r.ok) return 1;
    std::fprintf(stderr, "series=%d window=600s size=1600x1000 platform=%s\n", r.series,
                 qPrintable(QApplication::platformName()));
    std::printf("fps=%.1f ui_busy=%.1f\n", r.fps, r.ui_busy_pct);
    return 0;
  }

  MainWindow w(*settings);
  w.show();
  if (!opt->calibration.isEmpty()) {
    QString why;
    if (!w.sessionControls()->loadCalibration(opt->calibration, &why)) {
      std::fprintf(stderr, "rimu-station: --calibration: %s\n", qPrintable(why));
      return 2;
    }
  }
  if (!opt->weights.isEmpty()) {
    QString why;
    if (!w.weightsView()->openTable(opt->weights, &why)) {
      std::fprintf(stderr, "rimu-station: --weights: %s\n", qPrintable(why));
      return 2;
    }
  }
  rimu::link::SourceSpec spec;
  spec.speed = opt->speed;
  spec.path = opt->path;
  if (!opt->profile.isEmpty()) spec.profile = opt->profile;
  if (!opt->sim_config.isEmpty()) {
    QFile f(opt->sim_config);
    if (!f.open(QIODevice::ReadOnly)) {
      std::fprintf(stderr, "rimu-station: --sim-config: cannot read %s: %s\n",
                   qPrintable(opt->sim_config), qPrintable(f.errorString()));
      return 2;
    }
    spec.sim_config_json = f.readAll().toStdString();
    if (auto c = rimu::sim::parseConfig(spec.sim_config_json); !c) {
      std::fprintf(stderr, "rimu-station: --sim-config %s: %s\n", qPrintable(opt->sim_config),
                   c.error().message.c_str());
      return 2;
    }
  }
  switch (opt->start) {
    case StationOptions::Start::None:
      break;
    case StationOptions::Start::Demo:
      spec.kind = rimu::link::SourceSpec::Demo;
      w.connectTo(spec);
      break;
    case StationOptions::Start::Port:
      // A serial port or pty by path, or tcp:// / udp:// (link::portSpec, as every --port).
      if (auto ps = rimu::link::portSpec(opt->path); !ps) {
        std::fprintf(stderr, "rimu-station: --port: %s\n", ps.error().message.c_str());
        return 2;
      } else {
        spec.kind = ps->kind;
      }
      w.connectTo(spec);
      break;
    case StationOptions::Start::Replay:
      spec.kind = rimu::link::SourceSpec::Replay;
      w.connectTo(spec);
      break;
  }
  if (!opt->view.isEmpty()) w.showView(opt->view);
  if (opt->tool == "mounting") w.openMountingWizard();
  if (opt->characterize_h > 0) {
    rimu::widgets::CharacterizationRequest r;
    r.duration_s = opt->characterize_h * 3600.0;
    r.skip_warmup = true;
    w.startCharacterization(r);
  }
  return QApplication::exec();
}
