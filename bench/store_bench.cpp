// The store's cost per generation, SQLite against PostgreSQL: one record() of one generation of
// statistics (and its event), the way a worker flushes, with and without the run's checkpoint.
// The checkpoint is a real one: the Table 1 job's run 0 (population 500).
//   record/stats              one generation, no checkpoint
//   record/stats+checkpoint   one generation and the checkpoint
// PostgreSQL is measured when ALA_BENCH_PG holds a database URL (scripts/bench-scaling starts a
// throwaway server and sets it), as alad commits (synchronous_commit off: "postgres") and waiting
// for the disk flush of every commit ("postgres-durable"); the SQLite database is a file in the
// temporary directory (WAL, synchronous=NORMAL, as alad uses it).
// Wall-clock time per call: the cost is I/O and round trips, not CPU.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <unistd.h>
#include <pqxx/pqxx>

#include "ala/run/run.hpp"
#include "daemon/store/postgres/postgres_schema.hpp"
#include "daemon/store/postgres/postgres_store.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"

namespace ala::daemon {
namespace {

GenerationStats stats_of(int generation) {
  GenerationStats s;
  s.generation = generation;
  s.best = 30;
  s.mean = 21.123456789;
  s.min = 3;
  s.median = 20.5;
  s.std = 4.25;
  s.agent_steps = 12345;
  s.elapsed_ms = 3.5;
  return s;
}

const std::vector<std::uint8_t>& real_checkpoint() {
  static const std::vector<std::uint8_t> data = [] {
    auto config = std::make_shared<const JobConfig>();
    return Run(config, 0).checkpoint();
  }();
  return data;
}

// Records one generation per iteration (with the checkpoint when asked) through `record`.
void record_loop(benchmark::State& state, int run, bool checkpoint,
                 const std::function<void(std::span<const RunProgress>)>& record) {
  int generation = 0;
  std::vector<RunProgress> batch(1);
  batch[0].run = run;
  for (auto _ : state) {
    batch[0].stats.assign(1, stats_of(++generation));
    batch[0].stats[0].run = run;
    if (checkpoint) batch[0].checkpoint = real_checkpoint();
    record(batch);
  }
  state.counters["checkpoint_bytes"] = checkpoint ? double(real_checkpoint().size()) : 0;
}

void sqlite_record(benchmark::State& state, bool checkpoint) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ala-store-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bench.db").string();
  std::filesystem::remove(path);
  prepare_database(path);
  {
    SqliteStore store(path);
    store.submit(std::make_shared<const JobConfig>(), std::nullopt);
    const WorkUnit unit = *store.claim();
    record_loop(state, unit.runs.front(), checkpoint,
                [&](std::span<const RunProgress> p) { store.record(unit, p); });
  }
  std::filesystem::remove_all(dir);
}

void postgres_record(benchmark::State& state, const std::string& url, bool checkpoint,
                     bool durable) {
  {
    pqxx::connection c(url);
    pqxx::nontransaction tx(c);
    tx.exec("DROP SCHEMA public CASCADE; CREATE SCHEMA public");
  }
  prepare_postgres(url);
  PostgresStore store(PostgresNode{url, "bench", std::chrono::seconds(60), durable});
  store.submit(std::make_shared<const JobConfig>(), std::nullopt);
  const WorkUnit unit = *store.claim();
  record_loop(state, unit.runs.front(), checkpoint,
              [&](std::span<const RunProgress> p) { store.record(unit, p); });
}

}  // namespace
}  // namespace ala::daemon

int main(int argc, char** argv) {
  using namespace ala::daemon;
  for (bool checkpoint : {false, true}) {
    const std::string suffix = checkpoint ? "stats+checkpoint" : "stats";
    benchmark::RegisterBenchmark(
        ("sqlite/record/" + suffix).c_str(),
        [checkpoint](benchmark::State& s) { sqlite_record(s, checkpoint); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
    if (const char* url = std::getenv("ALA_BENCH_PG"); url && *url)
      for (bool durable : {false, true})
        benchmark::RegisterBenchmark(
            ((durable ? "postgres-durable/record/" : "postgres/record/") + suffix).c_str(),
            [checkpoint, durable, u = std::string(url)](benchmark::State& s) {
              postgres_record(s, u, checkpoint, durable);
            })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
