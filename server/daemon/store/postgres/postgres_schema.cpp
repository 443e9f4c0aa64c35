#include "daemon/store/postgres/postgres_schema.hpp"

#include <pqxx/pqxx>

namespace ala::daemon {
namespace {

// pg_advisory_xact_lock's two-key form, a key space apart from the one-key job locks.
constexpr const char* kMigrationLock = "SELECT pg_advisory_xact_lock(1095516484, 0)";  // "ALAD"

}  // namespace

bool is_postgres_url(std::string_view db) {
  return db.starts_with("postgresql://") || db.starts_with("postgres://");
}

std::string redacted_url(const std::string& url) {
  // scheme://user:password@host... -> scheme://user:***@host...
  const auto scheme = url.find("://");
  if (scheme == std::string::npos) return url;
  const auto at = url.find('@', scheme + 3);
  const auto colon = url.find(':', scheme + 3);
  if (at == std::string::npos || colon == std::string::npos || colon > at) return url;
  return url.substr(0, colon + 1) + "***" + url.substr(at);
}

PreparedDatabase prepare_postgres(const std::string& url, std::span<const Migration> migrations) {
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  const std::string where = redacted_url(url);
  pqxx::connection c(url);
  pqxx::work tx(c);
  tx.exec(kMigrationLock);
  PreparedDatabase result;
  const bool ours = !tx.exec("SELECT to_regclass('ala_schema')")[0][0].is_null();
  if (ours) {
    const pqxx::result v = tx.exec("SELECT version FROM ala_schema");
    if (v.size() != 1) throw SchemaRefused(where + " is an ALA database without a schema version");
    result.version_before = v[0][0].as<int>();
  } else {
    const auto tables =
        tx.exec(
              "SELECT count(*) FROM pg_catalog.pg_tables WHERE schemaname = current_schema()")[0][0]
            .as<long>();
    if (tables > 0)
      throw SchemaRefused(where + " is not an ALA database (it has tables, but no ala_schema)");
  }
  if (result.version_before > latest)
    throw SchemaRefused(where + " has schema version " + std::to_string(result.version_before) +
                        ", newer than this alad supports (" + std::to_string(latest) +
                        "); use a newer alad");
  result.version = result.version_before;
  for (const Migration& m : migrations) {
    if (m.version <= result.version) continue;
    tx.exec(m.sql);
    tx.exec("DELETE FROM ala_schema");
    tx.exec("INSERT INTO ala_schema (version) VALUES (" + std::to_string(m.version) + ")");
    result.version = m.version;
  }
  tx.commit();
  return result;
}

}  // namespace ala::daemon
