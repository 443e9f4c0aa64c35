// Database is one SQLite connection with the settings every ALA connection uses (WAL, a busy
// timeout, foreign keys on); Statement is a prepared statement bound and stepped through it;
// Transaction is a write transaction begun with BEGIN IMMEDIATE, rolled back unless committed.
// A DatabaseError carries SQLite's message and result code.
// Not thread-safe: one connection per thread (SQLite's WAL lets them read while one writes).
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace ala::daemon {

class DatabaseError : public std::runtime_error {
 public:
  DatabaseError(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const noexcept { return code_; }

 private:
  int code_;
};

class Statement;

class Database {
 public:
  // inspect: read-only and immutable (SQLite's immutable=1 URI parameter): no locks, no -wal or
  // -shm files, nothing written; for looking at a file before deciding to use it.
  // read_write: an existing file only (a file deleted under the daemon must not come back
  // empty).
  enum class Mode { inspect, read_write, read_write_create };
  // Opens the file; sets the busy timeout. Does not read or write it yet.
  Database(const std::string& path, Mode mode);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // WAL and foreign keys. REQUIRES: the file was accepted as an ALA database (schema.hpp),
  // since switching to WAL rewrites the file header.
  void configure_for_use();

  void exec(const std::string& sql);
  Statement prepare(std::string_view sql);
  std::int64_t last_insert_rowid() const;
  int changes() const;
  // The largest string or blob this connection can store (SQLITE_LIMIT_LENGTH).
  std::int64_t max_value_bytes();
  sqlite3* handle() { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql);
  ~Statement();
  Statement(Statement&& o) noexcept : db_(o.db_), stmt_(o.stmt_) { o.stmt_ = nullptr; }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Parameters are 1-based, as in SQLite. Each returns *this so binds chain.
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, std::int64_t{v}); }
  Statement& bind(int i, double v);
  Statement& bind(int i, std::string_view v);
  Statement& bind_blob(int i, std::span<const std::uint8_t> v);
  Statement& bind_null(int i);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  // True while a row is available; false once done.
  bool step();
  // Steps to the end, for statements that return no rows, then resets the statement so that it
  // can be bound and run again.
  void run();
  void reset();

  bool is_null(int col) const;
  std::int64_t int64(int col) const;
  double real(int col) const;
  std::string text(int col) const;
  std::vector<std::uint8_t> blob(int col) const;
  std::optional<std::int64_t> opt_int64(int col) const;
  std::optional<double> opt_real(int col) const;
  std::optional<std::string> opt_text(int col) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Write transactions of this process also take one process-wide mutex first: SQLite's busy
// handler waits by sleeping and polling, which lets a worker committing every few milliseconds
// starve the others; the mutex queues them instead. Not reentrant: never nest transactions.
class Transaction {
 public:
  explicit Transaction(Database& db);  // BEGIN IMMEDIATE
  ~Transaction();                      // ROLLBACK unless committed
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  std::unique_lock<std::mutex> writer_;
  Database& db_;
  bool done_ = false;
};

}  // namespace ala::daemon
