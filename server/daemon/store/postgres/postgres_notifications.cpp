#include "daemon/store/postgres/postgres_notifications.hpp"

#include <charconv>
#include <chrono>
#include <future>
#include <memory>
#include <vector>

#include <spdlog/spdlog.h>
#include <pqxx/pqxx>

namespace ala::daemon {
namespace {

std::int64_t job_of(const std::string& payload) {
  std::int64_t job = 0;
  std::from_chars(payload.data(), payload.data() + payload.size(), job);
  return job;
}

class Receiver : public pqxx::notification_receiver {
 public:
  Receiver(pqxx::connection_base& c, const std::string& channel,
           std::function<void(const std::string&)> on)
      : pqxx::notification_receiver(c, channel), on_(std::move(on)) {}
  void operator()(const std::string& payload, int) override { on_(payload); }

 private:
  std::function<void(const std::string&)> on_;
};

}  // namespace

PostgresNotifications::PostgresNotifications(std::string url, NotificationHandlers handlers)
    : url_(std::move(url)), handlers_(std::move(handlers)) {}

PostgresNotifications::~PostgresNotifications() { stop(); }

void PostgresNotifications::start() {
  std::promise<void> listening;
  std::future<void> ready = listening.get_future();
  thread_ = std::thread([this, p = std::move(listening)]() mutable { listen_loop(&p); });
  try {
    ready.get();
  } catch (...) {
    stop();
    throw;
  }
}

void PostgresNotifications::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

void PostgresNotifications::listen_loop(std::promise<void>* started) {
  bool first = true;
  bool retrying = false;
  while (!stopping_) {
    try {
      pqxx::connection c(url_);
      std::vector<std::unique_ptr<Receiver>> receivers;
      receivers.push_back(std::make_unique<Receiver>(
          c, "ala_events", [this](const std::string& p) { handlers_.events(job_of(p)); }));
      receivers.push_back(std::make_unique<Receiver>(
          c, "ala_work", [this](const std::string&) { handlers_.work(); }));
      receivers.push_back(std::make_unique<Receiver>(
          c, "ala_cancel", [this](const std::string& p) { handlers_.cancel(job_of(p)); }));
      c.get_notifs();  // makes sure LISTEN was sent
      if (first) {
        started->set_value();
      } else {
        spdlog::info("listening to the database again");
        retrying = false;
        handlers_.events(0);
        handlers_.work();
      }
      first = false;
      while (!stopping_) c.await_notification(0, 500000);
    } catch (const std::exception& e) {
      if (first) {
        started->set_exception(std::current_exception());
        return;
      }
      if (stopping_) break;
      // Once an outage: the attempts every second after it are not news.
      if (!retrying)
        spdlog::warn("database notifications: {}; connecting again every second", e.what());
      retrying = true;
      for (int i = 0; i < 10 && !stopping_; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
}

}  // namespace ala::daemon
