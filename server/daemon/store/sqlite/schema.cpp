#include "daemon/store/sqlite/schema.hpp"

#include <array>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "daemon/store/sqlite/database.hpp"

namespace ala::daemon {
namespace {

// SQLite's file header (https://www.sqlite.org/fileformat.html): a 16-byte magic string, the
// user_version at offset 60 and the application_id at offset 68, both big-endian.
constexpr std::size_t kHeaderSize = 100;
constexpr char kMagic[] = "SQLite format 3";

std::int32_t big_endian_at(const std::array<unsigned char, kHeaderSize>& h, std::size_t at) {
  return std::int32_t(std::uint32_t(h[at]) << 24 | std::uint32_t(h[at + 1]) << 16 |
                      std::uint32_t(h[at + 2]) << 8 | std::uint32_t(h[at + 3]));
}

std::string hex(std::int32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08x", unsigned(v));
  return buf;
}

// Looks at the header only, with plain file reads, so that nothing is written to a file that
// will be refused. Returns false for a file that does not exist yet or is empty.
bool check_header(const std::string& path, int latest) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  if (!std::filesystem::is_regular_file(path, ec))
    throw SchemaRefused(path + " is not a regular file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec) return false;

  std::ifstream in(path, std::ios::binary);
  if (!in) throw DatabaseError(0, "cannot read " + path);
  std::array<unsigned char, kHeaderSize> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  if (in.gcount() != std::streamsize(header.size()) ||
      std::memcmp(header.data(), kMagic, sizeof kMagic) != 0)
    throw SchemaRefused(path + " is not an ALA database (not an SQLite file)");
  const std::int32_t app = big_endian_at(header, 68);
  const std::int32_t version = big_endian_at(header, 60);
  if (app != kApplicationId && app != 0)
    throw SchemaRefused(path + " is not an ALA database (SQLite application_id " + hex(app) + ")");
  if (app == kApplicationId && version > latest)
    throw SchemaRefused(path + " has schema version " + std::to_string(version) +
                        ", newer than this alad supports (" + std::to_string(latest) +
                        "); use a newer alad");
  return true;
}

// Reads the file through SQLite: integrity, identity and version. Without writing, unless the
// file has a write-ahead log left by a process that died: then only SQLite's recovery of that
// log gives the true contents (the file alone may be mid-checkpoint), and the header already
// said that the file is an ALA database in WAL mode, so it is ours to recover.
int check_contents(const std::string& path, int latest) {
  std::error_code ec;
  const bool unfinished_log = std::filesystem::file_size(path + "-wal", ec) > 0 && !ec;
  std::int64_t app = 0;
  std::int64_t version = 0;
  std::int64_t objects = 0;
  try {
    Database db(path, unfinished_log ? Database::Mode::read_write_create : Database::Mode::inspect);
    Statement check = db.prepare("PRAGMA quick_check(1)");
    if (!check.step() || check.text(0) != "ok")
      throw SchemaRefused(path + " is damaged (SQLite quick_check failed)");
    Statement a = db.prepare("PRAGMA application_id");
    a.step();
    app = a.int64(0);
    Statement v = db.prepare("PRAGMA user_version");
    v.step();
    version = v.int64(0);
    Statement n = db.prepare("SELECT count(*) FROM sqlite_master");
    n.step();
    objects = n.int64(0);
  } catch (const DatabaseError& e) {
    throw SchemaRefused(path + " is not a usable ALA database: " + e.what());
  }
  if (app == 0 && objects == 0) return 0;  // an empty SQLite file: ours to initialise
  if (app != kApplicationId)
    throw SchemaRefused(path + " is not an ALA database (SQLite application_id " +
                        hex(std::int32_t(app)) + ")");
  if (version > latest)
    throw SchemaRefused(path + " has schema version " + std::to_string(version) +
                        ", newer than this alad supports (" + std::to_string(latest) + ")");
  if (version == 0) throw SchemaRefused(path + " is an ALA database without a schema version");
  return int(version);
}

}  // namespace

PreparedDatabase prepare_database(const std::string& path, std::span<const Migration> migrations) {
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  PreparedDatabase result;
  if (check_header(path, latest)) result.version_before = check_contents(path, latest);

  Database db(path, Database::Mode::read_write_create);
  db.configure_for_use();
  result.version = result.version_before;
  for (const Migration& m : migrations) {
    if (m.version <= result.version) continue;
    Transaction tx(db);
    // Checked again under the write lock: another process may have migrated meanwhile.
    const int current = [&] {
      // Finished before the migration runs: a statement still open on the connection would lock
      // the tables a migration drops.
      Statement v = db.prepare("PRAGMA user_version");
      v.step();
      return int(v.int64(0));
    }();
    if (current >= m.version) {
      result.version = current;
      continue;
    }
    db.exec(m.sql);
    db.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
    db.exec("PRAGMA user_version = " + std::to_string(m.version));
    tx.commit();
    result.version = m.version;
  }
  return result;
}

}  // namespace ala::daemon
