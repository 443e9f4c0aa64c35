#include "daemon/serve_command.hpp"

#include <csignal>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <string_view>
#include <utility>

#include <fcntl.h>
#include <pthread.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include "daemon/http/api.hpp"
#include "daemon/http/http_server.hpp"
#include "daemon/http/listener.hpp"
#include "daemon/http/static_files.hpp"
#include "daemon/jobs/event_hub.hpp"
#include "daemon/jobs/metrics.hpp"
#include "daemon/jobs/scheduler.hpp"
#include "daemon/serve_options.hpp"
#include "daemon/store/postgres/lease_keeper.hpp"
#include "daemon/store/postgres/postgres_notifications.hpp"
#include "daemon/store/postgres/postgres_schema.hpp"
#include "daemon/store/postgres/postgres_store.hpp"
#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "daemon/store/sqlite/storage_health.hpp"

namespace ala {
namespace {

using namespace ala::daemon;

constexpr int kBacklog = 1024;

// Holds an exclusive lock on DB.lock for the life of the process, so that two daemons never work
// on one database (each would put the other's running runs back in the queue).
class InstanceLock {
 public:
  explicit InstanceLock(const std::string& db) : path_(db + ".lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot create " + path_);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw std::runtime_error("another alad serve is using " + db + " (" + path_ + " is locked)");
    }
  }
  ~InstanceLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  InstanceLock(const InstanceLock&) = delete;
  InstanceLock& operator=(const InstanceLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Every connection is a descriptor, and slow clients are cheap to open: take the whole hard
// limit, and keep 128 descriptors for the database, the log and the workers.
std::size_t connection_limit() {
  rlimit files{};
  if (::getrlimit(RLIMIT_NOFILE, &files) != 0) return 512;
  if (files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    ::setrlimit(RLIMIT_NOFILE, &files);
    ::getrlimit(RLIMIT_NOFILE, &files);
  }
  const rlim_t usable = files.rlim_cur > 256 ? files.rlim_cur - 128 : files.rlim_cur / 2;
  return std::size_t(std::min<rlim_t>(usable, 16384));
}

// The message as the body of a JSON string: quotes, backslashes and control characters escaped.
class JsonMessageFlag : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& msg, const std::tm&,
              spdlog::memory_buf_t& dest) override {
    static constexpr char kHex[] = "0123456789abcdef";
    for (char ch : std::string_view(msg.payload.data(), msg.payload.size())) {
      const auto c = static_cast<unsigned char>(ch);
      if (c == '"' || c == '\\') {
        dest.push_back('\\');
        dest.push_back(ch);
      } else if (c < 0x20) {
        for (char e : {'\\', 'u', '0', '0', kHex[c >> 4], kHex[c & 15]}) dest.push_back(e);
      } else {
        dest.push_back(ch);
      }
    }
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<JsonMessageFlag>();
  }
};

// Timestamps in UTC with a Z, whatever the machine's time zone; text, or one JSON object a line.
void set_up_logging(const std::string& level, const std::string& format) {
  auto logger = spdlog::get("alad");
  if (!logger) logger = spdlog::stderr_color_mt("alad");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
  if (format == "json") {
    auto formatter = std::make_unique<spdlog::pattern_formatter>(spdlog::pattern_time_type::utc);
    formatter->add_flag<JsonMessageFlag>('*').set_pattern(
        R"({"time":"%Y-%m-%dT%H:%M:%S.%eZ","level":"%l","message":"%*"})");
    spdlog::set_formatter(std::move(formatter));
  } else {
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %^%l%$ %v", spdlog::pattern_time_type::utc);
  }
}

int serve(const ServeOptions& options) {
  // Signals are taken by sigwait() below, never by a handler: block them before any thread
  // starts so that every thread inherits the mask. A client that hangs up must not kill us.
  std::signal(SIGPIPE, SIG_IGN);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  // The port first: a second daemon on a taken port fails before it touches the database
  // (migrates it, takes its lock, requeues its runs). Connections wait in the backlog until the
  // gate starts.
  Listener listener;
  try {
    listener = open_listener(options.bind, options.port, kBacklog);
  } catch (const std::exception& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 1;
  }
  struct CloseUnlessTaken {
    Listener& l;
    ~CloseUnlessTaken() {
      if (l.fd >= 0) ::close(l.fd);
    }
  } close_unless_taken{listener};

  // A postgresql:// URL: the store shared by any number of nodes, which need no lock file.
  const bool shared = is_postgres_url(options.db);
  const std::string db_name = shared ? redacted_url(options.db) : options.db;
  try {
    const PreparedDatabase db =
        shared ? prepare_postgres(options.db) : prepare_database(options.db);
    if (db.version_before != db.version)
      spdlog::info("database {}: schema version {} -> {}", db_name, db.version_before, db.version);
  } catch (const SchemaRefused& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "alad serve: database " << db_name << ": " << e.what() << "\n";
    return 1;
  }

  std::optional<InstanceLock> lock;
  try {
    if (!shared) lock.emplace(options.db);
  } catch (const std::exception& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 1;
  }

  StaticFiles web(options.web ? std::optional<std::filesystem::path>(*options.web)
                              : default_web_dir());
  if (options.web && !web.root()) {
    std::cerr << "alad serve: --web " << *options.web << ": not a directory\n";
    return 2;
  }
  EventHub hub;
  Metrics metrics;
  // SQLite: a monitor of the database file (read-only, gone, replaced). A PostgreSQL server
  // reports its own failures, and a lost node's runs pass to the others by their leases.
  std::optional<StorageHealth> health;
  std::unique_ptr<JobStore> store_owner;
  PostgresStore* postgres = nullptr;
  SqliteStore* sqlite = nullptr;
  try {
    if (shared) {
      auto p = std::make_unique<PostgresStore>(
          PostgresNode{options.db, make_node_id(), std::chrono::milliseconds(options.lease_ms)});
      postgres = p.get();
      store_owner = std::move(p);
    } else {
      health.emplace(options.db);
      auto s = std::make_unique<SqliteStore>(options.db, &*health);
      sqlite = s.get();
      store_owner = std::move(s);
      health->on_recovery([sqlite] { sqlite->renew(); });
      health->start_monitor(std::chrono::milliseconds(500));
    }
  } catch (const std::exception& e) {
    std::cerr << "alad serve: database " << db_name << ": " << e.what() << "\n";
    return 1;
  }
  JobStore& store = *store_owner;
  StorageHealth* const storage_health = health ? &*health : nullptr;
  SchedulerOptions scheduling;
  scheduling.workers = options.workers;
  scheduling.checkpoint_every = options.checkpoint_every;
  scheduling.checkpoint_interval = std::chrono::seconds(options.checkpoint_seconds);
  scheduling.health = storage_health;
  Scheduler scheduler(store, hub, metrics, scheduling);
  ApiOptions api_options;
  api_options.token = options.token;
  api_options.max_streams = options.max_streams;
  api_options.health = storage_health;
  api_options.studies = {options.max_study_jobs, options.max_study_runs};
  Api api(store, scheduler, hub, metrics, web, api_options);
  HttpServerOptions http_options;
  http_options.bind = options.bind;
  http_options.port = listener.port;
  http_options.backlog = kBacklog;
  http_options.stream_threads = options.max_streams + 2;  // two to answer 503 past the cap
  http_options.request_timeout = std::chrono::seconds(options.request_timeout);
  http_options.max_connections = connection_limit();
  HttpServer http(api, http_options);
  http.bind(std::exchange(listener, Listener{}));
  http.start();
  if (auto warning = exposure_warning(options)) spdlog::warn("{}", *warning);
  spdlog::info("listening on http://{}:{} (database {}, {} worker{}{}{})", options.bind,
               http.port(), db_name, options.workers, options.workers == 1 ? "" : "s",
               options.token ? ", token required" : "",
               web.root() ? ", dashboard " + web.root()->string() : "");

  try {
    if (int n = store.requeue_interrupted(); n > 0)
      spdlog::info("{} interrupted run{} back in the queue", n, n == 1 ? "" : "s");
  } catch (const std::exception& e) {
    spdlog::error("cannot recover interrupted runs: {}", e.what());
    http.stop();
    return 1;
  }
  // Shared store: this node renews its leases, and hears the other nodes' events, new work and
  // cancels.
  std::optional<LeaseKeeper> leases;
  std::optional<PostgresNotifications> notifications;
  if (postgres) {
    spdlog::info("node {}: leases of {} ms, renewed every {} ms", postgres->node().id,
                 options.lease_ms, options.renew_ms);
    leases.emplace(*postgres, std::chrono::milliseconds(options.renew_ms));
    leases->start();
    notifications.emplace(options.db, NotificationHandlers{[&hub](std::int64_t) { hub.publish(); },
                                                           [&scheduler] { scheduler.wake(); },
                                                           [&scheduler](std::int64_t job) {
                                                             scheduler.cancel(
                                                                 job, std::chrono::milliseconds(0));
                                                           }});
    try {
      notifications->start();
    } catch (const std::exception& e) {
      spdlog::error("cannot listen to the database: {}", e.what());
      http.stop();
      return 1;
    }
  }
  scheduler.start();
  api.set_readiness(Readiness::ready);

  int signal = 0;
  sigwait(&stop_signals, &signal);
  spdlog::info("{}: stopping", signal == SIGTERM ? "SIGTERM" : "SIGINT");
  api.set_readiness(Readiness::stopping);
  scheduler.stop();  // running runs checkpoint and go back to the queue
  if (notifications) notifications->stop();
  if (leases) leases->stop();  // after the scheduler: its runs keep their leases until released
  hub.close();                 // event streams end
  http.stop();
  spdlog::info("stopped");
  return 0;
}

}  // namespace

int serve_main(const std::vector<std::string>& args) {
  ServeOptions options;
  try {
    options = parse_serve_options(args, [](const char* name) { return std::getenv(name); });
  } catch (const UsageError& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 2;
  }
  if (options.help) {
    std::cout << serve_usage();
    return 0;
  }
  set_up_logging(options.log_level, options.log_format);
  try {
    return serve(options);
  } catch (const std::exception& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ala
