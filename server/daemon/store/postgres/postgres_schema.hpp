// The PostgreSQL schema: migrations/postgres/NNNN_*.sql compiled into the binary, and
// prepare_postgres(), which checks that a database is an ALA database this binary can use and
// applies the migrations it lacks. The version is the one row of the table ala_schema.
// Nodes that start together on one database migrate once: the whole preparation runs in one
// transaction holding an advisory lock. Thread-safe (each call opens its own connection).
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "daemon/store/migration.hpp"

namespace ala::daemon {

// Defined in the file generated from migrations/postgres/ at build time.
std::span<const Migration> embedded_postgres_migrations();

// True for a libpq connection URI (postgresql://... or postgres://...): `--db` names a
// PostgreSQL database rather than an SQLite file.
bool is_postgres_url(std::string_view db);

// The URL without its password, for logs and messages.
std::string redacted_url(const std::string& url);

// Refuses with SchemaRefused a database that holds tables but is not ALA's, or has a newer
// schema; applies the missing migrations otherwise. Throws pqxx exceptions when the server
// cannot be reached.
// REQUIRES: `migrations` sorted by version, versions 1, 2, ... without gaps.
PreparedDatabase prepare_postgres(
    const std::string& url, std::span<const Migration> migrations = embedded_postgres_migrations());

}  // namespace ala::daemon
