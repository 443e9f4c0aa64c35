// Every generation's statistics and the event log: written by a unit's flush (one statement for
// a batch of generations and their events), forgotten by a rewind, read by the API and the SSE
// stream. A generation's event carries no payload of its own: it is its stats row, joined in.
#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

namespace {

constexpr int kStatsArrays = 11;  // the columns insert_stats sends, generation to test_survived

// A float8[] element that may be NULL.
std::string element(const std::optional<double>& v) { return v ? text(*v) : "NULL"; }

}  // namespace

void PostgresStore::Session::insert_stats(pqxx::transaction_base& tx, std::int64_t job, int run,
                                          std::span<const GenerationStats> stats) {
  // Round trips are the cost of a write: one statement stores every generation of the batch
  // and its event (in generation order, so that event ids follow generations).
  std::string columns[kStatsArrays];
  for (std::string& c : columns) c.push_back('{');
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const GenerationStats& g = stats[i];
    const std::string values[kStatsArrays] = {text(g.generation),
                                              text(g.best),
                                              text(g.mean),
                                              text(g.min),
                                              text(g.median),
                                              text(g.std),
                                              text(g.solved),
                                              text(std::int64_t(g.agent_steps)),
                                              text(g.elapsed_ms),
                                              element(g.test_mean),
                                              element(g.test_survived)};
    for (int c = 0; c < kStatsArrays; ++c) {
      if (i) columns[c] += ',';
      columns[c] += values[c];
    }
  }
  for (std::string& c : columns) c += "}";
  tx.exec_params(
      "WITH s AS (INSERT INTO stats (job_id, run, generation, best, mean, min, median, std, "
      "solved, agent_steps, elapsed_ms, test_mean, test_survived) "
      "SELECT $1, $2, * FROM unnest($3::int[], $4::float8[], $5::float8[], $6::float8[], "
      "$7::float8[], $8::float8[], $9::int[], $10::bigint[], $11::float8[], $12::float8[], "
      "$13::float8[]) "
      "RETURNING generation) "
      "INSERT INTO events (job_id, kind, run, generation) "
      "SELECT $1, 'generation', $2, generation FROM s ORDER BY generation",
      job, run, columns[0], columns[1], columns[2], columns[3], columns[4], columns[5], columns[6],
      columns[7], columns[8], columns[9], columns[10]);
}

void PostgresStore::Session::delete_stats_after(pqxx::transaction_base& tx, std::int64_t job,
                                                int run, int generation) {
  tx.exec_params("DELETE FROM stats WHERE job_id = $1 AND run = $2 AND generation > $3", job, run,
                 generation);
  tx.exec_params(
      "DELETE FROM events WHERE job_id = $1 AND run = $2 AND generation > $3 "
      "AND kind = 'generation'",
      job, run, generation);
}

std::optional<std::vector<GenerationStats>> PostgresStore::Session::stats(std::int64_t job,
                                                                          std::optional<int> run,
                                                                          std::optional<int> after,
                                                                          int limit) {
  ReadTx tx(conn_);
  if (tx.exec_params("SELECT 1 FROM jobs WHERE id = $1", job).empty()) return std::nullopt;
  const pqxx::result r =
      tx.exec_params("SELECT " ALA_PG_STATS_COLUMNS
                     " "
                     "FROM stats WHERE job_id = $1 AND ($2::int IS NULL OR run = $2) "
                     "AND ($3::int IS NULL OR generation > $3) ORDER BY run, generation LIMIT $4",
                     job, Nullable(run).get(), Nullable(after).get(), limit);
  std::vector<GenerationStats> result;
  result.reserve(r.size());
  for (const pqxx::row& row : r) result.push_back(stats_from(row, 0));
  return result;
}

std::vector<JobEvent> PostgresStore::Session::events(std::int64_t job, std::int64_t after_id,
                                                     int limit) {
  // A generation event's payload is its stats row (stored once); other events keep theirs.
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT e.id, e.kind, e.data, e.run, e.generation, s.run, s.generation, s.best, s.mean, "
      "s.min, s.median, s.std, s.solved, s.agent_steps, s.elapsed_ms, s.test_mean, "
      "s.test_survived "
      "FROM events e LEFT JOIN stats s ON e.data IS NULL AND s.job_id = e.job_id "
      "AND s.run = e.run AND s.generation = e.generation "
      "WHERE e.job_id = $1 AND e.id > $2 ORDER BY e.id LIMIT $3",
      job, after_id, limit);
  constexpr int kFirstStats = 5;
  std::vector<JobEvent> result;
  result.reserve(r.size());
  for (const pqxx::row& row : r) {
    const auto kind = event_kind_from_string(row[1].c_str());
    if (!kind)
      throw std::runtime_error(std::string("unknown event kind in the database: ") +
                               row[1].c_str());
    JobEvent e;
    if (!row[2].is_null()) {
      e.kind = *kind;
      e.data = row[2].as<std::string>();
      if (auto run = opt_int64(row[3])) e.run = int(*run);
      if (auto generation = opt_int64(row[4])) e.generation = int(*generation);
    } else {
      if (row[kFirstStats].is_null())
        throw std::runtime_error("event " + row[0].as<std::string>() +
                                 " has neither a payload nor statistics");
      e = generation_event(stats_from(row, kFirstStats));
    }
    e.id = row[0].as<std::int64_t>();
    result.push_back(std::move(e));
  }
  return result;
}

}  // namespace ala::daemon
