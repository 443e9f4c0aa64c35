#include "daemon/store/sqlite/storage_health.hpp"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

namespace ala::daemon {
namespace {
const std::string kFailurePrefix = "the database cannot be written: ";
constexpr int kSqliteFull = 13;
constexpr std::uint64_t kMiB = 1 << 20;

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::optional<std::uint64_t> StorageHealth::free_bytes() const {
  struct statvfs fs {};
  if (::statvfs(folder_of(path_).c_str(), &fs) != 0) return std::nullopt;
  return std::uint64_t(fs.f_bavail) * fs.f_frsize;
}

std::uint64_t StorageHealth::space_to_resume() const {
  // Room for the checkpoint that follows a recovery (the store's renew()) and a few writes;
  // less would fill the disk again at once.
  return kMiB;
}

bool is_storage_failure(int code) {
  switch (code & 0xff) {
    case 3:   // SQLITE_PERM
    case 8:   // SQLITE_READONLY
    case 10:  // SQLITE_IOERR
    case 13:  // SQLITE_FULL
    case 14:  // SQLITE_CANTOPEN
    case 26:  // SQLITE_NOTADB
      return true;
    default:
      return false;
  }
}

StorageHealth::StorageHealth(std::string path) : path_(std::move(path)) {
  struct stat st {};
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ >= 0 ? ::fstat(fd_, &st) == 0 : ::stat(path_.c_str(), &st) == 0) {
    device_ = st.st_dev;
    inode_ = st.st_ino;
  }
}

StorageHealth::~StorageHealth() {
  stop_monitor();
  if (fd_ >= 0) ::close(fd_);
}

std::optional<std::string> StorageHealth::inspect_file() const {
  // Whether the file opened at start-up still has a name anywhere (unknown without the handle).
  struct stat own {};
  const bool known = fd_ >= 0 && ::fstat(fd_, &own) == 0;
  const bool deleted = known && own.st_nlink == 0;
  const std::string restore =
      " (only the daemon's open handle still holds its data, until it stops): restore the file "
      "from a backup and restart the daemon";
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    if (deleted) return "the database file " + path_ + " was deleted" + restore;
    if (known) return "the database file " + path_ + " is gone (moved away: move it back)";
    return "the database file " + path_ + " is gone (deleted or moved away)";
  }
  if (st.st_dev != device_ || st.st_ino != inode_)
    return "the database file " + path_ + " was replaced by another file" +
           (deleted ? ", the old one deleted" + restore : std::string());
  if (::access(path_.c_str(), W_OK) != 0) return "the database file " + path_ + " is read-only";
  const std::string wal = path_ + "-wal";
  if (::access(wal.c_str(), F_OK) == 0 && ::access(wal.c_str(), W_OK) != 0)
    return "the database's write-ahead log " + wal + " is read-only";
  return std::nullopt;
}

std::optional<std::string> StorageHealth::check() {
  const std::optional<std::string> found = inspect_file();
  {
    std::lock_guard lock(mutex_);
    // A full disk is full until there is room to resume: retrying sooner would fail again and
    // readiness would flap.
    if (!found && disk_full_) {
      const std::optional<std::uint64_t> free = free_bytes();
      if (!free || *free < space_to_resume()) return problem_;
      disk_full_ = false;  // and, as for any failed write, believed for one more check
    }
    // A failed write is believed until the file has looked fine for one whole check after it:
    // the file may look writable while the disk is full.
    if (!found && from_failure_) {
      from_failure_ = false;
      return problem_;
    }
  }
  set_problem(found);
  return found;
}

std::optional<std::string> StorageHealth::problem() const {
  if (!has_problem_.load()) return std::nullopt;
  std::lock_guard lock(mutex_);
  return problem_;
}

bool StorageHealth::note_failure(int code, const std::string& message) {
  if (!is_storage_failure(code)) return false;
  if (std::optional<std::string> seen = inspect_file()) {
    set_problem(seen);
    return true;
  }
  const std::optional<std::uint64_t> free = free_bytes();
  const bool full = code == kSqliteFull || (free && *free < space_to_resume());
  {
    std::lock_guard lock(mutex_);
    from_failure_ = true;
    disk_full_ = disk_full_ || full;
  }
  if (full)
    set_problem("the disk holding the database " + path_ + " is full (" + message +
                "): free some space (the daemon resumes with " +
                std::to_string(space_to_resume() / kMiB) + " MiB free)");
  else
    set_problem(kFailurePrefix + message);
  return true;
}

void StorageHealth::set_problem(std::optional<std::string> p) {
  bool log = false;
  {
    std::lock_guard lock(mutex_);
    if (problem_ == p) return;
    problem_ = p;
    has_problem_ = p.has_value();
    if (p && *p != last_logged_) {
      last_logged_ = *p;
      log = true;
    }
    // A problem seen on the file is logged again if it comes back after a recovery; one seen
    // only by failing writes (a full disk) comes and goes with each retry, and is logged once.
    if (!p && !last_logged_.starts_with(kFailurePrefix)) last_logged_.clear();
  }
  if (p) {
    if (log) spdlog::error("{}: /readyz and writes answer 503 until it is back", *p);
  } else {
    spdlog::info("the database can be written again");
    if (on_recovery_) on_recovery_();
  }
  wake_.notify_all();
}

bool StorageHealth::wait_writable(const std::function<bool()>& give_up) {
  while (problem()) {
    if (give_up()) return false;
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, std::chrono::milliseconds(200));
  }
  return true;
}

void StorageHealth::start_monitor(std::chrono::milliseconds period) {
  monitor_ = std::thread([this, period] {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      lock.unlock();
      check();
      lock.lock();
      wake_.wait_for(lock, period, [&] { return stopping_; });
    }
  });
}

void StorageHealth::stop_monitor() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (monitor_.joinable()) monitor_.join();
}

}  // namespace ala::daemon
