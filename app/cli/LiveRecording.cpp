// SPDX-License-Identifier: GPL-3.0-or-later
#include "LiveRecording.h"

#include <QCoreApplication>
#include <QTimer>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/Time.h"
#include "link/Commander.h"
#include "link/SerialSource.h"
#include "record/Manifest.h"
#include "record/Recorder.h"

namespace rimu::cli {

namespace {
std::atomic<int> gSignal{0};
void onSignal(int s) { gSignal = s; }

class RecorderSink final : public link::ByteSink {
 public:
  explicit RecorderSink(record::Recorder& r) : r_(r) {}
  void onBytes(const uint8_t* p, size_t n) override { (void)r_.append(p, n, hostNow_s()); }
  double deviceTime_s() const override { return kNaN; }

 private:
  record::Recorder& r_;
};
}  // namespace

int runLive(const LiveOptions& opt) {
  namespace fs = std::filesystem;
  const std::string who = "rimu " + opt.command + ": ";
  auto spec = link::portSpec(QString::fromStdString(opt.port), opt.baud);
  if (!spec) {
    std::fprintf(stderr, "%s--port: %s\n", who.c_str(), spec.error().message.c_str());
    return 2;
  }
  const bool network = spec->kind == link::SourceSpec::Network;
  std::error_code ec;
  const bool dirExisted = fs::exists(opt.dir, ec);
  record::RecorderOptions ro;
  ro.dir = opt.dir;
  ro.resume = opt.resume;
  ro.source = {{"kind", network ? "network" : "serial"}, {"path", opt.port}};
  if (!network) ro.source["baud"] = opt.baud;
  ro.configuration = opt.configuration;
  ro.frames = opt.frames;
  auto rec = record::Recorder::create(ro, hostNow_s());
  if (!rec) {
    std::fprintf(stderr, "%s%s\n", who.c_str(), rec.error().message.c_str());
    return 1;
  }
  record::Recorder& recorder = **rec;

  static int argc = 1;
  static char arg0[] = "rimu";
  static char* argv[] = {arg0, nullptr};
  QCoreApplication app(argc, argv);

  spec->reconnect = true;
  spec->silence_s = opt.silence_s;
  std::unique_ptr<link::Source> sourcePtr = link::makeSource(*spec);
  link::Source& source = *sourcePtr;
  RecorderSink sink(recorder);
  source.setSink(&sink);
  bool everOpened = false;
  const auto status = [&] {
    if (auto* serial = dynamic_cast<link::SerialSource*>(&source)) return serial->status();
    return source.describe() + QStringLiteral(": connected");
  };

  link::Commander commander([&](const std::vector<uint8_t>& b) {
    source.write(QByteArray(reinterpret_cast<const char*>(b.data()), qsizetype(b.size())));
  });
  recorder.setAckHandler([&](const Ack& a) { commander.onAck(a); });
  const auto report = [&](const link::CommandResult& r) {
    recorder.event(hostNow_s(), "command", r.message);
    if (!r.ok)
      std::fprintf(stderr, "%swarning: %s\n", who.c_str(), r.message.c_str());
    else if (!opt.quiet && r.type == RIMU_CMD_READ_WEIGHTS)
      std::fprintf(stderr, "%s%s\n", who.c_str(), r.message.c_str());
  };

  int rc = 0;
  std::string stopReason;
  const auto finish = [&](const std::string& reason, int code) {
    if (!stopReason.empty()) return;
    stopReason = reason;
    rc = code;
    source.close();
    app.quit();
  };

  QObject::connect(&source, &link::Source::opened, [&] {
    everOpened = true;
    const double now = hostNow_s();
    recorder.linkBack(now, status().toStdString());
    if (!opt.quiet) std::fprintf(stderr, "%s%s\n", who.c_str(), qPrintable(status()));
    // On every connection: ask who it is, configure, start.
    commander.getInfo(now, report);
    if (opt.rate_hz) commander.setRate(*opt.rate_hz, now, report);
    if (opt.start) commander.start(now, report);
    if (opt.weights) commander.uploadWeights(*opt.weights, now, report);
  });
  QObject::connect(&source, &link::Source::reconnecting, [&](const QString& msg) {
    const double now = hostNow_s();
    recorder.linkLost(now, msg.toStdString());
    commander.cancelAll("the link went away before the answer");
    std::fprintf(stderr, "%s%s\n", who.c_str(), qPrintable(msg));
  });
  QObject::connect(&source, &link::Source::failed, [&](const QString& msg) {
    std::fprintf(stderr, "%s%s\n", who.c_str(), qPrintable(msg));
    finish(msg.toStdString(), 1);
  });

  const double t0 = hostNow_s();
  QTimer poll;
  poll.setInterval(100);
  QObject::connect(&poll, &QTimer::timeout, [&] {
    const double now = hostNow_s();
    if (auto s = recorder.poll(now); !s) {
      std::fprintf(stderr, "%s%s\n", who.c_str(), s.error().message.c_str());
      return finish(s.error().message, 1);
    }
    commander.poll(now);
    if (const int sig = gSignal.load()) return finish(sig == SIGINT ? "SIGINT" : "SIGTERM", 0);
    if (opt.duration_s > 0 && now - t0 >= opt.duration_s)
      return finish("duration reached (" + std::to_string(opt.duration_s) + " s)", 0);
    if (opt.tick && opt.tick(now)) return finish(opt.tickStopReason, 0);
  });

  gSignal = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGPIPE, SIG_IGN);
  poll.start();
  QTimer::singleShot(0, &source, [&] { source.open(); });
  app.exec();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (auto s = recorder.close(hostNow_s(), stopReason); !s) {
    if (rc == 0) std::fprintf(stderr, "%s%s\n", who.c_str(), s.error().message.c_str());
    rc = 1;
  }
  // The port never opened (a typo): nothing was recorded, so what create()
  // made goes again and the corrected command can use the same DIR.
  if (!everOpened && rc != 0 && !opt.resume) {
    sourcePtr.reset();
    rec->reset();
    if (!dirExisted) {
      fs::remove_all(opt.dir, ec);
    } else {
      for (const char* f : {record::kStreamName, record::kHostTimesName, record::kManifestName})
        fs::remove(fs::path(opt.dir) / f, ec);
    }
    std::fprintf(stderr, "%snothing recorded; %s %s\n", who.c_str(), opt.dir.c_str(),
                 dirExisted ? "left as it was" : "removed");
    return rc;
  }
  if (!opt.quiet) {
    const DecodeStats& st = recorder.stats();
    std::fprintf(stderr,
                 "%s%s: %llu bytes, %llu frames, %zu gaps in the link, %llu packets lost, %llu "
                 "CRC errors; stopped: %s\n",
                 who.c_str(), opt.dir.c_str(), (unsigned long long)recorder.bytes(),
                 (unsigned long long)st.frames, recorder.manifest().gaps.size(),
                 (unsigned long long)st.lost_packets, (unsigned long long)st.crc_errors,
                 stopReason.c_str());
  }
  return rc;
}

}  // namespace rimu::cli
