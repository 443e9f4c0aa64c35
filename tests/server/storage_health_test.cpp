// StorageHealth on real files: a file moved away and back, deleted, replaced; a failed write.
#include "daemon/store/storage_health.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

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
  EXPECT_TRUE(contains(health.check(), "is gone"));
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
  EXPECT_TRUE(contains(health.check(), "is gone"));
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
