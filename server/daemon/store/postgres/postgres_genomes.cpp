// Best genomes (read from the runs' rows; written there by a unit's flush and rewind) and each
// run's latest checkpoint, written and read.
#include "daemon/store/postgres/postgres_session.hpp"
#include "daemon/store/postgres/postgres_values.hpp"

namespace ala::daemon {

using namespace pg;

std::optional<StoredGenome> PostgresStore::Session::best(std::int64_t job, std::optional<int> run) {
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT r.run, r.best_fitness, r.best_generation, r.best_genes, j.config "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.job_id = $1 AND r.best_genes IS NOT NULL AND ($2::int IS NULL OR r.run = $2) "
      "ORDER BY r.best_fitness DESC, r.run ASC LIMIT 1",
      job, Nullable(run).get());
  if (r.empty()) return std::nullopt;
  StoredGenome g;
  g.run = r[0][0].as<int>();
  g.fitness = r[0][1].as<int>();
  g.generation = r[0][2].as<int>();
  g.genes = genes_from(r[0][3]);
  g.config = configs_.get(job, r[0][4].as<std::string>());
  return g;
}

std::optional<Checkpoint> PostgresStore::Session::checkpoint(std::int64_t job, int run) {
  pqxx::nontransaction tx(conn_);
  const pqxx::result r = tx.exec_params(
      "SELECT generation, data FROM checkpoints WHERE job_id = $1 AND run = $2", job, run);
  if (r.empty()) return std::nullopt;
  return Checkpoint{r[0][0].as<int>(), bytes_from(r[0][1])};
}

void PostgresStore::Session::write_checkpoint(pqxx::transaction_base& tx, std::int64_t job, int run,
                                              std::span<const std::uint8_t> data) {
  // Only the latest is kept; its generation is the run's, as just written.
  tx.exec_params(
      "INSERT INTO checkpoints (job_id, run, generation, data) "
      "SELECT job_id, run, generation, $3 FROM runs WHERE job_id = $1 AND run = $2 "
      "ON CONFLICT (job_id, run) DO UPDATE SET generation = excluded.generation, "
      "data = excluded.data",
      job, run, bytes(data));
}

}  // namespace ala::daemon
