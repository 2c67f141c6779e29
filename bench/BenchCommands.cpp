// SPDX-License-Identifier: GPL-3.0-or-later
// Whole commands on generated recordings (issue 19): `rimu allan` on a
// 48-hour recording (21.6 M frames, 5.4 GB), `rimu decode --stats` and
// `rimu decode --csv` — the real program as a user runs it, in a child
// process, timed by the wall clock, its peak RSS from wait4().
//
// Skipped unless asked: the recordings take minutes to generate and the 48 h
// run reads 5.4 GB. Set RIMU_BENCH_DATA to a directory (outside the source
// tree); the recordings s48.rimu (48 h), s4.rimu (4 h) and s1.rimu (1 h) are
// generated there with `rimu simulate --profile static --seed 7` when missing:
//   RIMU_BENCH_DATA=/work/data-bench build/release/bench/bench_commands
// Counters: wall_s (whole process), peak_rss_MB, frames_per_s / rows_per_s.
// RIMU_BENCH_CLI=/path/to/rimu runs another build of the program instead
// (the same runs before and after a change).
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

extern char** environ;

namespace {

const char* dataDir() { return std::getenv("RIMU_BENCH_DATA"); }

struct Run {
  bool ok = false;
  double wall_s = 0;
  double peak_rss_mb = 0;
  double cpu_s = 0;  // user + system CPU of the child: the load of others hardly moves it
};

// Runs RIMU_CLI with args, stdout and stderr to /dev/null.
Run run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  const char* other = std::getenv("RIMU_BENCH_CLI");  // another build, e.g. the one before a change
  std::string exe = other ? other : RIMU_CLI;
  argv.push_back(exe.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ) != 0) return r;
  int status = 0;
  rusage ru{};
  if (wait4(pid, &status, 0, &ru) != pid) return r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_mb = double(ru.ru_maxrss) / 1024.0;  // KiB -> MiB
  auto sec = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  r.cpu_s = sec(ru.ru_utime) + sec(ru.ru_stime);
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  posix_spawn_file_actions_destroy(&fa);
  return r;
}

// The recording of `hours` hours in RIMU_BENCH_DATA, generated if missing.
std::string recording(int hours) {
  const std::string path = std::string(dataDir()) + "/s" + std::to_string(hours) + ".rimu";
  struct stat st {};
  if (stat(path.c_str(), &st) == 0 && st.st_size > 0) return path;
  mkdir(dataDir(), 0755);
  const Run g = run({"simulate", "--profile", "static", "--duration",
                     std::to_string(hours * 3600), "--seed", "7", "--out", path});
  return g.ok ? path : std::string();
}

bool skipUnlessAsked(benchmark::State& state) {
  if (dataDir()) return false;
  state.SkipWithError("set RIMU_BENCH_DATA=DIR to run (generates 48 h / 4 h / 1 h recordings)");
  return true;
}

void command(benchmark::State& state, int hours, std::vector<std::string> args, double perHour,
             const char* rateName) {
  if (skipUnlessAsked(state)) return;
  const std::string in = recording(hours);
  if (in.empty()) {
    state.SkipWithError("cannot generate the recording");
    return;
  }
  for (auto& a : args)
    if (a == "IN") a = in;
  Run r;
  for (auto _ : state) {
    r = run(args);
    if (!r.ok) {
      state.SkipWithError("the command failed");
      return;
    }
    state.SetIterationTime(r.wall_s);
  }
  state.counters["wall_s"] = r.wall_s;
  state.counters["peak_rss_MB"] = r.peak_rss_mb;
  state.counters["cpu_s"] = r.cpu_s;
  if (perHour > 0) state.counters[rateName] = perHour * hours / r.wall_s;
}

constexpr double kFramesPerHour = 125.0 * 3600;

void BM_Allan48h36Channels(benchmark::State& state) {
  command(state, 48,
          {"allan", "IN", "--skip", "1200", "--channels", "b*.gyr*,b*.acc*", "--params", "--json",
           "/dev/null"},
          0, "");
}
void BM_Allan4h60ChannelsOctave(benchmark::State& state) {
  command(state, 4, {"allan", "IN", "--channels", "b*", "--taus", "octave", "--csv", "/dev/null"},
          0, "");
  state.counters["s_per_channel"] = state.counters["wall_s"] / 60;
}
void BM_DecodeStats48h(benchmark::State& state) {
  command(state, 48, {"decode", "IN", "--stats"}, kFramesPerHour, "frames_per_s");
}
void BM_DecodeStats1h(benchmark::State& state) {
  command(state, 1, {"decode", "IN", "--stats"}, kFramesPerHour, "frames_per_s");
}
void BM_DecodeCsv1h(benchmark::State& state) {
  const std::string out = std::string(dataDir() ? dataDir() : "/tmp") + "/s1.csv";
  command(state, 1, {"decode", "IN", "--csv", out}, kFramesPerHour, "rows_per_s");
  std::remove(out.c_str());
}

BENCHMARK(BM_Allan48h36Channels)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_Allan4h60ChannelsOctave)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_DecodeStats48h)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_DecodeStats1h)->UseManualTime()->Iterations(3)->Unit(benchmark::kSecond);
BENCHMARK(BM_DecodeCsv1h)->UseManualTime()->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
