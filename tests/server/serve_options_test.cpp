// parse_serve_options: defaults, environment, flags over environment, and refusals.
#include "daemon/serve_options.hpp"

#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

ServeOptions parse(const std::vector<std::string>& args,
                   const std::map<std::string, std::string>& env = {}) {
  return parse_serve_options(args, [&](const char* name) -> const char* {
    auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

void expect_usage_error(const std::vector<std::string>& args, const std::string& names,
                        const std::map<std::string, std::string>& env = {}) {
  try {
    parse(args, env);
    FAIL() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(server_serve_options, Defaults) {
  const ServeOptions o = parse({});
  EXPECT_EQ(o.db, "./ala.db");
  EXPECT_EQ(o.bind, "127.0.0.1");
  EXPECT_EQ(o.port, 8080);
  EXPECT_GE(o.workers, 1);
  EXPECT_FALSE(o.token);
  EXPECT_FALSE(o.help);
}

TEST(server_serve_options, EnvironmentThenFlags) {
  const std::map<std::string, std::string> env = {
      {"ALA_DB", "/tmp/e.db"}, {"ALA_PORT", "9000"}, {"ALA_WORKERS", "3"}, {"ALA_TOKEN", "t0k"}};
  ServeOptions o = parse({}, env);
  EXPECT_EQ(o.db, "/tmp/e.db");
  EXPECT_EQ(o.port, 9000);
  EXPECT_EQ(o.workers, 3);
  EXPECT_EQ(o.token, "t0k");
  o = parse({"--db", "/tmp/f.db", "--port=9001", "--workers", "4"}, env);
  EXPECT_EQ(o.db, "/tmp/f.db");
  EXPECT_EQ(o.port, 9001);
  EXPECT_EQ(o.workers, 4);
}

TEST(server_serve_options, TokenFileIsTrimmedAndWinsOverTheEnvironment) {
  testing::TempDir dir;
  const std::string file = dir.file("token");
  std::ofstream(file) << "from-file\n";
  EXPECT_EQ(parse({"--token-file", file}, {{"ALA_TOKEN", "from-env"}}).token, "from-file");
  std::ofstream(file) << "\n";
  expect_usage_error({"--token-file", file}, "--token-file");
  expect_usage_error({"--token-file", dir.file("missing")}, "--token-file");
  expect_usage_error({}, "ALA_TOKEN", {{"ALA_TOKEN", "has space"}});
}

TEST(server_serve_options, PublicBindNeedsATokenOrInsecure) {
  expect_usage_error({"--bind", "0.0.0.0"}, "--bind");
  EXPECT_NO_THROW(parse({"--bind", "0.0.0.0", "--insecure"}));
  EXPECT_NO_THROW(parse({"--bind", "0.0.0.0"}, {{"ALA_TOKEN", "x"}}));
  EXPECT_NO_THROW(parse({"--bind", "127.0.0.2"}));
  EXPECT_NO_THROW(parse({"--bind", "::1"}));
  EXPECT_NO_THROW(parse({"--bind", "localhost"}));
  expect_usage_error({}, "non-loopback", {{"ALA_BIND", "10.0.0.1"}});
}

TEST(server_serve_options, LoopbackIsExactly127Slash8AndOneAndLocalhost) {
  for (const char* yes : {"127.0.0.1", "127.0.0.2", "127.255.255.254", "127.1.2.3", "::1", "[::1]",
                          "0:0:0:0:0:0:0:1", "localhost"})
    EXPECT_TRUE(is_loopback(yes)) << yes;
  for (const char* no : {"127.example.com", "127.0.0.1.nip.io", "127.", "1127.0.0.1", "128.0.0.1",
                         "0.0.0.0", "::", "::2", "10.0.0.1", "localhost.evil", "127.0.0.256", ""})
    EXPECT_FALSE(is_loopback(no)) << no;
  expect_usage_error({"--bind", "127.example.com"}, "non-loopback");
}

TEST(server_serve_options, InsecurePublicBindWarns) {
  const auto warning = exposure_warning(parse({"--bind", "0.0.0.0", "--insecure"}));
  ASSERT_TRUE(warning.has_value());
  EXPECT_NE(warning->find("0.0.0.0"), std::string::npos) << *warning;
  EXPECT_NE(warning->find("without a token"), std::string::npos) << *warning;
  EXPECT_FALSE(exposure_warning(parse({})).has_value());
  EXPECT_FALSE(exposure_warning(parse({"--bind", "0.0.0.0"}, {{"ALA_TOKEN", "x"}})).has_value());
}

TEST(server_serve_options, RequestTimeout) {
  EXPECT_EQ(parse({}).request_timeout, 10);
  EXPECT_EQ(parse({"--request-timeout", "3"}).request_timeout, 3);
  expect_usage_error({"--request-timeout", "0"}, "--request-timeout");
}

TEST(server_serve_options, BadValuesNameTheFlag) {
  expect_usage_error({"--port", "65536"}, "--port");
  expect_usage_error({"--port", "80x"}, "--port");
  expect_usage_error({"--port"}, "--port");
  expect_usage_error({"--workers", "0"}, "--workers");
  expect_usage_error({"--checkpoint-every", "0"}, "--checkpoint-every");
  expect_usage_error({"--max-streams", "-1"}, "--max-streams");
  expect_usage_error({"--log-level", "chatty"}, "--log-level");
  expect_usage_error({"--what"}, "--what");
  expect_usage_error({}, "ALA_PORT", {{"ALA_PORT", "http"}});
}

TEST(server_serve_options, LeasesFromFlagsOrEnvironmentRenewedWithinTheLease) {
  const ServeOptions d = parse({});
  EXPECT_EQ(d.lease_ms, 30000);
  EXPECT_EQ(d.renew_ms, 10000);
  const ServeOptions o = parse({"--renew-ms", "250"}, {{"ALA_LEASE_MS", "2000"}});
  EXPECT_EQ(o.lease_ms, 2000);
  EXPECT_EQ(o.renew_ms, 250);
  EXPECT_EQ(parse({"--lease-ms=900"}, {{"ALA_LEASE_MS", "2000"}, {"ALA_RENEW_MS", "300"}}).lease_ms,
            900);
  expect_usage_error({"--lease-ms", "2000", "--renew-ms", "2000"}, "--renew-ms");
  expect_usage_error({"--lease-ms", "50"}, "--lease-ms");
  expect_usage_error({}, "ALA_RENEW_MS", {{"ALA_RENEW_MS", "x"}});
}

TEST(server_serve_options, ThreadsWithWorkersAsTheOldName) {
  EXPECT_EQ(parse({"--threads", "3"}).workers, 3);
  EXPECT_EQ(parse({"--workers=5"}).workers, 5);
  EXPECT_EQ(parse({}, {{"ALA_THREADS", "6"}}).workers, 6);
  EXPECT_EQ(parse({}, {{"ALA_WORKERS", "7"}}).workers, 7);
  EXPECT_EQ(parse({"--threads", "2"}, {{"ALA_THREADS", "6"}}).workers, 2);
  EXPECT_EQ(parse({"--threads", "2", "--threads", "4"}).workers, 4);  // the last one wins
  expect_usage_error({"--threads", "0"}, "--threads");
  expect_usage_error({"--threads", "0x10"}, "--threads");  // no hex, as CLI11 alone would take
  expect_usage_error({}, "ALA_THREADS", {{"ALA_THREADS", "many"}});
  EXPECT_EQ(serve_usage().find("--workers"), std::string::npos);  // the old name is not shown
}

TEST(server_serve_options, QuietIsLogLevelWarnUnlessALevelIsGiven) {
  EXPECT_EQ(parse({}).log_level, "info");
  EXPECT_EQ(parse({"--quiet"}).log_level, "warn");
  EXPECT_EQ(parse({"-q"}).log_level, "warn");
  EXPECT_EQ(parse({"-q", "--log-level", "debug"}).log_level, "debug");
}

TEST(server_serve_options, LogLevelAndFormatFromTheEnvironmentThenFlags) {
  EXPECT_EQ(parse({}).log_format, "text");
  const ServeOptions env = parse({}, {{"ALA_LOG_LEVEL", "debug"}, {"ALA_LOG_FORMAT", "json"}});
  EXPECT_EQ(env.log_level, "debug");
  EXPECT_EQ(env.log_format, "json");
  const ServeOptions flags = parse({"--log-level", "error", "--log-format", "text"},
                                   {{"ALA_LOG_LEVEL", "debug"}, {"ALA_LOG_FORMAT", "json"}});
  EXPECT_EQ(flags.log_level, "error");
  EXPECT_EQ(flags.log_format, "text");
  expect_usage_error({}, "ALA_LOG_LEVEL", {{"ALA_LOG_LEVEL", "loud"}});
  expect_usage_error({}, "ALA_LOG_FORMAT", {{"ALA_LOG_FORMAT", "xml"}});
  expect_usage_error({"--log-format", "xml"}, "--log-format");
}

TEST(server_serve_options, Help) {
  EXPECT_TRUE(parse({"--help"}).help);
  EXPECT_TRUE(parse({"-h"}).help);
  EXPECT_TRUE(parse({"--bind", "0.0.0.0", "--help"}).help);  // help before the refusals
  EXPECT_NE(serve_usage().find("usage: alad serve"), std::string::npos);
  EXPECT_NE(serve_usage().find("--token-file"), std::string::npos);
  EXPECT_NE(serve_usage().find("ALA_TOKEN"), std::string::npos);
}

}  // namespace
}  // namespace ala::daemon
