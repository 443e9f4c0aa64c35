// StorageHealth on real files: a file moved away and back, deleted, replaced; a failed write;
// a real SQLite database deleted under a store that still reads it.
#include "daemon/store/sqlite/storage_health.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "ala/config/config.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

bool contains(const std::optional<std::string>& s, const std::string& part) {
  return s && s->find(part) != std::string::npos;
}

TEST(server_storage_health, MovedAwayThenBackRecovers) {
  testing::TempDir dir;
  const std::string db = dir.file("ala.db");
  std::ofstream(db) << "x";
  StorageHealth health(db);
  int recoveries = 0;
  health.on_recovery([&] { ++recoveries; });
  EXPECT_FALSE(health.check().has_value());
  std::filesystem::rename(db, db + ".away");
  EXPECT_TRUE(contains(health.check(), "is gone (moved away: move it back)"));
  EXPECT_TRUE(contains(health.problem(), "is gone"));
  std::filesystem::rename(db + ".away", db);
  EXPECT_FALSE(health.check().has_value());
  EXPECT_FALSE(health.problem().has_value());
  EXPECT_EQ(recoveries, 1);
}

TEST(server_storage_health, AnotherFileInItsPlaceDoesNotRecover) {
  testing::TempDir dir;
  const std::string db = dir.file("ala.db");
  std::ofstream(db) << "x";
  StorageHealth health(db);
  std::filesystem::rename(db, db + ".old");  // keeps the inode alive, so it cannot be reused
  std::ofstream(db) << "y";
  EXPECT_TRUE(contains(health.check(), "replaced"));
  std::filesystem::remove(db);
  // The old file still has a name (ala.db.old): moved away, not deleted.
  EXPECT_TRUE(contains(health.check(), "is gone (moved away"));
}

TEST(server_storage_health, ADeletedSqliteDatabaseIsToldFromAMovedOneAndStaysAProblem) {
  testing::TempDir dir;
  const std::string db = dir.file("ala.db");
  prepare_database(db);
  StorageHealth health(db);
  SqliteStore store(db, &health);
  const auto config = std::make_shared<const JobConfig>(parse_job_config(
      nlohmann::json{{"runs", 1}, {"ga", {{"population", 10}, {"max_generations", 3}}}}));
  const std::int64_t id = store.submit(config, std::nullopt).job.id;
  EXPECT_FALSE(health.check().has_value());

  std::filesystem::remove(db);
  const std::string deleted = "the database file " + db +
                              " was deleted (only the daemon's open "
                              "handle still holds its data, until it stops): restore the file "
                              "from a backup and restart the daemon";
  EXPECT_EQ(health.check(), deleted);
  EXPECT_EQ(health.problem(), deleted);
  // What the message says: SQLite still reads the unlinked file, and made no new one.
  ASSERT_TRUE(store.job(id).has_value());
  EXPECT_EQ(store.job(id)->id, id);
  EXPECT_FALSE(std::filesystem::exists(db));
  EXPECT_EQ(health.check(), deleted);  // it cannot come back: it stays a problem

  // A file of the same name is not the deleted database.
  std::ofstream(db) << "y";
  EXPECT_TRUE(contains(health.check(), "was replaced by another file, the old one deleted"));
}

TEST(server_storage_health, FailedWritesCountOnlyForStorageCodes) {
  testing::TempDir dir;
  const std::string db = dir.file("ala.db");
  std::ofstream(db) << "x";
  StorageHealth health(db);
  EXPECT_FALSE(health.note_failure(19, "constraint failed"));  // SQLITE_CONSTRAINT: not storage
  EXPECT_FALSE(health.problem().has_value());
  EXPECT_TRUE(health.note_failure(13, "database or disk is full"));  // SQLITE_FULL
  EXPECT_TRUE(contains(health.problem(), "disk is full"));
  EXPECT_TRUE(health.note_failure(8 | (1 << 8), "readonly"));  // SQLITE_READONLY_RECOVERY
  // A failure is believed for one check of a healthy-looking file, then cleared.
  EXPECT_TRUE(health.check().has_value());
  EXPECT_FALSE(health.check().has_value());
}

TEST(server_storage_health, WaitWritableGivesUp) {
  testing::TempDir dir;
  const std::string db = dir.file("ala.db");
  std::ofstream(db) << "x";
  StorageHealth health(db);
  EXPECT_TRUE(health.wait_writable([] { return true; }));
  std::filesystem::remove(db);
  health.check();
  EXPECT_FALSE(health.wait_writable([] { return true; }));
}

}  // namespace
}  // namespace ala::daemon
