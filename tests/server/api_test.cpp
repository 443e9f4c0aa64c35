// The HTTP API through plain request and response values: no socket, no worker (the scheduler
// has none, so jobs stay queued unless a test drives the store itself).
#include "daemon/http/api.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <thread>
#include <vector>

#include "ala/network/network_shape.hpp"
#include "ala/run/genome_file.hpp"
#include "ala/run/run.hpp"
#include "ala/run/thread_pool.hpp"
#include "daemon/http/request_parsing.hpp"
#include "daemon/http/views.hpp"
#include "daemon/store/sqlite/database.hpp"
#include "daemon/store/sqlite/schema.hpp"
#include "daemon/store/sqlite/sqlite_store.hpp"
#include "daemon/store/sqlite/storage_health.hpp"
#include "temp_dir.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;
using testing::TempDir;

const json kSmallJob = {
    {"runs", 2}, {"seed", 5}, {"ga", {{"population", 10}, {"max_generations", 3}}}};

class ApiTest : public ::testing::Test {
 protected:
  explicit ApiTest(std::optional<std::string> token = std::nullopt, int max_streams = 4)
      : path_(dir_.file("api.db")),
        store_((prepare_database(path_), path_)),
        scheduler_(store_, hub_, metrics_, SchedulerOptions{0}),
        web_(std::nullopt),
        api_(store_, scheduler_, hub_, metrics_, web_, options(token, max_streams)) {
    api_.set_readiness(Readiness::ready);
  }

  static ApiOptions options(std::optional<std::string> token, int max_streams) {
    ApiOptions o;
    o.token = std::move(token);
    o.max_streams = max_streams;
    o.cancel_wait = std::chrono::milliseconds(100);
    o.events.poll = std::chrono::milliseconds(20);
    return o;
  }

  HttpResponse call(const std::string& method, const std::string& path,
                    const std::string& body = "",
                    std::vector<std::pair<std::string, std::string>> headers = {},
                    std::vector<std::pair<std::string, std::string>> query = {}) {
    HttpRequest r;
    r.method = method;
    r.path = path;
    r.body = body;
    r.headers = std::move(headers);
    r.query = std::move(query);
    if (!body.empty() && !r.header("Content-Type"))
      r.headers.emplace_back("Content-Type", "application/json");
    return api_.handle(r);
  }

  json body(const HttpResponse& r) { return json::parse(r.body); }

  static std::string header_of(const HttpResponse& r, const std::string& name) {
    for (const auto& [k, v] : r.headers)
      if (k == name) return v;
    return "(none)";
  }

  std::int64_t submit(const json& job = kSmallJob) {
    const HttpResponse r = call("POST", "/api/v1/jobs", job.dump());
    EXPECT_EQ(r.status, 201) << r.body;
    return body(r)["id"].get<std::int64_t>();
  }

  void expect_error(const HttpResponse& r, int status, const std::string& code,
                    std::optional<std::string> field = std::nullopt) {
    EXPECT_EQ(r.status, status) << r.body;
    ASSERT_EQ(r.content_type, "application/problem+json");
    const json b = json::parse(r.body);
    EXPECT_EQ(b["code"], code) << r.body;
    EXPECT_EQ(b["status"], status) << r.body;
    EXPECT_TRUE(b["detail"].is_string());
    if (field) {
      EXPECT_EQ(b.value("field", ""), *field) << r.body;
    }
  }

  // Drives the stream of a response, collecting what it writes.
  static std::string drain(const HttpResponse& r) {
    std::string out;
    r.stream([&](std::string_view chunk) {
      out += chunk;
      return true;
    });
    return out;
  }

  TempDir dir_;
  std::string path_;
  EventHub hub_;
  Metrics metrics_;
  SqliteStore store_;
  Scheduler scheduler_;
  StaticFiles web_;
  Api api_;
};

using server_api = ApiTest;

TEST_F(server_api, InvalidConfigHasTheDocumentedShape) {
  const HttpResponse r = call("POST", "/api/v1/jobs", R"({"ga": {"population": 1}})");
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(r.content_type, "application/problem+json");
  const json expected = {{"type", "https://ala.invalid/problems/invalid_config"},
                         {"title", "Invalid job configuration"},
                         {"status", 400},
                         {"detail", "ga.population: must be between 2 and 100000 (got 1)"},
                         {"code", "invalid_config"},
                         {"field", "ga.population"}};
  EXPECT_EQ(body(r), expected);
}

TEST_F(server_api, SubmittedJobHasEveryDocumentedField) {
  const HttpResponse r = call("POST", "/api/v1/jobs", kSmallJob.dump());
  ASSERT_EQ(r.status, 201);
  const json j = body(r);
  for (const char* key : {"id", "name", "status", "config", "created_at", "started_at",
                          "finished_at", "queue_position", "runs", "best", "best_run"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["status"], "queued");
  EXPECT_EQ(j["queue_position"], 1);
  EXPECT_EQ(j["config"], job_config_to_json(parse_job_config(kSmallJob)));
  ASSERT_EQ(j["runs"].size(), 2u);
  for (const char* key : {"run", "seed", "status", "generation", "best", "mean", "solved"})
    EXPECT_TRUE(j["runs"][0].contains(key)) << key;
  EXPECT_EQ(j["runs"][1]["seed"], 6);
  EXPECT_EQ(body(call("GET", "/api/v1/jobs/" + std::to_string(j["id"].get<int>()))), j);
}

TEST_F(server_api, DefaultsAreTheSpecDefaults) {
  const HttpResponse r = call("GET", "/api/v1/defaults");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(body(r), job_config_to_json(JobConfig{}));
}

TEST_F(server_api, IdsAreParsedStrictly) {
  for (const char* bad : {"abc", "0", "-1", "01", "+1", "1.0", "1e3", "9999999999999999999"})
    expect_error(call("GET", std::string("/api/v1/jobs/") + bad), 400, "invalid_id", "id");
  expect_error(call("GET", "/api/v1/jobs/12345"), 404, "not_found");
}

TEST_F(server_api, UnknownRoutesAndMethods) {
  expect_error(call("GET", "/api/v1/nope"), 404, "not_found");
  expect_error(call("GET", "/api/v1/jobs/"), 404, "not_found");
  const HttpResponse r = call("PUT", "/api/v1/jobs", "{}");
  expect_error(r, 405, "method_not_allowed");
  EXPECT_EQ(header_of(r, "Allow"), "GET, HEAD, POST");
  expect_error(call("GET", "/dashboard.js"), 404, "not_found");  // no web directory
}

TEST_F(server_api, BodiesMustBeJsonObjects) {
  expect_error(call("POST", "/api/v1/jobs", "{}", {{"Content-Type", "text/plain"}}), 415,
               "unsupported_media_type");
  HttpRequest no_type;
  no_type.method = "POST";
  no_type.path = "/api/v1/jobs";
  no_type.body = "{}";
  expect_error(api_.handle(no_type), 415, "unsupported_media_type");
  EXPECT_EQ(
      call("POST", "/api/v1/jobs", "{}", {{"Content-Type", "application/json; charset=utf-8"}})
          .status,
      201);
  expect_error(call("POST", "/api/v1/jobs", "[1]"), 400, "invalid_json");
  expect_error(call("POST", "/api/v1/jobs", "{\"a\":"), 400, "invalid_json");
  expect_error(call("POST", "/api/v1/jobs", std::string(100, '[') + std::string(100, ']')), 400,
               "invalid_json");
  expect_error(call("POST", "/api/v1/jobs", R"({"runs": "2"})"), 400, "invalid_config", "runs");
  expect_error(call("POST", "/api/v1/jobs", R"({"unknown": true})"), 400, "invalid_config",
               "unknown");
}

// What json::parse lets pass silently, named by its path (issue 24).
TEST_F(server_api, BodiesRefuseDuplicateKeysOutOfRangeNumbersAndNul) {
  expect_error(call("POST", "/api/v1/jobs", R"({"runs": 1, "runs": 2})"), 400, "invalid_json",
               "runs");
  expect_error(call("POST", "/api/v1/jobs", R"({"ga": {"elitism": 1, "elitism": 1}})"), 400,
               "invalid_json", "ga.elitism");
  expect_error(call("POST", "/api/v1/jobs", R"({"agent": {"slip_probability": 1e-400}})"), 400,
               "invalid_json", "agent.slip_probability");
  expect_error(call("POST", "/api/v1/jobs", R"({"worlds": [{}, {"layout": ["H0", -2e-999]}]})"),
               400, "invalid_json", "worlds[1].layout[1]");
  expect_error(call("POST", "/api/v1/jobs", R"({"name": "a\u0000"})"), 400, "invalid_json", "name");
  expect_error(call("POST", "/api/v1/jobs", R"({"a\u0000": 1})"), 400, "invalid_json");
  // Keys may repeat in different objects, and zero is a number however it is written.
  EXPECT_EQ(call("POST", "/api/v1/jobs",
                 R"({"worlds": [{"layout": ["H0", "00"]}, {"layout": ["H0", "00"]}],
                     "agent": {"slip_probability": 0e-999}})")
                .status,
            201);
}

TEST_F(server_api, BodiesOverTheLimitAreRefused) {
  expect_error(call("POST", "/api/v1/jobs", std::string((1 << 20) + 1, ' ')), 413,
               "body_too_large");
}

TEST_F(server_api, JsonDepthSkipsStrings) {
  EXPECT_EQ(json_depth(R"({"a": "[[[[{{{{"})"), 1);
  EXPECT_EQ(json_depth(R"([[{"a": "\"[["}]])"), 3);
  EXPECT_EQ(json_depth("3"), 0);
}

TEST_F(server_api, IntegersAreParsedStrictly) {
  EXPECT_EQ(parse_integer("0", 0, 10), 0);
  EXPECT_EQ(parse_integer("10", 0, 10), 10);
  EXPECT_FALSE(parse_integer("11", 0, 10));
  EXPECT_FALSE(parse_integer("", 0, 10));
  EXPECT_FALSE(parse_integer("00", 0, 10));
  EXPECT_FALSE(parse_integer(" 1", 0, 10));
  EXPECT_FALSE(parse_integer("1 ", 0, 10));
}

TEST_F(server_api, SecureEqualsComparesWholeStrings) {
  EXPECT_TRUE(secure_equals("token", "token"));
  EXPECT_FALSE(secure_equals("token", "tokem"));
  EXPECT_FALSE(secure_equals("token", "token2"));
  EXPECT_FALSE(secure_equals("", "x"));
}

TEST_F(server_api, ListPaginatesNewestFirstAndFiltersByStatus) {
  std::vector<std::int64_t> ids;
  for (int i = 0; i < 5; ++i) ids.push_back(submit());
  json page = body(call("GET", "/api/v1/jobs", "", {}, {{"limit", "2"}}));
  ASSERT_EQ(page["jobs"].size(), 2u);
  EXPECT_EQ(page["jobs"][0]["id"], ids[4]);
  EXPECT_EQ(page["next_before"], ids[3]);
  page = body(
      call("GET", "/api/v1/jobs", "", {}, {{"limit", "2"}, {"before", std::to_string(ids[1])}}));
  ASSERT_EQ(page["jobs"].size(), 1u);
  EXPECT_EQ(page["jobs"][0]["id"], ids[0]);
  EXPECT_TRUE(page["next_before"].is_null());
  call("POST", "/api/v1/jobs/" + std::to_string(ids[2]) + "/cancel");
  page = body(call("GET", "/api/v1/jobs", "", {}, {{"status", "cancelled"}}));
  ASSERT_EQ(page["jobs"].size(), 1u);
  EXPECT_EQ(page["jobs"][0]["id"], ids[2]);
  expect_error(call("GET", "/api/v1/jobs", "", {}, {{"status", "done"}}), 400, "invalid_parameter",
               "status");
  expect_error(call("GET", "/api/v1/jobs", "", {}, {{"limit", "1000"}}), 400, "invalid_parameter",
               "limit");
}

TEST_F(server_api, IdempotencyKey) {
  const auto key = std::vector<std::pair<std::string, std::string>>{{"Idempotency-Key", "abc"}};
  const HttpResponse first = call("POST", "/api/v1/jobs", kSmallJob.dump(), key);
  const HttpResponse again = call("POST", "/api/v1/jobs", kSmallJob.dump(), key);
  EXPECT_EQ(first.status, 201);
  EXPECT_EQ(again.status, 201);  // the original response, replayed
  EXPECT_EQ(again.body, first.body);
  // A key older than its time to live is forgotten: the same request makes a new job.
  {
    Database db(path_, Database::Mode::read_write_create);
    db.exec("UPDATE idempotency_keys SET created_at = '2000-01-01T00:00:00.000Z'");
  }
  const HttpResponse later = call("POST", "/api/v1/jobs", kSmallJob.dump(), key);
  EXPECT_EQ(later.status, 201);
  EXPECT_NE(body(later)["id"], body(first)["id"]);
  EXPECT_EQ(call("POST", "/api/v1/jobs", kSmallJob.dump(), key).body, later.body);
  expect_error(call("POST", "/api/v1/jobs", R"({"runs": 3})", key), 409, "idempotency_conflict");
  expect_error(call("POST", "/api/v1/jobs", "{}", {{"Idempotency-Key", "has space"}}), 400,
               "invalid_parameter", "Idempotency-Key");
}

TEST_F(server_api, BestIsNotAvailableBeforeAGeneration) {
  const auto id = std::to_string(submit());
  expect_error(call("GET", "/api/v1/jobs/" + id + "/best"), 404, "not_available");
  expect_error(call("GET", "/api/v1/jobs/" + id + "/best/life"), 404, "not_available");
  expect_error(call("GET", "/api/v1/jobs/" + id + "/runs/1/best"), 404, "not_available");
  expect_error(call("GET", "/api/v1/jobs/" + id + "/runs/2/best"), 404, "not_found", "run");
}

TEST_F(server_api, BestGenomeAndItsLifeOnceStored) {
  const auto id = submit();
  const JobConfig config = parse_job_config(kSmallJob);
  ala::Run run(std::make_shared<const JobConfig>(config), 1);
  ThreadPool pool(1);
  RunProgress p;
  p.run = 1;
  p.stats.push_back(run.step(pool));
  p.best = run.best();
  store_.record(WorkUnit{id, nullptr, {p.run}}, std::vector<RunProgress>{p});

  const std::string base = "/api/v1/jobs/" + std::to_string(id);
  const json best = body(call("GET", base + "/best"));
  EXPECT_EQ(best["format"], "ala-genome");
  EXPECT_EQ(best["fitness"], run.best().fitness);
  EXPECT_EQ(best["run"], 1);
  EXPECT_EQ(best["job"], id);
  EXPECT_EQ(best["generation"], 1);
  EXPECT_EQ(best["genes"].get<std::vector<double>>(), run.best().genes);
  EXPECT_EQ(body(call("GET", base + "/runs/1/best")), best);

  const json life = body(call("GET", base + "/best/life"));
  EXPECT_EQ(life["age"], run.best().fitness);
  const json evaluated = body(call("POST", "/api/v1/evaluate", json{{"genome", best}}.dump()));
  EXPECT_EQ(evaluated, life);
  const json stats = body(call("GET", base + "/stats"));
  ASSERT_EQ(stats["stats"].size(), 1u);
  EXPECT_EQ(stats["stats"][0]["run"], 1);
}

// The paper's costs, a ring of 9 (energy 4 steps from home: survivable) and one of 11 (5 steps
// either way: both levels are gone when the agent is home again) as test worlds; one ring of 11
// with energy 4 steps east or west as training worlds (both survivable; a blind path finds one).
TEST_F(server_api, CeilingOfTestAndTrainingWorlds) {
  json job = kSmallJob;
  job["worlds"] = json::array({{{"layout", {"H000E000000"}}}, {{"layout", {"H000000E000"}}}});
  job["test_worlds"] = json::array({{{"layout", {"H000E0000"}}}, {{"layout", {"H0000E00000"}}}});
  const std::string base = "/api/v1/jobs/" + std::to_string(submit(job));
  const HttpResponse test = call("GET", base + "/ceiling");
  ASSERT_EQ(test.status, 200) << test.body;
  EXPECT_EQ(body(test), json::parse(R"({"set": "test", "worlds": 2, "max_age": 500,
      "survivable": 1, "fraction": 0.5, "for_ever": 1, "undecided": 0, "blind": null})"));
  EXPECT_EQ(body(call("GET", base + "/ceiling", "", {}, {{"worlds", "test"}})), body(test));
  EXPECT_EQ(body(call("GET", base + "/ceiling", "", {}, {{"worlds", "training"}})),
            json::parse(R"({"set": "training", "worlds": 2, "max_age": 500, "survivable": 2,
      "fraction": 1.0, "for_ever": 2, "undecided": 0,
      "blind": {"survivable": 1, "fraction": 0.5, "decided": true}})"));
  expect_error(call("GET", base + "/ceiling", "", {}, {{"worlds", "all"}}), 400,
               "invalid_parameter", "worlds");
  // Many first requests at once get the one answer.
  std::vector<std::thread> threads;
  std::vector<HttpResponse> answers(8);
  for (int i = 0; i < 8; ++i)
    threads.emplace_back([&, i] {
      answers[std::size_t(i)] = call("GET", base + "/ceiling", "", {}, {{"worlds", "training"}});
    });
  for (std::thread& t : threads) t.join();
  for (const HttpResponse& r : answers) EXPECT_EQ(r.body, answers[0].body);
}

TEST_F(server_api, CeilingRefusals) {
  const std::string plain = "/api/v1/jobs/" + std::to_string(submit());
  // No test worlds: refused naming the parameter, again and again (a refusal is not kept).
  for (int i = 0; i < 2; ++i)
    expect_error(call("GET", plain + "/ceiling"), 400, "invalid_parameter", "worlds");
  EXPECT_EQ(body(call("GET", plain + "/ceiling", "", {}, {{"worlds", "training"}}))["survivable"],
            1);  // Table 1's world
  expect_error(call("GET", "/api/v1/jobs/999/ceiling"), 404, "not_found");
  expect_error(call("GET", "/api/v1/jobs/abc/ceiling"), 400, "invalid_id");
  // A deleted job's answer is not served from memory.
  json job = kSmallJob;
  job["test_worlds"] = json::array({{{"layout", {"H000E0000"}}}});
  const auto id = submit(job);
  const std::string base = "/api/v1/jobs/" + std::to_string(id);
  EXPECT_EQ(call("GET", base + "/ceiling").status, 200);
  EXPECT_EQ(call("POST", base + "/cancel").status, 200);
  EXPECT_EQ(call("DELETE", base).status, 204);
  expect_error(call("GET", base + "/ceiling"), 404, "not_found");
}

TEST_F(server_api, EvaluateChecksGenomeAndConfig) {
  expect_error(call("POST", "/api/v1/evaluate", "{}"), 400, "invalid_genome", "genome");
  expect_error(call("POST", "/api/v1/evaluate", R"({"genome": []})"), 400, "invalid_genome",
               "genome");
  expect_error(call("POST", "/api/v1/evaluate", R"({"genome": {}, "what": 1})"), 400,
               "invalid_json", "what");
  GenomeFile g;
  g.genes.assign(NetworkShape{}.genome_length(), 0.0);
  const json genome = to_json(g);
  expect_error(call("POST", "/api/v1/evaluate",
                    json{{"genome", genome}, {"config", {{"agent", {{"max_age", 0}}}}}}.dump()),
               400, "invalid_config", "config.agent.max_age");
  expect_error(call("POST", "/api/v1/evaluate",
                    json{{"genome", genome}, {"config", {{"network", {{"hidden", 25}}}}}}.dump()),
               400, "invalid_genome", "genome.network");
  const json life = body(call("POST", "/api/v1/evaluate", json{{"genome", genome}}.dump()));
  EXPECT_EQ(life["age"], 10);  // an all-zero network always stays: dies of energy at 10
  EXPECT_EQ(life["cause"], "energy");
}

TEST_F(server_api, EvaluateLivesAnAgentWithWaterAndRefusesOtherInputs) {
  // Water costs 0.25 a step: an agent that always stays at home dies of water at step 4.
  const json config = {
      {"world", {{"layout", {"H0W0", "000E"}}}},
      {"agent", {{"variables", {{{"name", "water"}, {"cell", "W"}, {"cost", 0.25}}}}}}};
  GenomeFile g;
  g.network.inputs = 7;
  g.genes.assign(g.network.genome_length(), 0.0);
  g.genes[g.network.b_out()] = 1.0;  // stay
  const json life = body(
      call("POST", "/api/v1/evaluate", json{{"genome", to_json(g)}, {"config", config}}.dump()));
  EXPECT_EQ(life["age"], 4);
  EXPECT_EQ(life["cause"], "water");
  EXPECT_EQ(life["steps"][3]["variables"]["water"], 0.0);
  EXPECT_EQ(life["steps"][0]["variables"]["water"], 0.75);
  // The paper's five-input genome cannot live with water, nor this one without it.
  GenomeFile paper;
  paper.genes.assign(paper.network.genome_length(), 0.0);
  expect_error(
      call("POST", "/api/v1/evaluate", json{{"genome", to_json(paper)}, {"config", config}}.dump()),
      400, "invalid_genome", "genome.network.inputs");
  expect_error(call("POST", "/api/v1/evaluate", json{{"genome", to_json(g)}}.dump()), 400,
               "invalid_genome", "genome.network.inputs");
  expect_error(
      call("POST", "/api/v1/evaluate",
           json{{"genome", to_json(g)},
                {"config", {{"agent", {{"variables", {{{"name", "water"}, {"cell", "E"}}}}}}}}}
               .dump()),
      400, "invalid_config", "config.agent.variables[0].cell");
}

TEST_F(server_api, CancelThenDelete) {
  const auto id = std::to_string(submit());
  const json cancelled = body(call("POST", "/api/v1/jobs/" + id + "/cancel"));
  EXPECT_EQ(cancelled["status"], "cancelled");
  EXPECT_EQ(call("POST", "/api/v1/jobs/" + id + "/cancel").status, 200);
  const HttpResponse gone = call("DELETE", "/api/v1/jobs/" + id);
  EXPECT_EQ(gone.status, 204);
  EXPECT_TRUE(gone.body.empty());
  expect_error(call("GET", "/api/v1/jobs/" + id), 404, "not_found");
}

TEST_F(server_api, DeletingARunningJobConflicts) {
  const auto id = submit();
  store_.claim();
  expect_error(call("DELETE", "/api/v1/jobs/" + std::to_string(id)), 409, "job_running");
}

TEST_F(server_api, EventsReplayAFinishedJobThenEnd) {
  const auto id = submit();
  call("POST", "/api/v1/jobs/" + std::to_string(id) + "/cancel");
  const HttpResponse r = call("GET", "/api/v1/jobs/" + std::to_string(id) + "/events");
  ASSERT_EQ(r.status, 200);
  EXPECT_EQ(r.content_type, "text/event-stream");
  ASSERT_TRUE(r.stream);
  const std::string text = drain(r);
  EXPECT_EQ(text.rfind("retry: 2000\n\n", 0), 0u);
  EXPECT_NE(text.find("event: status\ndata: {\"job\":1,\"status\":\"queued\"}"), std::string::npos);
  EXPECT_NE(text.find("event: end\ndata: "), std::string::npos);
  EXPECT_EQ(text.substr(text.size() - 2), "\n\n");

  const auto events = store_.events(id, 0, 100);
  const HttpResponse resumed = call("GET", "/api/v1/jobs/" + std::to_string(id) + "/events", "",
                                    {{"Last-Event-ID", std::to_string(events[0].id)}});
  const std::string rest = drain(resumed);
  EXPECT_EQ(rest.find("\"status\":\"queued\""), std::string::npos);
  EXPECT_NE(rest.find("event: end"), std::string::npos);
}

TEST_F(server_api, EventsFollowLiveWritesUntilTheEnd) {
  const auto id = submit(json{{"runs", 1}, {"ga", {{"population", 10}, {"max_generations", 3}}}});
  const HttpResponse r = call("GET", "/api/v1/jobs/" + std::to_string(id) + "/events");
  std::string text;
  std::thread reader([&] { text = drain(r); });
  store_.claim();
  for (int g = 1; g <= 3; ++g) {
    RunProgress p;
    p.run = 0;
    GenerationStats s;
    s.generation = g;
    s.best = 10;
    p.stats.push_back(s);
    if (g == 3) p.release_as = Status::completed;
    store_.record(WorkUnit{id, nullptr, {p.run}}, std::vector<RunProgress>{p});
    hub_.publish();
  }
  reader.join();
  EXPECT_NE(text.find("\"generation\":3"), std::string::npos);
  EXPECT_NE(text.find("event: end"), std::string::npos);
}

TEST_F(server_api, EventsEndWhenTheJobIsDeletedOrTheHubCloses) {
  const auto id = submit();
  const HttpResponse r = call("GET", "/api/v1/jobs/" + std::to_string(id) + "/events");
  std::thread reader([&] { drain(r); });
  store_.cancel(id);
  store_.remove(id);
  hub_.publish();
  reader.join();

  const auto other = submit();
  const HttpResponse r2 = call("GET", "/api/v1/jobs/" + std::to_string(other) + "/events");
  std::thread reader2([&] { drain(r2); });
  hub_.close();
  reader2.join();
}

TEST_F(server_api, EventsStopWhenTheClientLeaves) {
  const auto id = submit();
  const HttpResponse r = call("GET", "/api/v1/jobs/" + std::to_string(id) + "/events");
  int writes = 0;
  r.stream([&](std::string_view) { return ++writes < 2; });
  EXPECT_EQ(writes, 2);
}

TEST_F(server_api, MetricsAndProbes) {
  submit();
  EXPECT_EQ(call("GET", "/livez").status, 200);
  EXPECT_EQ(call("GET", "/readyz").status, 200);
  api_.set_readiness(Readiness::stopping);
  expect_error(call("GET", "/readyz"), 503, "not_ready");
  api_.set_readiness(Readiness::starting);
  const HttpResponse starting = call("GET", "/readyz");
  expect_error(starting, 503, "not_ready");
  // Every 503 says when to come back.
  EXPECT_EQ(header_of(starting, "Retry-After"), "1");
  EXPECT_EQ(json::parse(starting.body)["detail"], "starting");
  const HttpResponse m = call("GET", "/metrics");
  EXPECT_EQ(m.status, 200);
  EXPECT_NE(m.body.find("ala_jobs{status=\"queued\"} 1"), std::string::npos);
  EXPECT_NE(m.body.find("ala_queue_depth 2"), std::string::npos);
  EXPECT_NE(
      m.body.find("ala_http_requests_total{method=\"POST\",route=\"/api/v1/jobs\",code=\"201\"} 1"),
      std::string::npos)
      << m.body;
  expect_error(call("POST", "/livez"), 405, "method_not_allowed");
}

class TokenApiTest : public ApiTest {
 protected:
  TokenApiTest() : ApiTest(std::string("sekrit"), 1) {}
};

using server_api_token = TokenApiTest;

TEST_F(server_api_token, EveryApiRouteNeedsTheToken) {
  expect_error(call("GET", "/api/v1/jobs"), 401, "unauthorized");
  expect_error(call("GET", "/api/v1/nope"), 401, "unauthorized");
  expect_error(call("GET", "/metrics"), 401, "unauthorized");
  expect_error(call("GET", "/api/v1/jobs", "", {{"Authorization", "Bearer sekri"}}), 401,
               "unauthorized");
  expect_error(call("GET", "/api/v1/jobs", "", {{"Authorization", "Basic sekrit"}}), 401,
               "unauthorized");
  EXPECT_EQ(call("GET", "/api/v1/jobs", "", {{"Authorization", "Bearer sekrit"}}).status, 200);
  EXPECT_EQ(call("GET", "/api/v1/jobs", "", {{"authorization", "bearer sekrit"}}).status, 200);
  EXPECT_EQ(call("GET", "/livez").status, 200);
  EXPECT_EQ(call("GET", "/readyz").status, 200);
  // Only the event stream takes the token in the query (EventSource sends no headers).
  expect_error(call("GET", "/api/v1/jobs", "", {}, {{"token", "sekrit"}}), 401, "unauthorized");
}

TEST_F(server_api_token, EventStreamTakesTheQueryTokenAndIsCapped) {
  const HttpResponse created =
      call("POST", "/api/v1/jobs", kSmallJob.dump(), {{"Authorization", "Bearer sekrit"}});
  ASSERT_EQ(created.status, 201);
  const std::string events =
      "/api/v1/jobs/" + std::to_string(body(created)["id"].get<int>()) + "/events";
  expect_error(call("GET", events, "", {}, {{"token", "nope"}}), 401, "unauthorized");
  HttpResponse open = call("GET", events, "", {}, {{"token", "sekrit"}});
  EXPECT_EQ(open.status, 200);
  EXPECT_EQ(api_.streams_open(), 1);
  expect_error(call("GET", events, "", {}, {{"token", "sekrit"}}), 503, "too_many_streams");
  open = HttpResponse{};  // the transport let go of the stream
  EXPECT_EQ(api_.streams_open(), 0);
  EXPECT_EQ(call("GET", events, "", {}, {{"token", "sekrit"}}).status, 200);
}

TEST_F(ApiTest, AJobWhoseCheckpointCannotBeStoredIsRefused) {
  // 11500 genomes of a 100-hidden, 100-context network: a checkpoint of about 1.9 GB, past
  // SQLite's largest value (1e9 bytes).
  const json job = {{"runs", 1},
                    {"network", {{"hidden", 100}, {"context", 100}}},
                    {"ga", {{"population", 11500}, {"max_generations", 20}}}};
  expect_error(call("POST", "/api/v1/jobs", job.dump()), 400, "invalid_config", "ga.population");
  EXPECT_EQ(body(call("GET", "/api/v1/jobs"))["jobs"].size(), 0u);
}

TEST(server_api_storage, AnUnwritableDatabaseTurnsReadyzAndWritesTo503) {
  TempDir dir;
  const std::string path = dir.file("api.db");
  prepare_database(path);
  StorageHealth health(path);
  SqliteStore store(path, &health);
  EventHub hub;
  Metrics metrics;
  Scheduler scheduler(store, hub, metrics, SchedulerOptions{0});
  const StaticFiles web(std::nullopt);
  ApiOptions options;
  options.health = &health;
  Api api(store, scheduler, hub, metrics, web, options);
  api.set_readiness(Readiness::ready);
  auto call = [&](const std::string& method, const std::string& target) {
    HttpRequest r;
    r.method = method;
    r.path = target;
    if (method == "POST") {
      r.body = kSmallJob.dump();
      r.headers.emplace_back("Content-Type", "application/json");
    }
    return api.handle(r);
  };
  EXPECT_EQ(call("GET", "/readyz").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/jobs").status, 201);

  std::filesystem::rename(path, path + ".away");
  health.check();
  const HttpResponse ready = call("GET", "/readyz");
  EXPECT_EQ(ready.status, 503);
  EXPECT_NE(ready.body.find("is gone"), std::string::npos) << ready.body;
  for (const auto& [method, target] :
       std::vector<std::pair<std::string, std::string>>{{"POST", "/api/v1/jobs"},
                                                        {"POST", "/api/v1/jobs/1/cancel"},
                                                        {"DELETE", "/api/v1/jobs/1"}}) {
    const HttpResponse r = call(method, target);
    EXPECT_EQ(r.status, 503) << method << " " << target;
    EXPECT_NE(r.body.find("storage_unavailable"), std::string::npos) << r.body;
  }
  EXPECT_EQ(call("GET", "/api/v1/jobs/1").status, 200);  // reads go on

  std::filesystem::rename(path + ".away", path);
  health.check();
  EXPECT_EQ(call("GET", "/readyz").status, 200);
  EXPECT_EQ(call("POST", "/api/v1/jobs").status, 201);
}

}  // namespace
}  // namespace ala::daemon
