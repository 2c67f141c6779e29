// SPDX-License-Identifier: GPL-3.0-or-later
// rimu simulate: the virtual cube, to a file (as fast as possible) or on a
// pseudo-terminal (in real time x speed, answering commands like firmware).
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "Args.h"
#include "Commands.h"
#include "Pty.h"
#include "common/Files.h"
#include "protocol/PacketFifo.h"
#include "sim/Simulator.h"
#include "sim/Truth.h"
#include "sim/VirtualDevice.h"

namespace rimu::cli {
namespace {

const std::vector<OptionSpec> kSpecs = {
    {"--config", "FILE", "simulator configuration (JSON, docs/sim-config.md); default: built in"},
    {"--print-config", "",
     "print the full default configuration (or FILE's, with --config) and exit"},
    {"--profile", "P", "motion: static (default), turntable, tumble, flight"},
    {"--duration", "S",
     "simulated seconds (default: the profile's own length; static 120 s; with --pty: until "
     "stopped)"},
    {"--rate", "HZ", "frame rate in Hz (default 125)"},
    {"--latitude", "DEG", "latitude in degrees for gravity, Earth rate (default: configuration)"},
    {"--seed", "N", "random seed (default 1); same seed, same bytes"},
    {"--fault", "SPEC",
     "inject a fault: BOARD[.SENSOR[.AXIS]]:KIND@T_S[+DUR_S][:VALUE], KIND stuck, spike, dropout, "
     "bias-step, noise; e.g. b3.gyr.z:stuck@600",
     true},
    {"--disturb", "SPEC",
     "disturb the environment (every sensor; the truth stays): KIND@T_S[+DUR_S][:VALUE[,VALUE2]], "
     "KIND tap (peak g[,taps/s]), vibration (g[,Hz]), magnet (uT, fixed, magnetic east), "
     "attached-magnet (uT, body x), field-drift (deg); e.g. magnet@50+20:30 (docs/simulator.md)",
     true},
    {"--truth", "FILE", "write the true attitude: t_s,qw,qx,qy,qz,heading,pitch,roll (deg)"},
    {"--out", "FILE", "write the byte stream to FILE as fast as possible"},
    {"--pty", "", "serve the stream on a new pseudo-terminal in real time; prints its path"},
    {"--link", "PATH", "with --pty: keep a symlink PATH to the current pty"},
    {"--speed", "X", "with --pty: run at X times real time (default 1)"},
};

std::atomic<bool> gStop{false};
void onSignal(int) { gStop = true; }

int runToFile(sim::VirtualDevice& dev, const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(path.c_str(), "wb"), std::fclose);
  if (!out) return fail("rimu simulate: cannot create " + path + ": " + std::strerror(errno));
  std::vector<uint8_t> buf;
  buf.reserve(1 << 21);
  bool more = true;
  while (more && !gStop) {
    buf.clear();
    more = dev.produce(dev.time_s() + 10.0, buf);
    if (std::fwrite(buf.data(), 1, buf.size(), out.get()) != buf.size())
      return fail("rimu simulate: cannot write " + path + ": " + std::strerror(errno));
  }
  if (std::fflush(out.get()) != 0)
    return fail("rimu simulate: cannot write " + path + ": " + std::strerror(errno));
  return 0;
}

// The firmware's output FIFO in bytes at 1x: about 2.5 s of the default
// cube's stream (six boards, STIM300 and AHRS: ~26 kB/s). Scaled with
// --speed so a reader on a loaded host gets the same slack in wall time.
constexpr size_t kFifoBytesAt1x = 64 * 1024;

int runOnPty(sim::VirtualDevice& dev, const std::string& link, double speed) {
  auto pty = Pty::open(link);
  if (!pty) return fail("rimu simulate: " + pty.error().message);
  std::printf("%s\n", pty->path().c_str());
  std::fflush(stdout);
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  // Whole packets only: a slow reader makes the FIFO drop whole packets
  // (a gap in seq for the host), never cut one (docs/protocol.md section 1).
  PacketFifo fifo(size_t(double(kFifoBytesAt1x) * std::max(1.0, speed)));
  std::vector<uint8_t> out, in(4096);
  uint64_t reported = 0;
  auto lastReport = start;
  bool more = true;
  while (more && !gStop) {
    const double t = std::chrono::duration<double>(clock::now() - start).count() * speed;
    more = dev.produce(t, out);
    fifo.push(out.data(), out.size());
    out.clear();
    // Said once when it starts, then at most once a second while it goes on.
    if (fifo.droppedPackets() > reported &&
        (reported == 0 || clock::now() - lastReport >= std::chrono::seconds(1))) {
      if (reported == 0)
        std::fprintf(stderr,
                     "rimu simulate: the reader is too slow: output FIFO (%zu bytes) full, "
                     "dropping whole packets\n",
                     fifo.capacity());
      else
        std::fprintf(stderr, "rimu simulate: %llu packets dropped whole so far\n",
                     static_cast<unsigned long long>(fifo.droppedPackets()));
      reported = fifo.droppedPackets();
      lastReport = clock::now();
    }
    while (!fifo.empty()) {
      const ssize_t w = ::write(pty->fd(), fifo.data(), fifo.size());
      if (w > 0) {
        fifo.consume(size_t(w));
        continue;
      }
      if (w < 0 && errno == EINTR) continue;
      break;  // EAGAIN: the pty is full; the rest waits in the FIFO
    }
    pollfd p{pty->fd(), short(POLLIN | (fifo.empty() ? 0 : POLLOUT)), 0};
    if (::poll(&p, 1, 4) > 0 && (p.revents & POLLIN)) {
      const ssize_t r = ::read(pty->fd(), in.data(), in.size());
      if (r > 0) dev.receive(in.data(), size_t(r));
    }
  }
  if (fifo.droppedPackets() > 0)
    std::fprintf(stderr,
                 "rimu simulate: %llu packets (%llu bytes) dropped whole by a slow reader\n",
                 static_cast<unsigned long long>(fifo.droppedPackets()),
                 static_cast<unsigned long long>(fifo.droppedBytes()));
  return 0;
}

}  // namespace

namespace {

int runSimulate(const Args& args) {
  if (!args.positional().empty())
    return fail("rimu simulate: unexpected argument '" + args.positional()[0] + "'", 2);

  sim::SimConfig cfg = sim::defaultConfig();
  if (auto path = args.get("--config")) {
    auto text = readWholeFile(*path);
    if (!text) return fail("rimu simulate: " + text.error().message);
    auto parsed = sim::parseConfig(*text);
    if (!parsed) return fail("rimu simulate: " + *path + ": " + parsed.error().message);
    cfg = std::move(*parsed);
  }
  if (args.has("--print-config")) {
    std::fputs(sim::toJson(cfg).c_str(), stdout);
    std::fputc('\n', stdout);
    return 0;
  }

  sim::SimOptions opt;
  auto profile = args.choice("--profile", "static", sim::motionProfileNames());
  if (!profile) return fail(profile.error().message, 2);
  opt.profile = *profile;
  const bool pty = args.has("--pty");
  auto duration = args.number("--duration", 0, 1e-3, 1e7);
  if (!duration) return fail(duration.error().message, 2);
  opt.duration_s = args.has("--duration") ? *duration
                   : pty                  ? 1e9
                                          : 0.0;  // --pty: until stopped (31 years)
  auto rate = args.number("--rate", 125, 1, 2000);
  if (!rate) return fail(rate.error().message, 2);
  opt.rate_hz = *rate;
  auto lat = args.number("--latitude", 0, -90, 90);
  if (!lat) return fail(lat.error().message, 2);
  if (args.has("--latitude")) opt.latitude_deg = *lat;
  auto seed = args.integer("--seed", 1, 0, std::numeric_limits<long long>::max());
  if (!seed) return fail(seed.error().message, 2);
  opt.seed = uint64_t(*seed);
  opt.faults = args.all("--fault");
  opt.disturbances = args.all("--disturb");
  auto speed = args.number("--speed", 1, 1e-3, 1e4);
  if (!speed) return fail(speed.error().message, 2);

  const auto out = args.get("--out");
  if (bool(out) == pty)
    return fail(
        "rimu simulate: give exactly one of --out FILE or --pty (see 'rimu simulate --help')", 2);
  if (args.has("--link") && !pty) return fail("rimu simulate: --link needs --pty", 2);
  if (args.has("--speed") && !pty) return fail("rimu simulate: --speed needs --pty", 2);

  auto simulator = sim::Simulator::create(cfg, opt);
  if (!simulator) return fail("rimu simulate: " + simulator.error().message, 2);

  std::unique_ptr<sim::TruthWriter> truth;
  if (auto tpath = args.get("--truth")) {
    auto w = sim::TruthWriter::open(*tpath);
    if (!w) return fail("rimu simulate: " + w.error().message);
    truth = std::move(*w);
    (*simulator)->setTruthCallback([t = truth.get()](double t_s, const sim::Kinematics& k) {
      t->write(t_s, k);
    });
  }
  sim::VirtualDevice dev(std::move(*simulator), cfg, opt);

  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  const int rc =
      pty ? runOnPty(dev, args.get("--link").value_or(""), *speed) : runToFile(dev, *out);
  if (truth) {
    if (auto st = truth->close(); !st) return fail("rimu simulate: " + st.error().message);
  }
  return rc;
}

}  // namespace

const CommandSpec kSimulateCommand{
    "simulate",
    "run the virtual cube: write a recording or serve a pseudo-terminal",
    "rimu simulate [OPTIONS] (--out FILE | --pty [--link PATH] [--speed X])",
    "Runs the virtual cube (six SensorTile boards, a STIM300 and an AHRS "
    "by default) and emits exactly the bytes its firmware would.",
    kSpecs,
    "rimu simulate --profile tumble --seed 7 --out tumble.rimu --truth "
    "tumble-truth.csv",
    runSimulate};

}  // namespace rimu::cli
