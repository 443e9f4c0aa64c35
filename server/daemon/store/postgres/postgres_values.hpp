// How the PostgreSQL store's values travel to and from the server (store/postgres/ only):
// numbers as text written with std::to_chars and read with std::from_chars (never libpqxx's
// stream conversions, so that every double comes back bit for bit), SQL NULL for empty
// optionals, genes and checkpoints as bytea, integer arrays as array literals, timestamps in the
// SQLite store's format (UTC, ISO-8601, milliseconds) written with the database's clock.
// Plain functions; thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pqxx/pqxx>

#include "ala/run/generation_stats.hpp"
#include "daemon/model/status.hpp"

// The database's clock, to the millisecond, and a timestamp column read as the SQLite store
// writes it.
#define ALA_PG_NOW "date_trunc('milliseconds', now())"
#define ALA_PG_TIME(column) \
  "to_char(" column " AT TIME ZONE 'UTC', 'YYYY-MM-DD\"T\"HH24:MI:SS.MS\"Z\"')"

namespace ala::daemon::pg {

std::string text(double v);
std::string text(std::int64_t v);
std::string text(int v);

// A parameter that may be SQL NULL (libpqxx 6 passes a null `const char*` as NULL).
class Nullable {
 public:
  template <class T>
  Nullable(const std::optional<T>& v) {  // NOLINT: implicit on purpose
    if (v) value_ = text(*v);
  }
  Nullable(const std::optional<std::string>& v) : value_(v) {}  // NOLINT
  const char* get() const { return value_ ? value_->c_str() : nullptr; }

 private:
  std::optional<std::string> value_;
};

double real(const pqxx::field& f);
std::optional<double> opt_real(const pqxx::field& f);
std::optional<std::string> opt_text(const pqxx::field& f);
std::optional<std::int64_t> opt_int64(const pqxx::field& f);
Status status_field(const pqxx::field& f);

pqxx::binarystring bytes(std::span<const std::uint8_t> data);
std::vector<std::uint8_t> bytes_from(const pqxx::field& f);
// Genes as little-endian binary64, SPEC section 4 order.
pqxx::binarystring genes_bytes(const std::vector<double>& genes);
std::vector<double> genes_from(const pqxx::field& f);

// A PostgreSQL array literal of integers: {1,2,3}.
std::string int_array(std::span<const int> values);
std::string int_array(std::span<const std::int64_t> values);

// The stats table's columns after (job_id), in the order stats_from() reads them.
#define ALA_PG_STATS_COLUMNS                                                                    \
  "run, generation, best, mean, min, median, std, solved, agent_steps, elapsed_ms, test_mean, " \
  "test_survived"
inline constexpr int kStatsColumns = 12;
// A stats row from column `first` on, in ALA_PG_STATS_COLUMNS order.
GenerationStats stats_from(const pqxx::row& row, int first);

// What a read that needs one moment of several tables runs in.
using ReadTx =
    pqxx::transaction<pqxx::isolation_level::repeatable_read, pqxx::readwrite_policy::read_only>;

}  // namespace ala::daemon::pg
