// SPDX-License-Identifier: GPL-3.0-or-later
// Catalog speed on a real SQLite file (issue 7): importing one session of
// 100 boards (6 channels each, 5 terms and 20 Allan points per channel, in
// one transaction), and the batch query with outliers for 100 boards.
#include <benchmark/benchmark.h>

#include <QTemporaryDir>

#include "SyntheticAllan.h"
#include "catalog/Catalog.h"

namespace {
using namespace rimu;
using namespace rimu::catalog;

// 100 boards, 20 Allan points per channel.
AllanResult boards(int n) { return rimu::test::syntheticAllan(n, 0.2, 20); }

void BM_Import100Boards(benchmark::State& state) {
  const AllanResult r = boards(100);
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
  const AllanResult r = boards(100);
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

}  // namespace
