// SPDX-License-Identifier: GPL-3.0-or-later
// rimu monitor: a live text view of a stream for lab PCs without a display —
// once per second, the frame rate, the link's error counters and, per board,
// the mean angular rate, specific force and temperature, beside the STIM300
// and AHRS references.
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <thread>

#include "Args.h"
#include "Commands.h"
#include "protocol/RimuDecoder.h"
#include "sim/VirtualDevice.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"--demo", "", "monitor the built-in demo device (the virtual cube, in process)"},
    {"--profile", "P", "demo motion: static, turntable, tumble, flight (default flight)"},
    {"--seed", "N", "demo random seed (default 1)"},
    {"--fault", "SPEC", "demo: inject a fault, as in 'rimu simulate'", true},
    {"--duration", "S", "stop after S seconds of device time (default: the profile's length)"},
    {"--speed", "X", "run X times faster than real time (default 1)"},
};

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kG = 9.80665;

// Per-second statistics of the decoded stream.
struct Window final : FrameSink {
  int boards = 0;
  uint64_t frames = 0;
  double t_last = 0;
  std::array<double, kMaxBoards> w{}, f{}, temp{};
  std::array<uint64_t, kMaxBoards> n{}, err{};
  double stimW = 0;
  uint64_t stimN = 0;
  double heading = kNaN, pitch = kNaN, roll = kNaN;
  void onSensorFrame(const SensorFrame& fr) override {
    boards = fr.n_boards;
    ++frames;
    t_last = fr.t_s;
    for (int b = 0; b < fr.n_boards; ++b) {
      const auto& s = fr.boards[b];
      if (s.has(kBoardError) || std::isnan(s.gyr_radps[0])) {
        ++err[b];
        continue;
      }
      w[b] += std::hypot(s.gyr_radps[0], s.gyr_radps[1], s.gyr_radps[2]);
      f[b] += std::hypot(s.acc_mps2[0], s.acc_mps2[1], s.acc_mps2[2]);
      temp[b] += s.temp_degC;
      ++n[b];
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
  void reset() {
    frames = 0;
    w.fill(0), f.fill(0), temp.fill(0), n.fill(0), err.fill(0);
    stimW = 0;
    stimN = 0;
  }
};

void printHeader(int boards) {
  std::printf("%8s %7s %5s %5s |", "t [s]", "fr/s", "crc", "gaps");
  for (int b = 0; b < boards; ++b) std::printf("  b%-2d |w| dps |f| g  T degC", b + 1);
  std::printf(" | stim |w| dps | ahrs hdg/pit/rol deg\n");
}

}  // namespace

int runMonitor(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i)
    if (std::strcmp(argv[i], "--help") == 0) {
      std::fputs(formatHelp("rimu monitor --demo [OPTIONS]",
                            "Shows a live stream once per second: frame rate, CRC errors and "
                            "sequence gaps, per-board mean |angular rate| (deg/s), |specific "
                            "force| (g) and temperature (degC), the STIM300 and the AHRS. Serial "
                            "ports come with the serial link; until then --demo.",
                            kSpecs, "rimu monitor --demo --profile flight --speed 4")
                     .c_str(),
                 stdout);
      return 0;
    }
  auto args = Args::parse("monitor", kSpecs, argc, argv, first);
  if (!args) return fail(args.error().message, 2);
  if (!args->has("--demo"))
    return fail("rimu monitor: give --demo (serial ports arrive with the serial link)", 2);
  auto profile = args->choice("--profile", "flight", sim::motionProfileNames());
  if (!profile) return fail(profile.error().message, 2);
  auto seed = args->integer("--seed", 1, 0, std::numeric_limits<long long>::max());
  if (!seed) return fail(seed.error().message, 2);
  auto duration = args->number("--duration", 0, 1e-3, 1e7);
  if (!duration) return fail(duration.error().message, 2);
  auto speed = args->number("--speed", 1, 1e-3, 1e4);
  if (!speed) return fail(speed.error().message, 2);

  sim::SimConfig cfg = sim::defaultConfig();
  sim::SimOptions opt;
  opt.profile = *profile;
  opt.seed = uint64_t(*seed);
  opt.duration_s = args->has("--duration") ? *duration : 0.0;
  opt.faults = args->all("--fault");
  auto simulator = sim::Simulator::create(cfg, opt);
  if (!simulator) return fail("rimu monitor: " + simulator.error().message, 2);
  sim::VirtualDevice dev(std::move(*simulator), cfg, opt);

  std::printf("RIMU monitor: demo device (virtual cube, %s profile, %.0f s, seed %llu)\n",
              opt.profile.c_str(), dev.simulator().duration_s(), (unsigned long long)opt.seed);
  RimuDecoder decoder;
  Window win;
  std::vector<uint8_t> bytes;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  double next = 1.0;
  bool more = true, header = false;
  while (more) {
    bytes.clear();
    more = dev.produce(next, bytes);
    decoder.feed(bytes.data(), bytes.size(), win);
    const auto due = start + std::chrono::duration<double>(next / *speed);
    std::this_thread::sleep_until(due);
    if (!header && win.boards > 0) {
      printHeader(win.boards);
      header = true;
    }
    const DecodeStats& s = decoder.stats();
    std::printf("%8.1f %7llu %5llu %5llu |", next, (unsigned long long)win.frames,
                (unsigned long long)s.crc_errors, (unsigned long long)s.gaps);
    for (int b = 0; b < win.boards; ++b) {
      if (win.n[b] == 0) {
        std::printf("  b%-2d %26s", b + 1, win.err[b] ? "NO DATA (board error)" : "-");
        continue;
      }
      const double k = 1.0 / double(win.n[b]);
      std::printf("  b%-2d %7.3f %6.3f %6.2f", b + 1, win.w[b] * k * kRadToDeg, win.f[b] * k / kG,
                  win.temp[b] * k);
    }
    std::printf(" | %12.4f | %6.1f %5.1f %5.1f\n",
                win.stimN ? win.stimW / double(win.stimN) * kRadToDeg : kNaN, win.heading,
                win.pitch, win.roll);
    std::fflush(stdout);
    win.reset();
    next += 1.0;
  }
  decoder.finish(win);
  const DecodeStats& s = decoder.stats();
  std::printf(
      "frames=%llu crc_errors=%llu gaps=%llu skipped_bytes=%llu unknown_packets=%llu "
      "truncated=%llu\n",
      (unsigned long long)s.frames, (unsigned long long)s.crc_errors, (unsigned long long)s.gaps,
      (unsigned long long)s.skipped_bytes, (unsigned long long)s.unknown_packets,
      (unsigned long long)s.truncated);
  return 0;
}

}  // namespace rimu::cli
