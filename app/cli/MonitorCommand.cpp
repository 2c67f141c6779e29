// SPDX-License-Identifier: GPL-3.0-or-later
// rimu monitor: a live text view of a stream for lab PCs without a display —
// once per second, the frame rate, the link's error counters and, per board,
// the mean angular rate, specific force and temperature, beside the STIM300
// and AHRS references; an ALARM line when the data stop, the link goes away
// or a board fails, and an OK line when it is back. The demo device in
// process (--demo) or a real device (--port: serial port, pty, tcp://, udp://).
#include <QCoreApplication>
#include <QTimer>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <thread>

#include "Args.h"
#include "Commands.h"
#include "common/Time.h"
#include "link/Commander.h"
#include "link/SerialSource.h"
#include "link/Source.h"
#include "protocol/RimuDecoder.h"
#include "sim/VirtualDevice.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"--demo", "", "monitor the built-in demo device (the virtual cube, in process)"},
    {"--port", "PATH", link::kPortHelp},
    {"--baud", "B",
     "with --port: baud rate in bit/s (default 115200; a USB VCP or pty ignores it)"},
    {"--silence", "S",
     "with --port: seconds without a byte after which the link counts as lost and is reopened "
     "(default 3)"},
    {"--no-start", "", "with --port: do not send GET_INFO and START on connecting (only listen)"},
    {"--profile", "P", "demo motion: static, turntable, tumble, flight (default flight)"},
    {"--seed", "N", "demo random seed (default 1)"},
    {"--fault", "SPEC", "demo: inject a fault, as in 'rimu simulate'", true},
    {"--duration", "S",
     "stop after S seconds (demo: device time, default the profile's length; --port: host time, "
     "default until SIGINT/SIGTERM)"},
    {"--speed", "X", "demo: run X times faster than real time (default 1)"},
};

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kG = 9.80665;

std::atomic<int> gSignal{0};
void onSignal(int s) { gSignal = s; }

// Per-second statistics of the decoded stream.
struct Window final : FrameSink {
  int boards = 0;
  uint64_t frames = 0;
  double t_last = kNaN;
  std::array<double, kMaxBoards> w{}, f{}, temp{};
  std::array<uint64_t, kMaxBoards> n{}, err{};
  double stimW = 0;
  uint64_t stimN = 0;
  double heading = kNaN, pitch = kNaN, roll = kNaN;
  link::Commander* commander = nullptr;
  void onSensorFrame(const SensorFrame& fr) override {
    boards = fr.n_boards;
    ++frames;
    t_last = fr.t_s;
    for (int b = 0; b < fr.n_boards; ++b) {
      const auto& s = fr.boards[size_t(b)];
      if (s.has(kBoardError) || std::isnan(s.gyr_radps[0])) {
        ++err[size_t(b)];
        continue;
      }
      w[size_t(b)] += std::hypot(s.gyr_radps[0], s.gyr_radps[1], s.gyr_radps[2]);
      f[size_t(b)] += std::hypot(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]);
      temp[size_t(b)] += s.temp_degC;
      ++n[size_t(b)];
    }
  }
  void onStimSample(const StimSample& s) override {
    if (s.gyr_output == StimOutput::Rate && s.gyr_valid) {
      stimW += std::hypot(s.gyr[0], s.gyr[1], s.gyr[2]);
      ++stimN;
    }
  }
  void onAhrsSample(const AhrsSample& a) override {
    heading = a.heading_deg;
    pitch = a.pitch_deg;
    roll = a.roll_deg;
  }
  void onAck(const Ack& a) override {
    if (commander) commander->onAck(a);
  }
  void reset() {
    frames = 0;
    w.fill(0), f.fill(0), temp.fill(0), n.fill(0), err.fill(0);
    stimW = 0;
    stimN = 0;
  }
};

// The table and its alarm lines; one row() per second.
class Table {
 public:
  explicit Table(Window& w) : win_(w) {}

  // `t` labels the row (device or host seconds); `link` says why data may be
  // missing ("" when nothing is known).
  void row(double t, const DecodeStats& s, const std::string& link) {
    if (win_.boards > 0 && win_.boards != headerBoards_) {
      printHeader(win_.boards);
      headerBoards_ = win_.boards;
    }
    std::printf("%8.1f %7llu %5llu %5llu |", t, (unsigned long long)win_.frames,
                (unsigned long long)s.crc_errors, (unsigned long long)s.gaps);
    if (win_.frames == 0) {
      std::printf(" no data\n");
    } else {
      for (int b = 0; b < win_.boards; ++b) {
        const size_t i = size_t(b);
        if (win_.n[i] == 0) {
          std::printf("  b%-2d %20s", b + 1, win_.err[i] ? "NO DATA (board error)" : "-");
          continue;
        }
        const double k = 1.0 / double(win_.n[i]);
        std::printf("  b%-2d %7.3f %6.3f %6.2f", b + 1, win_.w[i] * k * kRadToDeg,
                    win_.f[i] * k / kG, win_.temp[i] * k);
      }
      std::printf(" | %12.4f | %6.1f %5.1f %5.1f\n",
                  win_.stimN ? win_.stimW / double(win_.stimN) * kRadToDeg : kNaN, win_.heading,
                  win_.pitch, win_.roll);
    }
    alarms(t, link);
    std::fflush(stdout);
    win_.reset();
  }

  void note(const std::string& line) {
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
  }

 private:
  static void printHeader(int boards) {
    std::printf("%8s %7s %5s %5s |", "t [s]", "fr/s", "crc", "gaps");
    for (int b = 0; b < boards; ++b) std::printf("  b%-2d |w| dps |f| g  T degC", b + 1);
    std::printf(" | stim |w| dps | ahrs hdg/pit/rol deg\n");
  }

  // Transitions only: one ALARM line when something stops, one OK line when
  // it is back.
  void alarms(double t, const std::string& link) {
    if (win_.frames == 0) {
      if (!noData_) {
        noData_ = true;
        noDataSince_ = lastData_;
        std::printf("ALARM: no data since t = %.1f s%s%s\n", noDataSince_, link.empty() ? "" : ": ",
                    link.c_str());
      }
      return;  // board alarms need frames
    }
    if (noData_) {
      noData_ = false;
      std::printf("OK: data again at t = %.1f s after %.1f s without\n", t, t - noDataSince_);
    }
    lastData_ = t;
    for (int b = 0; b < win_.boards; ++b) {
      const size_t i = size_t(b);
      const bool failed = win_.n[i] == 0 && win_.err[i] > 0;
      if (failed && !boardAlarm_[i]) {
        boardAlarm_[i] = true;
        std::printf(
            "ALARM: b%d failed at t = %.1f s: no valid sample in %llu frames (board "
            "error bit or no data)\n",
            b + 1, t, (unsigned long long)win_.err[i]);
      } else if (!failed && boardAlarm_[i] && win_.n[i] > 0) {
        boardAlarm_[i] = false;
        std::printf("OK: b%d valid again at t = %.1f s\n", b + 1, t);
      }
    }
  }

  Window& win_;
  int headerBoards_ = 0;
  bool noData_ = false;
  double noDataSince_ = 0, lastData_ = 0;
  std::array<bool, kMaxBoards> boardAlarm_{};
};

void printTotals(const DecodeStats& s) {
  std::printf(
      "frames=%llu crc_errors=%llu gaps=%llu skipped_bytes=%llu unknown_packets=%llu "
      "truncated=%llu\n",
      (unsigned long long)s.frames, (unsigned long long)s.crc_errors, (unsigned long long)s.gaps,
      (unsigned long long)s.skipped_bytes, (unsigned long long)s.unknown_packets,
      (unsigned long long)s.truncated);
  std::fflush(stdout);
}

int runDemo(const Args& args) {
  auto profile = args.choice("--profile", "flight", sim::motionProfileNames());
  if (!profile) return fail(profile.error().message, 2);
  auto seed = args.integer("--seed", 1, 0, std::numeric_limits<long long>::max());
  if (!seed) return fail(seed.error().message, 2);
  auto duration = args.number("--duration", 0, 1e-3, 1e7);
  if (!duration) return fail(duration.error().message, 2);
  auto speed = args.number("--speed", 1, 1e-3, 1e4);
  if (!speed) return fail(speed.error().message, 2);

  sim::SimConfig cfg = sim::defaultConfig();
  sim::SimOptions opt;
  opt.profile = *profile;
  opt.seed = uint64_t(*seed);
  opt.duration_s = args.has("--duration") ? *duration : 0.0;
  opt.faults = args.all("--fault");
  auto simulator = sim::Simulator::create(cfg, opt);
  if (!simulator) return fail("rimu monitor: " + simulator.error().message, 2);
  sim::VirtualDevice dev(std::move(*simulator), cfg, opt);

  std::printf("RIMU monitor: demo device (virtual cube, %s profile, %.0f s, seed %llu)\n",
              opt.profile.c_str(), dev.simulator().duration_s(), (unsigned long long)opt.seed);
  RimuDecoder decoder;
  Window win;
  Table table(win);
  std::vector<uint8_t> bytes;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  double next = 1.0;
  bool more = true;
  while (more && !gSignal.load()) {
    bytes.clear();
    more = dev.produce(next, bytes);
    decoder.feed(bytes.data(), bytes.size(), win);
    // Paced by the device's own clock: the row of second `next` is due at next / speed.
    std::this_thread::sleep_until(start + std::chrono::duration<double>(next / *speed));
    table.row(next, decoder.stats(), "");
    next += 1.0;
  }
  decoder.finish(win);
  printTotals(decoder.stats());
  return 0;
}

int runPort(const Args& args, const std::string& port) {
  for (const char* demoOnly : {"--profile", "--seed", "--fault", "--speed"})
    if (args.has(demoOnly))
      return fail(std::string("rimu monitor: ") + demoOnly + " applies to --demo only", 2);
  auto baud = args.integer("--baud", 115200, 50, 20000000);
  if (!baud) return fail(baud.error().message, 2);
  auto silence = args.number("--silence", 3, 0.1, 3600);
  if (!silence) return fail(silence.error().message, 2);
  auto duration = args.number("--duration", 0, 1e-3, 1e9);
  if (!duration) return fail(duration.error().message, 2);
  auto spec = link::portSpec(QString::fromStdString(port), qint32(*baud));
  if (!spec) return fail("rimu monitor: --port: " + spec.error().message, 2);
  spec->reconnect = true;
  spec->silence_s = *silence;
  const bool start = !args.has("--no-start");

  static int argc = 1;
  static char arg0[] = "rimu";
  static char* argv[] = {arg0, nullptr};
  QCoreApplication app(argc, argv);

  std::unique_ptr<link::Source> source = link::makeSource(*spec);
  RimuDecoder decoder;
  Window win;
  Table table(win);
  struct Bytes final : link::ByteSink {
    RimuDecoder* dec;
    Window* win;
    void onBytes(const uint8_t* p, size_t n) override { dec->feed(p, n, *win); }
    double deviceTime_s() const override { return win->t_last; }
  } sink;
  sink.dec = &decoder;
  sink.win = &win;
  source->setSink(&sink);
  link::Commander commander([&](const std::vector<uint8_t>& b) {
    source->write(QByteArray(reinterpret_cast<const char*>(b.data()), qsizetype(b.size())));
  });
  win.commander = &commander;
  const auto status = [&] {
    if (auto* serial = dynamic_cast<link::SerialSource*>(source.get()))
      return serial->status().toStdString();
    return source->describe().toStdString() + ": connected";
  };

  std::printf("RIMU monitor: %s (t = seconds since the monitor started)\n",
              source->describe().toStdString().c_str());
  std::fflush(stdout);
  std::string linkState = "not connected yet";
  bool everOpened = false;
  int rc = 0;
  const auto quit = [&](int code) {
    rc = code;
    source->close();
    app.quit();
  };
  const auto reportCommand = [&](const link::CommandResult& r) {
    if (!r.ok) table.note("warning: " + r.message);
  };
  QObject::connect(source.get(), &link::Source::opened, [&] {
    everOpened = true;
    linkState.clear();
    table.note("link: " + status());
    const double now = hostNow_s();
    if (start) {
      commander.getInfo(now, reportCommand);
      commander.start(now, reportCommand);
    }
  });
  QObject::connect(source.get(), &link::Source::reconnecting, [&](const QString& msg) {
    linkState = msg.toStdString();
    commander.cancelAll("the link went away before the answer");
    table.note("ALARM: " + linkState);
  });
  QObject::connect(source.get(), &link::Source::failed, [&](const QString& msg) {
    std::fflush(stdout);
    std::fprintf(stderr, "rimu monitor: %s\n", qPrintable(msg));
    quit(1);
  });

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  QTimer second;
  second.setInterval(1000);
  QObject::connect(&second, &QTimer::timeout, [&] {
    if (everOpened) table.row(std::round(elapsed()), decoder.stats(), linkState);
  });
  QTimer poll;
  poll.setInterval(100);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    commander.poll(hostNow_s());
    if (gSignal.load()) return quit(0);
    if (*duration > 0 && elapsed() >= *duration) return quit(0);
  });
  second.start();
  poll.start();
  QTimer::singleShot(0, source.get(), [&] { source->open(); });
  app.exec();
  if (rc == 0) {
    decoder.finish(win);
    printTotals(decoder.stats());
  }
  return rc;
}

}  // namespace

namespace {

int runMonitor(const Args& args) {
  if (!args.positional().empty())
    return fail("rimu monitor: unexpected argument '" + args.positional()[0] + "'", 2);
  const auto port = args.get("--port");
  if (args.has("--demo") == bool(port))
    return fail("rimu monitor: give exactly one of --demo or --port PATH", 2);
  if (!port)
    for (const char* portOnly : {"--baud", "--silence", "--no-start"})
      if (args.has(portOnly))
        return fail(std::string("rimu monitor: ") + portOnly + " applies to --port only", 2);
  gSignal = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  const int rc = port ? runPort(args, *port) : runDemo(args);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return rc;
}

}  // namespace

const CommandSpec kMonitorCommand{
    "monitor",
    "live text view of a device (serial, pty, tcp/udp, demo) with alarm lines",
    "rimu monitor (--demo | --port PATH) [OPTIONS]",
    "Shows a live stream once per second: frame rate, CRC errors and sequence "
    "gaps, per-board mean |angular rate| (deg/s), |specific force| (g) and "
    "temperature (degC), the STIM300 and the AHRS. An 'ALARM:' line when the "
    "data stop, the link goes away or a board has no valid sample for a "
    "second; an 'OK:' line when it is back. With --port it reconnects by "
    "itself, sends GET_INFO and START on connecting (unless --no-start) and "
    "runs until SIGINT/SIGTERM or --duration. Exit 1 when the port cannot be "
    "opened.",
    kSpecs,
    "rimu monitor --port /dev/ttyACM0",
    runMonitor};

}  // namespace rimu::cli
