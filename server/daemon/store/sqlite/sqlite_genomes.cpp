// Best genomes and checkpoints, written and read. A genome's genes are a blob of doubles.
#include "daemon/store/sqlite/sqlite_session.hpp"
#include "daemon/store/sqlite/sqlite_values.hpp"

namespace ala::daemon {

using sqlite_values::genes_from_blob;
using sqlite_values::genes_to_blob;

void SqliteStore::Session::write_best(std::int64_t job, int run, const BestGenome& best) {
  db_.prepare(
         "UPDATE runs SET best_fitness = ?, best_generation = ?, best_genes = ? "
         "WHERE job_id = ? AND run = ?")
      .bind(1, best.fitness)
      .bind(2, best.generation)
      .bind_blob(3, genes_to_blob(best.genes))
      .bind(4, job)
      .bind(5, run)
      .run();
}

void SqliteStore::Session::write_checkpoint(std::int64_t job, int run,
                                            std::span<const std::uint8_t> data) {
  // At the run's stored generation: the statistics written with it come first.
  db_.prepare(
         "INSERT OR REPLACE INTO checkpoints (job_id, run, generation, data) "
         "SELECT job_id, run, generation, ? FROM runs WHERE job_id = ? AND run = ?")
      .bind_blob(1, data)
      .bind(2, job)
      .bind(3, run)
      .run();
}

std::optional<StoredGenome> SqliteStore::Session::best(std::int64_t job, std::optional<int> run) {
  Statement s = db_.prepare(
      "SELECT r.run, r.best_fitness, r.best_generation, r.best_genes, j.config "
      "FROM runs r JOIN jobs j ON j.id = r.job_id "
      "WHERE r.job_id = ?1 AND r.best_genes IS NOT NULL AND (?2 IS NULL OR r.run = ?2) "
      "ORDER BY r.best_fitness DESC, r.run ASC LIMIT 1");
  s.bind(1, job).bind(2, run);
  if (!s.step()) return std::nullopt;
  StoredGenome g;
  g.run = int(s.int64(0));
  g.fitness = int(s.int64(1));
  g.generation = int(s.int64(2));
  g.genes = genes_from_blob(s.blob(3));
  g.config = configs_.get(job, s.text(4));
  return g;
}

std::optional<Checkpoint> SqliteStore::Session::checkpoint(std::int64_t job, int run) {
  Statement s =
      db_.prepare("SELECT generation, data FROM checkpoints WHERE job_id = ? AND run = ?");
  s.bind(1, job).bind(2, run);
  if (!s.step()) return std::nullopt;
  return Checkpoint{int(s.int64(0)), s.blob(1)};
}

}  // namespace ala::daemon
