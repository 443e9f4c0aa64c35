// StorageHealth says whether the database can be written, as seen from outside SQLite: the
// file is still the one opened at start-up (same device and inode: not deleted, moved away or
// replaced) and it and its write-ahead log are writable. SQLite notices neither a deleted file
// (it keeps writing into the unlinked inode, and a restart finds nothing) nor, on connections
// already open, a file made read-only. A descriptor of its own on the file tells a deleted file
// (no link left, st_nlink 0: it cannot come back) from one moved away (it can). A monitor thread
// looks every `period`; a write that fails for a storage reason reports it at once (note_failure).
// While there is a problem, /readyz and every write answer 503 with the reason, workers hold their
// results, and the change is logged once; when the file is back and writable, the problem clears by
// itself. A full disk clears only once there is room to resume (space_to_resume: a mebibyte and the
// write-ahead log's size), so that readiness changes when the state does, not at every retry.
// Thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <sys/types.h>

namespace ala::daemon {

class StorageHealth {
 public:
  // Records the identity of `path` now and opens it read-only. REQUIRES: the file exists; this
  // outlives every SQLite connection to it (closing any descriptor of a file drops the
  // process's POSIX locks on it, SQLite's too).
  explicit StorageHealth(std::string path);
  ~StorageHealth();
  StorageHealth(const StorageHealth&) = delete;
  StorageHealth& operator=(const StorageHealth&) = delete;

  // Looks at the file now; returns the problem, if any.
  std::optional<std::string> check();
  // The problem last seen; nothing when the database can be written.
  std::optional<std::string> problem() const;
  // A write failed with SQLite result code `code`. True when the code says the storage is at
  // fault (read-only, an I/O error, cannot open, disk full): the problem is recorded.
  bool note_failure(int code, const std::string& message);
  // Called (on the monitor's thread) when a problem clears.
  void on_recovery(std::function<void()> f) { on_recovery_ = std::move(f); }
  // Blocks until the database can be written (true) or `give_up()` is true (false), looking
  // again every few hundred milliseconds.
  bool wait_writable(const std::function<bool()>& give_up);

  void start_monitor(std::chrono::milliseconds period);
  void stop_monitor();

 private:
  void set_problem(std::optional<std::string> p);
  // What stat() and access() say of the file and its log, without recording it.
  std::optional<std::string> inspect_file() const;
  // The bytes free to an ordinary user on the database's file system; how many must be free
  // before writes resume after the disk was full.
  std::optional<std::uint64_t> free_bytes() const;
  std::uint64_t space_to_resume() const;

  const std::string path_;
  dev_t device_ = 0;
  ino_t inode_ = 0;
  int fd_ = -1;  // the file opened at start-up, read-only: fstat says whether it still has a name
  mutable std::mutex mutex_;
  std::optional<std::string> problem_;  // guarded by mutex_
  bool from_failure_ = false;           // guarded: the problem came from a failed write
  bool disk_full_ = false;              // guarded: ... because the disk was full
  std::string last_logged_;             // guarded: a problem flapping is logged once
  std::atomic<bool> has_problem_{false};
  std::function<void()> on_recovery_;
  std::thread monitor_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
};

// True for SQLite result codes (extended or primary) that mean the storage failed rather than
// the statement: SQLITE_READONLY, SQLITE_IOERR, SQLITE_CANTOPEN, SQLITE_FULL, SQLITE_PERM,
// SQLITE_NOTADB (the file was replaced by something else).
bool is_storage_failure(int sqlite_code);

}  // namespace ala::daemon
