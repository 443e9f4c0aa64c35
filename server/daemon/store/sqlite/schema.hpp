// The database schema: the migrations compiled into the binary (migrations/NNNN_*.sql, applied in
// order, the version kept in SQLite's user_version) and prepare_database(), which checks that a
// file is an ALA database this binary can use before it writes a single byte to it.
// An ALA database is marked by SQLite's application_id.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace ala::daemon {

struct Migration {
  int version;       // the schema version after it is applied
  const char* name;  // its file name
  const char* sql;
};

// Defined in the file generated from migrations/ at build time.
std::span<const Migration> embedded_migrations();

inline constexpr std::int32_t kApplicationId = 0x414C4144;  // "ALAD"

// The database was refused: not SQLite, not ALA's, damaged, or of a newer schema. The file was
// not modified.
class SchemaRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PreparedDatabase {
  int version_before = 0;  // 0 for a new database
  int version = 0;
};

// Creates the database if `path` does not exist (or is empty), refuses it with SchemaRefused if
// it is not a usable ALA database, and applies the migrations it lacks, each in its own
// transaction. Throws DatabaseError on I/O failures.
// REQUIRES: `migrations` sorted by version, versions 1, 2, ... without gaps.
PreparedDatabase prepare_database(const std::string& path,
                                  std::span<const Migration> migrations = embedded_migrations());

}  // namespace ala::daemon
