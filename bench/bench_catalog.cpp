// SPDX-License-Identifier: GPL-3.0-or-later
// Catalog speed on a real SQLite file (issue 7): importing one session of
// 100 boards (6 channels each, 5 terms and 20 Allan points per channel, in
// one transaction), and the batch query with outliers for 100 boards; the
// station catalog view's queries on a big catalog (history, compare,
// calibrations). Issue 22: import throughput and a lab's catalog of 1 000
// batches x 6 boards x 6 channels (36 per batch) on SQLite and, when
// RIMU_BENCH_PG names a PostgreSQL catalog URL of a server the bench may
// empty (the test cluster: tests/support/pg-cluster start DIR prints one),
// on PostgreSQL: the batch list, a board's history, the outlier query.
#include <benchmark/benchmark.h>

#include <QTemporaryDir>
#include <chrono>
#include <map>
#include <memory>
#include <optional>

#include "PgTestDb.h"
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

// --- Issue 22: both dialects -------------------------------------------------
// Argument 0: SQLite (a file in a temporary directory), 1: PostgreSQL
// (RIMU_BENCH_PG, emptied first; skipped without it).
struct Place {
  QTemporaryDir dir;
  QString where;
  std::string skip;  // why this dialect is not measured
};
std::unique_ptr<Place> freshPlace(int dialect, const char* name) {
  auto p = std::make_unique<Place>();
  if (dialect == 0) {
    p->where = p->dir.filePath(QString::fromLatin1(name) + QStringLiteral(".sqlite"));
    return p;
  }
  p->where = qEnvironmentVariable("RIMU_BENCH_PG");
  if (p->where.isEmpty())
    p->skip = "PostgreSQL: set RIMU_BENCH_PG to a catalog URL the bench may empty";
  else if (!rimu::test::pgResetSchema(p->where))
    p->skip = "PostgreSQL: cannot reset " + p->where.toStdString();
  return p;
}
const char* dialectName(int d) { return d == 0 ? "sqlite" : "postgresql"; }

// Import throughput: one 6-board session (36 channels: 5 terms and 20 Allan
// points each, 180 parameter rows) per iteration, into a growing catalog.
void BM_ImportSession6Boards(benchmark::State& state) {
  const int d = int(state.range(0));
  auto place = freshPlace(d, "import6");
  if (!place->skip.empty()) return state.SkipWithError(place->skip.c_str());
  auto c = Catalog::open(place->where);
  if (!c) return state.SkipWithError(c.error().message.c_str());
  const record::AllanResult r = boards(6);
  int64_t sessions = 0, rows = 0;
  for (auto _ : state) {
    ImportOptions o;
    o.batch = "B" + std::to_string(sessions % 50);
    o.serial = {};
    o.source_sha256 = std::to_string(sessions);
    auto s = c->importAllan(r, o);
    if (!s) return state.SkipWithError(s.error().message.c_str());
    ++sessions;
    rows += int64_t(r.channels.size()) * allan::kTerms;
  }
  state.SetLabel(dialectName(d));
  state.counters["sessions/s"] = benchmark::Counter(double(sessions), benchmark::Counter::kIsRate);
  state.counters["param_rows/s"] = benchmark::Counter(double(rows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ImportSession6Boards)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(2)->UseRealTime();

// A lab's catalog: 1 000 batches, one session of 6 boards each (36
// channels), built once per dialect.
constexpr int kLabBatches = 1000;
struct Lab {
  std::unique_ptr<Place> place;
  std::optional<Catalog> cat;
  double build_s = 0;
};
Lab& lab(int d) {
  static std::map<int, Lab> labs;
  Lab& l = labs[d];
  if (l.place) return l;
  l.place = freshPlace(d, "lab");
  if (!l.place->skip.empty()) return l;
  auto c = Catalog::open(l.place->where);
  if (!c) {
    l.place->skip = c.error().message;
    return l;
  }
  l.cat.emplace(std::move(*c));
  const auto t0 = std::chrono::steady_clock::now();
  for (int b = 0; b < kLabBatches; ++b) {
    ImportOptions o;
    o.batch = "LAB-" + std::to_string(10000 + b);
    o.file = o.batch + ".json";
    // Board 3 of every batch 3x noisier: the outlier query finds one.
    if (auto s = l.cat->importAllan(rimu::test::syntheticAllan(6, 0.2 + 1e-4 * b, 20, 2, 3.0), o);
        !s) {
      l.place->skip = s.error().message;
      return l;
    }
  }
  l.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return l;
}

void BM_LabBatchList(benchmark::State& state) {
  const int d = int(state.range(0));
  Lab& l = lab(d);
  if (!l.place->skip.empty()) return state.SkipWithError(l.place->skip.c_str());
  for (auto _ : state) {
    auto v = l.cat->batches();
    if (!v || v->size() != size_t(kLabBatches)) return state.SkipWithError("batch list");
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(dialectName(d));
  state.counters["build_s"] = l.build_s;
}
BENCHMARK(BM_LabBatchList)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LabBoardHistory(benchmark::State& state) {
  const int d = int(state.range(0));
  Lab& l = lab(d);
  if (!l.place->skip.empty()) return state.SkipWithError(l.place->skip.c_str());
  for (auto _ : state) {
    auto h = l.cat->boardHistory("LAB-10500-b3");
    if (!h || h->sessions.size() != 1) return state.SkipWithError("history");
    benchmark::DoNotOptimize(h);
  }
  state.SetLabel(dialectName(d));
}
BENCHMARK(BM_LabBoardHistory)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LabOutlierQuery(benchmark::State& state) {
  const int d = int(state.range(0));
  Lab& l = lab(d);
  if (!l.place->skip.empty()) return state.SkipWithError(l.place->skip.c_str());
  for (auto _ : state) {
    auto v = l.cat->batch("LAB-10500");
    if (!v || v->outliers() == 0) return state.SkipWithError("outliers");
    benchmark::DoNotOptimize(v);
  }
  state.SetLabel(dialectName(d));
}
BENCHMARK(BM_LabOutlierQuery)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
