#include "daemon/serve_command.hpp"

#include <csignal>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <string_view>

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <unistd.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "daemon/http/api.hpp"
#include "daemon/http/http_server.hpp"
#include "daemon/http/static_files.hpp"
#include "daemon/jobs/event_hub.hpp"
#include "daemon/jobs/metrics.hpp"
#include "daemon/jobs/scheduler.hpp"
#include "daemon/serve_options.hpp"
#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"

namespace ala {
namespace {

using namespace ala::daemon;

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

  try {
    const PreparedDatabase db = prepare_database(options.db);
    if (db.version_before != db.version)
      spdlog::info("database {}: schema version {} -> {}", options.db, db.version_before,
                   db.version);
  } catch (const SchemaRefused& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 2;
  } catch (const DatabaseError& e) {
    std::cerr << "alad serve: database " << options.db << ": " << e.what() << "\n";
    return 1;
  }

  std::optional<InstanceLock> lock;
  try {
    lock.emplace(options.db);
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
  SqliteStore store(options.db);
  SchedulerOptions scheduling;
  scheduling.workers = options.workers;
  scheduling.checkpoint_every = options.checkpoint_every;
  scheduling.checkpoint_interval = std::chrono::seconds(options.checkpoint_seconds);
  Scheduler scheduler(store, hub, metrics, scheduling);
  ApiOptions api_options;
  api_options.token = options.token;
  api_options.max_streams = options.max_streams;
  Api api(store, scheduler, hub, metrics, web, api_options);
  HttpServerOptions http_options;
  http_options.bind = options.bind;
  http_options.port = options.port;
  http_options.threads = options.max_streams + 8;  // streams never take the last threads
  HttpServer http(api, http_options);
  try {
    http.bind();
  } catch (const std::exception& e) {
    std::cerr << "alad serve: " << e.what() << "\n";
    return 1;
  }
  http.start();
  spdlog::info("listening on http://{}:{} (database {}, {} workers{}{})", options.bind,
               http.port(), options.db, options.workers, options.token ? ", token required" : "",
               web.root() ? ", dashboard " + web.root()->string() : "");

  try {
    if (int n = store.requeue_interrupted(); n > 0)
      spdlog::info("{} interrupted run{} back in the queue", n, n == 1 ? "" : "s");
  } catch (const std::exception& e) {
    spdlog::error("cannot recover interrupted runs: {}", e.what());
    http.stop();
    return 1;
  }
  scheduler.start();
  api.set_readiness(Readiness::ready);

  int signal = 0;
  sigwait(&stop_signals, &signal);
  spdlog::info("{}: stopping", signal == SIGTERM ? "SIGTERM" : "SIGINT");
  api.set_readiness(Readiness::stopping);
  scheduler.stop();  // running runs checkpoint and go back to the queue
  hub.close();       // event streams end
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
