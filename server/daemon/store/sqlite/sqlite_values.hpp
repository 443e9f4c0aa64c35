// Values as the SQLite store keeps them (store/sqlite/ only): timestamps written by SQLite, a
// status column, a genome's genes as a blob of doubles, a stats row's twelve columns.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/run/generation_stats.hpp"
#include "daemon/model/status.hpp"
#include "daemon/store/sqlite/database.hpp"

// Timestamps are written by SQLite: UTC, ISO-8601, milliseconds.
#define ALA_NOW "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')"
// The columns of a stats row, in stats_columns() order; _S with the table alias "s." (the first
// column's alias comes from the query).
#define ALA_STATS_COLUMNS                                                                       \
  "run, generation, best, mean, min, median, std, solved, agent_steps, elapsed_ms, test_mean, " \
  "test_survived"
#define ALA_STATS_COLUMNS_S                                                              \
  "run, s.generation, s.best, s.mean, s.min, s.median, s.std, s.solved, s.agent_steps, " \
  "s.elapsed_ms, s.test_mean, s.test_survived"

namespace ala::daemon::sqlite_values {

// Throws DatabaseError for a status this binary does not know.
Status status_column(const Statement& s, int col);

std::vector<std::uint8_t> genes_to_blob(const std::vector<double>& genes);
std::vector<double> genes_from_blob(const std::vector<std::uint8_t>& bytes);

// A stats row, its twelve columns (ALA_STATS_COLUMNS) from `first` on.
GenerationStats stats_columns(const Statement& s, int first);

}  // namespace ala::daemon::sqlite_values
