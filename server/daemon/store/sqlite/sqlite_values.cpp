#include "daemon/store/sqlite/sqlite_values.hpp"

#include <cstring>
#include <string>

namespace ala::daemon::sqlite_values {

Status status_column(const Statement& s, int col) {
  auto status = status_from_string(s.text(col));
  if (!status) throw DatabaseError(0, "unknown status in the database: " + s.text(col));
  return *status;
}

std::vector<std::uint8_t> genes_to_blob(const std::vector<double>& genes) {
  std::vector<std::uint8_t> bytes(genes.size() * sizeof(double));
  if (!genes.empty()) std::memcpy(bytes.data(), genes.data(), bytes.size());
  return bytes;
}

std::vector<double> genes_from_blob(const std::vector<std::uint8_t>& bytes) {
  std::vector<double> genes(bytes.size() / sizeof(double));
  if (!genes.empty()) std::memcpy(genes.data(), bytes.data(), genes.size() * sizeof(double));
  return genes;
}

GenerationStats stats_columns(const Statement& s, int first) {
  GenerationStats g;
  g.run = int(s.int64(first));
  g.generation = int(s.int64(first + 1));
  g.best = s.real(first + 2);
  g.mean = s.real(first + 3);
  g.min = s.real(first + 4);
  g.median = s.real(first + 5);
  g.std = s.real(first + 6);
  g.solved = int(s.int64(first + 7));
  g.agent_steps = std::uint64_t(s.int64(first + 8));
  g.elapsed_ms = s.real(first + 9);
  g.test_mean = s.opt_real(first + 10);
  g.test_survived = s.opt_real(first + 11);
  return g;
}

}  // namespace ala::daemon::sqlite_values
