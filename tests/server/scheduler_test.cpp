// The scheduler against the core itself: a job run by the daemon's workers, stopped and resumed,
// or resumed after a simulated crash, ends with exactly what ala::Job computes uninterrupted.
#include "daemon/jobs/scheduler.hpp"

#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/run/job.hpp"
#include "ala/run/thread_pool.hpp"
#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;
using testing::TempDir;

struct Reference {
  std::vector<GenerationStats> stats;  // (run, generation) order
  std::vector<BestGenome> best;        // per run
};

Reference uninterrupted(const JobConfig& config) {
  struct Collect : JobObserver {
    std::vector<GenerationStats> stats;
    void on_generation(const GenerationStats& s) override { stats.push_back(s); }
  } observer;
  Job job(std::make_shared<const JobConfig>(config));
  ThreadPool pool(2);
  job.run_to_end(pool, observer);
  std::sort(observer.stats.begin(), observer.stats.end(), [](const auto& a, const auto& b) {
    return std::make_pair(a.run, a.generation) < std::make_pair(b.run, b.generation);
  });
  Reference r{observer.stats, {}};
  for (const Run& run : job.runs()) r.best.push_back(run.best());
  return r;
}

class SchedulerTest : public ::testing::Test {
 protected:
  SchedulerTest() : path_(dir_.file("scheduler.db")) {
    prepare_database(path_);
    store_.emplace(path_);
  }
  SqliteStore& shared_store() { return *store_; }

  SchedulerOptions options(int workers = 2) {
    SchedulerOptions o;
    o.workers = workers;
    o.checkpoint_every = 4;
    o.checkpoint_interval = std::chrono::milliseconds(0);
    o.flush_interval = std::chrono::milliseconds(0);  // write every generation
    o.idle_poll = std::chrono::milliseconds(20);
    return o;
  }

  std::optional<JobSummary> wait_until(std::int64_t id,
                                       const std::function<bool(const JobSummary&)>& done) {
    SqliteStore& store = shared_store();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      auto j = store.job(id);
      if (j && done(*j)) return j;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return std::nullopt;
  }

  // Job `id` once both of its runs have written two generations: a job caught mid-run.
  std::optional<JobSummary> both_runs_under_way(std::int64_t id) {
    return wait_until(id, [](const JobSummary& j) {
      return j.runs[0].generation >= 2 && j.runs[1].generation >= 2;
    });
  }

  void expect_reference(std::int64_t id, const Reference& ref) {
    SqliteStore& store = shared_store();
    const auto stats = *store.stats(id, std::nullopt, std::nullopt, 100000);
    ASSERT_EQ(stats.size(), ref.stats.size());
    for (std::size_t i = 0; i < stats.size(); ++i)
      EXPECT_TRUE(stats[i].same_outcome(ref.stats[i]))
          << "run " << stats[i].run << " generation " << stats[i].generation;
    for (std::size_t r = 0; r < ref.best.size(); ++r) {
      const auto best = store.best(id, int(r));
      ASSERT_TRUE(best);
      EXPECT_EQ(best->genes, ref.best[r].genes);
      EXPECT_EQ(best->fitness, ref.best[r].fitness);
      EXPECT_EQ(best->generation, ref.best[r].generation);
    }
    int generation_events = 0;
    for (const JobEvent& e : store.events(id, 0, 1000000))
      generation_events += e.kind == EventKind::generation;
    EXPECT_EQ(std::size_t(generation_events), ref.stats.size());
  }

  TempDir dir_;
  std::string path_;
  std::optional<SqliteStore> store_;
  EventHub hub_;
  Metrics metrics_;
};

JobConfigPtr config(const char* mode, int runs, int generations, int seed = 3) {
  return std::make_shared<const JobConfig>(
      parse_job_config(json{{"runs", runs},
                            {"seed", seed},
                            {"stop_when_solved", mode},
                            {"ga", {{"population", 60}, {"max_generations", generations}}}}));
}

using server_scheduler = SchedulerTest;

TEST_F(server_scheduler, RunsAJobToTheSameEndAsTheCore) {
  const JobConfigPtr c = config("run", 3, 30);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  Scheduler s(shared_store(), hub_, metrics_, options());
  s.start();
  const auto done = wait_until(id, [](const JobSummary& j) { return j.finished_at.has_value(); });
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, Status::completed);
  expect_reference(id, uninterrupted(*c));
}

TEST_F(server_scheduler, LockstepJobMatchesTheCore) {
  const JobConfigPtr c = config("job", 3, 30);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  Scheduler s(shared_store(), hub_, metrics_, options());
  s.start();
  ASSERT_TRUE(wait_until(id, [](const JobSummary& j) { return j.finished_at.has_value(); }));
  expect_reference(id, uninterrupted(*c));
}

TEST_F(server_scheduler, StopCheckpointsAndARestartResumes) {
  for (const char* mode : {"run", "job"}) {
    SCOPED_TRACE(mode);
    const JobConfigPtr c = config(mode, 2, 80);
    const auto id = shared_store().submit(c, std::nullopt).job.id;
    {
      Scheduler s(shared_store(), hub_, metrics_, options());
      s.start();
      ASSERT_TRUE(wait_until(id, [](const JobSummary& j) {
        return (j.runs[0].generation >= 10 && j.runs[1].generation >= 10) || j.finished_at;
      }));
      s.stop();
    }
    SqliteStore& store = shared_store();
    const JobSummary stopped = *store.job(id);
    ASSERT_FALSE(stopped.finished_at.has_value()) << "the job ended before the stop";
    for (const RunSummary& r : stopped.runs) {
      EXPECT_EQ(r.status, Status::queued);
      auto cp = store.checkpoint(WorkUnit{id, nullptr, {r.run}}, r.run);
      ASSERT_TRUE(cp);
      EXPECT_EQ(cp->generation, r.generation);
    }
    Scheduler again(shared_store(), hub_, metrics_, options());
    again.start();
    ASSERT_TRUE(wait_until(id, [](const JobSummary& j) { return j.finished_at.has_value(); }));
    expect_reference(id, uninterrupted(*c));
  }
}

TEST_F(server_scheduler, ResumeAfterACrashForgetsWhatFollowedTheCheckpoint) {
  const JobConfigPtr c = config("run", 2, 60);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  {
    Scheduler s(shared_store(), hub_, metrics_, options());
    s.start();
    ASSERT_TRUE(wait_until(id, [](const JobSummary& j) { return j.runs[1].generation >= 9; }));
    s.stop();
  }
  // What a crash leaves: runs still marked running, and statistics and a best genome written
  // after the last checkpoint (made up here, so that a resume that kept them would show).
  {
    Database db(path_, Database::Mode::read_write_create);
    db.configure_for_use();
    db.exec("UPDATE runs SET status = 'running'");
    db.exec(
        "INSERT INTO stats SELECT job_id, run, generation + 1000, 999, 0, 0, 0, 0, 0, 0, 0, "
        "NULL, NULL FROM stats WHERE run = 0");
    db.exec("UPDATE runs SET best_fitness = 999, generation = generation + 1000");
  }
  SqliteStore& store = shared_store();
  EXPECT_EQ(store.requeue_interrupted(), 2);
  Scheduler again(shared_store(), hub_, metrics_, options());
  again.start();
  ASSERT_TRUE(wait_until(id, [](const JobSummary& j) { return j.finished_at.has_value(); }));
  expect_reference(id, uninterrupted(*c));
}

TEST_F(server_scheduler, CancelStopsRunningRunsWithinAGeneration) {
  const JobConfigPtr c = config("run", 2, 100000);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  Scheduler s(shared_store(), hub_, metrics_, options());
  s.start();
  ASSERT_TRUE(both_runs_under_way(id));
  SqliteStore& store = shared_store();
  ASSERT_EQ(store.cancel(id), CancelResult::cancelled);
  EXPECT_TRUE(s.cancel(id, std::chrono::seconds(10)));
  const JobSummary j = *store.job(id);
  EXPECT_EQ(j.status, Status::cancelled);
  EXPECT_TRUE(j.finished_at.has_value());
  for (const RunSummary& r : j.runs) {
    EXPECT_EQ(r.status, Status::cancelled);
    EXPECT_EQ(store.stats(id, r.run, std::nullopt, 100000)->size(), std::size_t(r.generation));
    EXPECT_TRUE(store.best(id, r.run).has_value());
  }
  EXPECT_EQ(s.runs_active(), 0);
}

// Issue 26: a job cancelled while it ran, then extended, runs again; the scheduler kept the
// cancel and stopped the extension's runs as soon as they were claimed.
TEST_F(server_scheduler, AJobCancelledWhileRunningRunsAgainWhenExtended) {
  const JobConfigPtr c = config("never", 2, 100000);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  Scheduler s(shared_store(), hub_, metrics_, options());
  s.start();
  ASSERT_TRUE(both_runs_under_way(id));
  SqliteStore& store = shared_store();
  ASSERT_EQ(store.cancel(id), CancelResult::cancelled);
  ASSERT_TRUE(s.cancel(id, std::chrono::seconds(10)));
  const int stopped_at =
      std::max(store.job(id)->runs[0].generation, store.job(id)->runs[1].generation);
  json more = job_config_to_json(*c);
  more["ga"]["max_generations"] = 100001;
  ASSERT_EQ(store.extend(id, std::make_shared<const JobConfig>(parse_job_config(more))),
            ExtendResult::extended);
  s.wake();
  // Past where it stopped (a run resumes from its last checkpoint, at most 4 back), and running.
  const auto going = wait_until(id, [&](const JobSummary& j) {
    return j.status == Status::running && j.runs[0].generation > stopped_at + 8;
  });
  ASSERT_TRUE(going) << "the extended job was " << to_string(store.job(id)->status);
  ASSERT_EQ(store.cancel(id), CancelResult::cancelled);
  EXPECT_TRUE(s.cancel(id, std::chrono::seconds(10)));
  EXPECT_EQ(store.job(id)->status, Status::cancelled);
}

TEST_F(server_scheduler, AnUnreadableCheckpointFailsTheJob) {
  const JobConfigPtr c = config("run", 1, 10);
  const auto id = shared_store().submit(c, std::nullopt).job.id;
  {
    Database db(path_, Database::Mode::read_write_create);
    db.configure_for_use();
    db.exec("INSERT INTO checkpoints VALUES (" + std::to_string(id) + ", 0, 4, x'00010203')");
  }
  Scheduler s(shared_store(), hub_, metrics_, options(1));
  s.start();
  const auto done = wait_until(id, [](const JobSummary& j) { return j.finished_at.has_value(); });
  ASSERT_TRUE(done);
  EXPECT_EQ(done->status, Status::failed);
  EXPECT_TRUE(done->error.has_value());
}

}  // namespace
}  // namespace ala::daemon
