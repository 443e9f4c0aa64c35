// A unit's writes: a flush of its runs' progress (record), a run's rewind to its checkpoint, and
// its failure. Each is one transaction.
#include "daemon/store/job_lifecycle.hpp"
#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"

namespace ala::daemon {

void SqliteStore::Session::rewind(std::int64_t job, int run, int generation,
                                  const BestGenome& best) {
  Transaction tx(db_);
  delete_stats_after(job, run, generation);
  db_.prepare(
         "UPDATE runs SET generation = ?1, solved = 0, best_fitness = NULL, "
         "best_generation = NULL, best_genes = NULL, last_mean = (SELECT mean FROM stats "
         "WHERE job_id = ?2 AND run = ?3 AND generation = ?1) WHERE job_id = ?2 AND run = ?3")
      .bind(1, generation)
      .bind(2, job)
      .bind(3, run)
      .run();
  if (best.fitness != kUnknownFitness && !best.genes.empty()) write_best(job, run, best);
  tx.commit();
}

bool SqliteStore::Session::record(std::int64_t job, std::span<const RunProgress> progress) {
  Transaction tx(db_);
  bool released_terminal = false;
  for (const RunProgress& p : progress) {
    if (!p.stats.empty()) {
      insert_stats(job, p.run, p.stats);
      db_.prepare("UPDATE runs SET generation = ?, last_mean = ? WHERE job_id = ? AND run = ?")
          .bind(1, p.stats.back().generation)
          .bind(2, p.stats.back().mean)
          .bind(3, job)
          .bind(4, p.run)
          .run();
    }
    if (p.best) write_best(job, p.run, *p.best);
    db_.prepare("UPDATE runs SET solved = ? WHERE job_id = ? AND run = ?")
        .bind(1, int(p.solved))
        .bind(2, job)
        .bind(3, p.run)
        .run();
    if (p.release_as) {
      const Status release = lifecycle::released_as(*p.release_as, *job_status(job));
      set_run_status(job, p.run, release);
      add_event(job, lifecycle::released(job, p.run, release, run_generation(job, p.run)));
      released_terminal = released_terminal || is_terminal(release);
    }
    // After the release: a run completing at its limit leaves the continuation it is extended
    // from (lifecycle::keeps_checkpoint).
    if (p.checkpoint) write_checkpoint(job, p.run, *p.checkpoint);
  }
  const bool finished = released_terminal && finish_job_if_done(job);
  tx.commit();
  return finished;
}

void SqliteStore::Session::fail(std::int64_t job, std::span<const int> runs,
                                const std::string& message) {
  Transaction tx(db_);
  for (int run : runs) {
    set_run_status(job, run, Status::failed);
    add_event(job, run_failed_event(job, run, message));
  }
  db_.prepare("UPDATE jobs SET error = coalesce(error, ?) WHERE id = ?")
      .bind(1, message)
      .bind(2, job)
      .run();
  finish_job_if_done(job);
  tx.commit();
}

}  // namespace ala::daemon
