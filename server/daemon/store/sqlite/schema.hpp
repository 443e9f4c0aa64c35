// The database schema: the migrations compiled into the binary (migrations/NNNN_*.sql, applied in
// order, the version kept in SQLite's user_version) and prepare_database(), which checks that a
// file is an ALA database this binary can use before it writes a single byte to it.
// An ALA database is marked by SQLite's application_id.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "daemon/store/migration.hpp"

namespace ala::daemon {

// Defined in the file generated from migrations/ at build time.
std::span<const Migration> embedded_migrations();

inline constexpr std::int32_t kApplicationId = 0x414C4144;  // "ALAD"

// Creates the database if `path` does not exist (or is empty), refuses it with SchemaRefused if
// it is not a usable ALA database, and applies the migrations it lacks, each in its own
// transaction. Throws DatabaseError on I/O failures.
// REQUIRES: `migrations` sorted by version, versions 1, 2, ... without gaps.
PreparedDatabase prepare_database(const std::string& path,
                                  std::span<const Migration> migrations = embedded_migrations());

}  // namespace ala::daemon
