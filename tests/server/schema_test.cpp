// prepare_database: new databases, migrations in order, and files refused untouched.
#include "daemon/store/sqlite/schema.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "daemon/store/sqlite/database.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

using testing::TempDir;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::int64_t pragma(const std::string& path, const std::string& name) {
  Database db(path, Database::Mode::read_write_create);
  Statement s = db.prepare("PRAGMA " + name);
  s.step();
  return s.int64(0);
}

void expect_refused_untouched(const std::string& path, const std::string& words) {
  const std::string before = read_all(path);
  try {
    prepare_database(path);
    FAIL() << "accepted " << path;
  } catch (const SchemaRefused& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_all(path), before);
  EXPECT_FALSE(std::filesystem::exists(path + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(path + "-shm"));
}

TEST(server_schema_prepare, NewDatabaseGetsEveryMigrationAndTheApplicationId) {
  TempDir dir;
  const std::string path = dir.file("new.db");
  const PreparedDatabase p = prepare_database(path);
  EXPECT_EQ(p.version_before, 0);
  EXPECT_EQ(p.version, embedded_migrations().back().version);
  EXPECT_EQ(pragma(path, "user_version"), p.version);
  EXPECT_EQ(pragma(path, "application_id"), kApplicationId);
}

TEST(server_schema_prepare, PreparingTwiceChangesNothing) {
  TempDir dir;
  const std::string path = dir.file("twice.db");
  prepare_database(path);
  const PreparedDatabase again = prepare_database(path);
  EXPECT_EQ(again.version_before, again.version);
}

TEST(server_schema_prepare, AnEmptyFileIsANewDatabase) {
  TempDir dir;
  const std::string path = dir.file("empty.db");
  std::ofstream(path).close();
  EXPECT_EQ(prepare_database(path).version, embedded_migrations().back().version);
}

TEST(server_schema_prepare, MigrationsApplyInOrderFromTheStoredVersion) {
  TempDir dir;
  const std::string path = dir.file("steps.db");
  const Migration v1[] = {{1, "0001_a.sql", "CREATE TABLE a (x INTEGER);"}};
  const Migration v2[] = {
      {1, "0001_a.sql", "CREATE TABLE a (x INTEGER);"},
      {2, "0002_b.sql", "ALTER TABLE a ADD COLUMN y TEXT; CREATE TABLE b (z);"}};
  EXPECT_EQ(prepare_database(path, v1).version, 1);
  const PreparedDatabase p = prepare_database(path, v2);
  EXPECT_EQ(p.version_before, 1);
  EXPECT_EQ(p.version, 2);
  Database db(path, Database::Mode::read_write_create);
  db.exec("INSERT INTO a (x, y) VALUES (1, 'ok'); INSERT INTO b (z) VALUES (2);");
}

TEST(server_schema_prepare, AFailingMigrationLeavesTheVersionBefore) {
  TempDir dir;
  const std::string path = dir.file("failing.db");
  const Migration v1[] = {{1, "0001_a.sql", "CREATE TABLE a (x INTEGER);"}};
  const Migration broken[] = {{1, "0001_a.sql", "CREATE TABLE a (x INTEGER);"},
                              {2, "0002_b.sql", "CREATE TABLE b (z); THIS IS NOT SQL;"}};
  prepare_database(path, v1);
  EXPECT_THROW(prepare_database(path, broken), DatabaseError);
  EXPECT_EQ(pragma(path, "user_version"), 1);
  Database db(path, Database::Mode::read_write_create);
  EXPECT_THROW(db.exec("INSERT INTO b (z) VALUES (1)"), DatabaseError);  // rolled back
}

TEST(server_schema_refusal, GarbageIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("garbage.db");
  std::ofstream(path, std::ios::binary) << std::string(5000, '\x5a');
  expect_refused_untouched(path, "not an ALA database");
}

TEST(server_schema_refusal, ATruncatedHeaderIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("short.db");
  std::ofstream(path, std::ios::binary) << "SQLite format 3";
  expect_refused_untouched(path, "not an ALA database");
}

TEST(server_schema_refusal, AnotherApplicationsDatabaseIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("other.db");
  {
    Database db(path, Database::Mode::read_write_create);
    db.exec("CREATE TABLE notes (body TEXT); INSERT INTO notes VALUES ('keep me');");
  }
  expect_refused_untouched(path, "not an ALA database");
  {
    Database db(path, Database::Mode::read_write_create);
    db.exec("PRAGMA application_id = 12345");
  }
  expect_refused_untouched(path, "application_id");
}

TEST(server_schema_refusal, ANewerSchemaIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("newer.db");
  prepare_database(path);
  {
    Database db(path, Database::Mode::read_write_create);
    db.exec("PRAGMA journal_mode = DELETE");
    db.exec("PRAGMA user_version = 99");
  }
  expect_refused_untouched(path, "newer");
}

TEST(server_schema_refusal, ADamagedDatabaseIsRefusedUntouched) {
  TempDir dir;
  const std::string path = dir.file("damaged.db");
  prepare_database(path);
  {
    Database db(path, Database::Mode::read_write_create);
    db.exec("CREATE TABLE filler (x BLOB)");
    for (int i = 0; i < 40; ++i) db.exec("INSERT INTO filler VALUES (randomblob(3000))");
    db.exec("PRAGMA journal_mode = DELETE");
  }
  {
    std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
    f.seekp(4096 * 3);
    f << std::string(4096 * 4, '\x11');
  }
  expect_refused_untouched(path, "damaged");
}

}  // namespace
}  // namespace ala::daemon
