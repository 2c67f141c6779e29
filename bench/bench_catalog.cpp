// SPDX-License-Identifier: GPL-3.0-or-later
// Catalog speed on a real SQLite file (issue 7): importing one session of
// 100 boards (6 channels each, 5 terms and 20 Allan points per channel, in
// one transaction), and the batch query with outliers for 100 boards; the
// station catalog view's queries on a big catalog (history, compare,
// calibrations).
#include <benchmark/benchmark.h>

#include <QTemporaryDir>

#include "SyntheticAllan.h"
#include "calib/Calibration.h"
#include "catalog/Catalog.h"

namespace {
using namespace rimu;
using namespace rimu::catalog;

// 100 boards, 20 Allan points per channel.
record::AllanResult boards(int n) { return rimu::test::syntheticAllan(n, 0.2, 20); }

void BM_Import100Boards(benchmark::State& state) {
  const record::AllanResult r = boards(100);
  QTemporaryDir dir;
  int i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    auto c = Catalog::open(dir.filePath(QStringLiteral("import-%1.sqlite").arg(i++)));
    if (!c) state.SkipWithError(c.error().message.c_str());
    ImportOptions o;
    o.batch = "BENCH";
    state.ResumeTiming();
    auto s = c->importAllan(r, o);
    if (!s) state.SkipWithError(s.error().message.c_str());
    benchmark::DoNotOptimize(s);
  }
  state.counters["boards"] = 100;
}
BENCHMARK(BM_Import100Boards)->Unit(benchmark::kMillisecond);

void BM_BatchQuery100Boards(benchmark::State& state) {
  QTemporaryDir dir;
  auto c = Catalog::open(dir.filePath(QStringLiteral("query.sqlite")));
  if (!c) {
    state.SkipWithError(c.error().message.c_str());
    return;
  }
  ImportOptions o;
  o.batch = "BENCH";
  const record::AllanResult r = boards(100);
  // Two sessions per board: the query must pick each board's newest.
  for (int k = 0; k < 2; ++k)
    if (auto s = c->importAllan(r, o); !s) state.SkipWithError(s.error().message.c_str());
  for (auto _ : state) {
    auto v = c->batch("BENCH");
    if (!v) state.SkipWithError(v.error().message.c_str());
    benchmark::DoNotOptimize(v);
  }
  state.counters["boards"] = 100;
}
BENCHMARK(BM_BatchQuery100Boards)->Unit(benchmark::kMillisecond);

// The station's catalog view on a big catalog: what it asks when a user
// clicks a board (its history over 50 sessions of 10 boards), compares two batches of
// 100 boards, and lists 500 calibration versions.
void BM_BoardHistory50Sessions(benchmark::State& state) {
  QTemporaryDir dir;
  auto c = Catalog::open(dir.filePath(QStringLiteral("history.sqlite")));
  if (!c) {
    state.SkipWithError(c.error().message.c_str());
    return;
  }
  ImportOptions o;
  o.batch = "BENCH";
  const record::AllanResult r = boards(10);  // the history query scales with sessions
  for (int k = 0; k < 50; ++k)
    if (auto s = c->importAllan(r, o); !s) state.SkipWithError(s.error().message.c_str());
  for (auto _ : state) {
    auto h = c->boardHistory("BENCH-b5");
    if (!h || h->sessions.size() != 50) state.SkipWithError("history");
    benchmark::DoNotOptimize(h);
  }
  state.counters["sessions"] = 50;
}
BENCHMARK(BM_BoardHistory50Sessions)->Unit(benchmark::kMillisecond);

void BM_CompareTwoBatches100Boards(benchmark::State& state) {
  QTemporaryDir dir;
  auto c = Catalog::open(dir.filePath(QStringLiteral("compare.sqlite")));
  if (!c) {
    state.SkipWithError(c.error().message.c_str());
    return;
  }
  for (const char* b : {"A", "B"}) {
    ImportOptions o;
    o.batch = b;
    if (auto s = c->importAllan(boards(100), o); !s) state.SkipWithError(s.error().message.c_str());
  }
  for (auto _ : state) {
    auto v = c->compare("A", "B");
    if (!v) state.SkipWithError(v.error().message.c_str());
    benchmark::DoNotOptimize(v);
  }
}
BENCHMARK(BM_CompareTwoBatches100Boards)->Unit(benchmark::kMillisecond);

void BM_List500Calibrations(benchmark::State& state) {
  QTemporaryDir dir;
  auto c = Catalog::open(dir.filePath(QStringLiteral("cal.sqlite")));
  if (!c) {
    state.SkipWithError(c.error().message.c_str());
    return;
  }
  calib::Calibration cal;
  for (int b = 1; b <= 6; ++b) cal.board("b" + std::to_string(b)).latency_ms = 1.0 * b;
  const std::string text = calib::toJson(cal);
  for (int i = 0; i < 500; ++i)
    if (auto r = c->importCalibration(text, {"CUBE-" + std::to_string(i % 10), 0, "", "c.json"});
        !r)
      state.SkipWithError(r.error().message.c_str());
  for (auto _ : state) {
    auto l = c->calibrations();
    if (!l || l->size() != 500) state.SkipWithError("calibrations");
    benchmark::DoNotOptimize(l);
  }
}
BENCHMARK(BM_List500Calibrations)->Unit(benchmark::kMillisecond);

}  // namespace
