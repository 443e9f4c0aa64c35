// TempPostgres is a throwaway PostgreSQL server for the tests of the PostgreSQL store: it runs
// tests/postgres/temp-postgres (initdb and pg_ctl in a temporary folder, as an unprivileged user
// when the tests run as root) once per test program, and hands out fresh databases on it. The
// server is stopped and its folder removed when the program ends, and by the script's watchdog if
// the program is killed.
// PostgresTest is the GoogleTest fixture: it skips, saying why, where PostgreSQL is not installed.
// Not thread-safe: used from the test's main thread.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <pqxx/pqxx>

#include "temp_dir.hpp"

namespace ala::daemon::testing {

class TempPostgres {
 public:
  // The program's one server, started on first use. nullptr (with skip_reason() set) when
  // PostgreSQL is not installed; throws if it is installed but does not start.
  static TempPostgres* instance() {
    static std::unique_ptr<TempPostgres> server = start();
    return server.get();
  }
  static const std::string& skip_reason() { return skip_reason_storage(); }

  ~TempPostgres() {
    std::string command = "'";  // appended, not concatenated: GCC 12 warns (-Wrestrict) wrongly
    command += script();
    command += "' stop '";
    command += dir_;
    command += "' >/dev/null 2>&1";
    std::system(command.c_str());
  }
  TempPostgres(const TempPostgres&) = delete;
  TempPostgres& operator=(const TempPostgres&) = delete;

  // An empty database named `name` (dropped first if it exists); returns its URL.
  std::string create_database(const std::string& name) {
    pqxx::connection c(url_);
    pqxx::nontransaction tx(c);
    tx.exec("DROP DATABASE IF EXISTS " + tx.quote_name(name) + " WITH (FORCE)");
    tx.exec("CREATE DATABASE " + tx.quote_name(name));
    return url_.substr(0, url_.rfind('/') + 1) + name;
  }
  const std::string& url() const { return url_; }

 private:
  TempPostgres(std::string dir, std::string url) : dir_(std::move(dir)), url_(std::move(url)) {}

  static std::string& skip_reason_storage() {
    static std::string reason;
    return reason;
  }
  static std::string script() { return ALA_TEMP_POSTGRES; }

  static std::unique_ptr<TempPostgres> start() {
    std::string dir = (std::filesystem::temp_directory_path() / "ala-pg-XXXXXX").string();
    if (!mkdtemp(dir.data())) throw std::runtime_error("mkdtemp failed");
    const std::string command =
        "'" + script() + "' start '" + dir + "' " + std::to_string(::getpid()) + " 2>&1";
    FILE* out = ::popen(command.c_str(), "r");
    if (!out) throw std::runtime_error("cannot run " + script());
    std::string text;
    char buf[512];
    while (std::fgets(buf, sizeof buf, out)) text += buf;
    const int status = ::pclose(out);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    while (!text.empty() && text.back() == '\n') text.pop_back();
    if (code == 77) {
      std::filesystem::remove_all(dir);
      skip_reason_storage() = text;
      return nullptr;
    }
    if (code != 0) throw std::runtime_error("cannot start PostgreSQL: " + text);
    return std::unique_ptr<TempPostgres>(new TempPostgres(dir, text.substr(text.rfind('\n') + 1)));
  }

  std::string dir_;
  std::string url_;
};

// A test on a fresh database of its own, named after the test.
class PostgresTest : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = TempPostgres::instance();
    if (!server_) GTEST_SKIP() << TempPostgres::skip_reason();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("t_") + info->test_suite_name() + "_" + info->name();
    for (char& c : name)
      c = std::isalnum(static_cast<unsigned char>(c)) ? char(std::tolower(c)) : '_';
    url_ = server_->create_database(name.substr(0, 63));
  }
  const std::string& url() const { return url_; }

  TempPostgres* server_ = nullptr;
  std::string url_;
};

}  // namespace ala::daemon::testing
