// A unit's writes: a flush of its runs' progress (record), a run's rewind to its checkpoint, and
// its failure. Each is one transaction that starts with the unit's fence (postgres_queue.cpp),
// so a unit whose lease was taken over writes nothing.
#include <algorithm>

#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

void PostgresStore::Session::rewind(const WorkUnit& unit, int run, int generation,
                                    const BestGenome& best) {
  const std::int64_t job = unit.job_id;
  pqxx::work tx(conn_);
  fence(tx, unit, {run});
  lock_job_events(tx, job);
  delete_stats_after(tx, job, run, generation);
  const bool known = best.fitness != kUnknownFitness && !best.genes.empty();
  const std::string set_last_mean =
      "last_mean = (SELECT mean FROM stats WHERE job_id = $1 AND run = $2 AND generation = $3)";
  if (known)
    tx.exec_params(
        "UPDATE runs SET generation = $3, solved = false, best_fitness = $4, "
        "best_generation = $5, best_genes = $6, " +
            set_last_mean + " WHERE job_id = $1 AND run = $2",
        job, run, generation, best.fitness, best.generation, genes_bytes(best.genes));
  else
    tx.exec_params(
        "UPDATE runs SET generation = $3, solved = false, best_fitness = NULL, "
        "best_generation = NULL, best_genes = NULL, " +
            set_last_mean + " WHERE job_id = $1 AND run = $2",
        job, run, generation);
  tx.commit();
}

bool PostgresStore::Session::record(const WorkUnit& unit, std::span<const RunProgress> progress) {
  const std::int64_t job = unit.job_id;
  std::vector<int> runs;
  for (const RunProgress& p : progress) runs.push_back(p.run);
  std::sort(runs.begin(), runs.end());
  pqxx::work tx(conn_);
  fence(tx, unit, runs);
  lock_job_events(tx, job);
  bool released_terminal = false;
  for (const RunProgress& p : progress) {
    if (!p.stats.empty()) insert_stats(tx, job, p.run, p.stats);
    const std::optional<int> last =
        p.stats.empty() ? std::nullopt : std::optional<int>(p.stats.back().generation);
    const std::optional<double> last_mean =
        p.stats.empty() ? std::nullopt : std::optional<double>(p.stats.back().mean);
    if (p.best)
      tx.exec_params(
          "UPDATE runs SET generation = coalesce($3, generation), "
          "last_mean = coalesce($4, last_mean), solved = $5, best_fitness = $6, "
          "best_generation = $7, best_genes = $8 WHERE job_id = $1 AND run = $2",
          job, p.run, Nullable(last).get(), Nullable(last_mean).get(), p.solved, p.best->fitness,
          p.best->generation, genes_bytes(p.best->genes));
    else
      tx.exec_params(
          "UPDATE runs SET generation = coalesce($3, generation), "
          "last_mean = coalesce($4, last_mean), solved = $5 "
          "WHERE job_id = $1 AND run = $2",
          job, p.run, Nullable(last).get(), Nullable(last_mean).get(), p.solved);
    if (p.release_as) {
      const Status release = lifecycle::released_as(
          *p.release_as,
          status_field(tx.exec_params1("SELECT status FROM jobs WHERE id = $1", job)[0]));
      set_run_status(tx, job, p.run, release);
      const int generation =
          tx.exec_params1("SELECT generation FROM runs WHERE job_id = $1 AND run = $2", job,
                          p.run)[0]
              .as<int>();
      add_event(tx, job, lifecycle::released(job, p.run, release, generation));
      released_terminal = released_terminal || is_terminal(release);
    }
    // After the release: a run completing at its limit leaves the continuation it is extended
    // from (lifecycle::keeps_checkpoint).
    if (p.checkpoint) write_checkpoint(tx, job, p.run, *p.checkpoint);
  }
  const bool finished = released_terminal && finish_job_if_done(tx, job);
  tx.commit();
  return finished;
}

void PostgresStore::Session::fail(const WorkUnit& unit, const std::string& message) {
  const std::int64_t job = unit.job_id;
  std::vector<int> sorted(unit.runs.begin(), unit.runs.end());
  std::sort(sorted.begin(), sorted.end());
  pqxx::work tx(conn_);
  fence(tx, unit, sorted);
  lock_job_events(tx, job);
  for (int run : sorted) {
    set_run_status(tx, job, run, Status::failed);
    add_event(tx, job, run_failed_event(job, run, message));
  }
  tx.exec_params("UPDATE jobs SET error = coalesce(error, $2) WHERE id = $1", job, message);
  finish_job_if_done(tx, job);
  tx.commit();
}

}  // namespace ala::daemon
