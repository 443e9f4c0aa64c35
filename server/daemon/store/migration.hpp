// What both stores' schemas share: a migration compiled into the binary (migrations/ for SQLite,
// migrations/postgres/ for PostgreSQL; embed_migrations.cmake), the refusal of a database this
// binary must not touch, and what preparing one did.
#pragma once

#include <stdexcept>

namespace ala::daemon {

struct Migration {
  int version;       // the schema version after it is applied
  const char* name;  // its file name
  const char* sql;
};

// The database was refused: not an ALA database, damaged, or of a newer schema. It was not
// modified.
class SchemaRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PreparedDatabase {
  int version_before = 0;  // 0 for a new database
  int version = 0;
};

}  // namespace ala::daemon
