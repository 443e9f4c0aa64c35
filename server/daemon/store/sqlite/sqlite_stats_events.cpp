// Statistics and the event log, written and read. A generation's statistics are stored once, as
// a stats row; its event in the log is a row pointing at them, its payload rebuilt on reading.
#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"

namespace ala::daemon {

using sqlite_values::stats_columns;

void SqliteStore::Session::insert_stats(std::int64_t job, int run,
                                        std::span<const GenerationStats> stats) {
  Statement insert = db_.prepare(
      "INSERT INTO stats (job_id, run, generation, best, mean, min, median, std, solved, "
      "agent_steps, elapsed_ms, test_mean, test_survived) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  for (const GenerationStats& g : stats) {
    insert.bind(1, job).bind(2, run).bind(3, g.generation).bind(4, g.best).bind(5, g.mean);
    insert.bind(6, g.min).bind(7, g.median).bind(8, g.std).bind(9, g.solved);
    insert.bind(10, std::int64_t(g.agent_steps)).bind(11, g.elapsed_ms);
    if (g.test_mean)
      insert.bind(12, *g.test_mean).bind(13, *g.test_survived);
    else
      insert.bind_null(12).bind_null(13);
    insert.run();
    add_event(job, generation_event(g));
  }
}

void SqliteStore::Session::delete_stats_after(std::int64_t job, int run, int generation) {
  db_.prepare("DELETE FROM stats WHERE job_id = ? AND run = ? AND generation > ?")
      .bind(1, job)
      .bind(2, run)
      .bind(3, generation)
      .run();
  db_.prepare(
         "DELETE FROM events WHERE job_id = ? AND run = ? AND generation > ? "
         "AND kind = 'generation'")
      .bind(1, job)
      .bind(2, run)
      .bind(3, generation)
      .run();
}

std::optional<std::vector<GenerationStats>> SqliteStore::Session::stats(std::int64_t job,
                                                                        std::optional<int> run,
                                                                        std::optional<int> after,
                                                                        int limit) {
  if (!job_exists(job)) return std::nullopt;
  Statement s =
      db_.prepare("SELECT " ALA_STATS_COLUMNS
                  " FROM stats WHERE job_id = ?1 AND (?2 IS NULL OR run = ?2) "
                  "AND (?3 IS NULL OR generation > ?3) ORDER BY run, generation LIMIT ?4");
  s.bind(1, job).bind(2, run).bind(3, after).bind(4, limit);
  std::vector<GenerationStats> result;
  while (s.step()) result.push_back(stats_columns(s, 0));
  return result;
}

std::vector<JobEvent> SqliteStore::Session::events(std::int64_t job, std::int64_t after_id,
                                                   int limit) {
  // A generation event's payload is its stats row (stored once); other events keep theirs.
  Statement s =
      db_.prepare("SELECT e.id, e.kind, e.run, e.generation, e.data, s." ALA_STATS_COLUMNS_S
                  " "
                  "FROM events e LEFT JOIN stats s ON e.data IS NULL AND s.job_id = e.job_id "
                  "AND s.run = e.run AND s.generation = e.generation "
                  "WHERE e.job_id = ? AND e.id > ? ORDER BY e.id LIMIT ?");
  s.bind(1, job).bind(2, after_id).bind(3, limit);
  std::vector<JobEvent> result;
  while (s.step()) {
    const auto kind = event_kind_from_string(s.text(1));
    if (!kind) throw DatabaseError(0, "unknown event kind in the database: " + s.text(1));
    JobEvent e;
    if (const auto data = s.opt_text(4)) {
      e.kind = *kind;
      e.data = *data;
    } else {
      if (s.is_null(5))
        throw DatabaseError(
            0, "event " + std::to_string(s.int64(0)) + " has neither a payload nor statistics");
      e = generation_event(stats_columns(s, 5));
    }
    e.id = s.int64(0);
    if (auto run = s.opt_int64(2)) e.run = int(*run);
    if (auto generation = s.opt_int64(3)) e.generation = int(*generation);
    result.push_back(std::move(e));
  }
  return result;
}

}  // namespace ala::daemon
