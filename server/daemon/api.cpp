#include "daemon/api.hpp"

#include <charconv>

#include <spdlog/spdlog.h>

#include "ala/config.hpp"
#include "ala/genome_file.hpp"
#include "ala/input_error.hpp"
#include "ala/life.hpp"
#include "ala/life_record.hpp"
#include "ala/network_shape.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;

constexpr int kDefaultJobsLimit = 20;
constexpr int kMaxJobsLimit = 100;
constexpr int kDefaultStatsLimit = 1000;
constexpr int kMaxStatsLimit = 10000;
constexpr std::int64_t kMaxId = 999'999'999'999'999'999;  // 18 digits: fits int64
constexpr std::size_t kMaxIdempotencyKey = 200;

[[noreturn]] void raise(ErrorCode code, std::string message, std::string field = {}) {
  throw ApiError{code, std::move(message), std::move(field)};
}

HttpResponse json_response(int status, const json& body) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

std::string shown(std::string_view s) {
  constexpr std::size_t kShown = 40;
  std::string shown(s.substr(0, kShown));
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return "\"" + shown + (s.size() > kShown ? "...\"" : "\"");
}

std::int64_t job_id(const std::vector<std::string>& params) {
  auto id = parse_integer(params.at(0), 1, kMaxId);
  if (!id) raise(ErrorCode::invalid_id, "id: must be a positive integer (got " +
                                            shown(params.at(0)) + ")", "id");
  return *id;
}

std::optional<std::int64_t> int_param(const HttpRequest& r, const char* name, std::int64_t min,
                                      std::int64_t max) {
  auto value = r.param(name);
  if (!value) return std::nullopt;
  auto n = parse_integer(*value, min, max);
  if (!n)
    raise(ErrorCode::invalid_parameter,
          std::string(name) + ": must be an integer between " + std::to_string(min) + " and " +
              std::to_string(max) + " (got " + shown(*value) + ")",
          name);
  return n;
}

void require_json_body(const HttpRequest& r) {
  const auto type = r.header("Content-Type");
  const std::string_view expected = "application/json";
  if (!type || type->size() < expected.size() ||
      !iequals(std::string_view(*type).substr(0, expected.size()), expected) ||
      (type->size() > expected.size() && (*type)[expected.size()] != ';' &&
       (*type)[expected.size()] != ' '))
    raise(ErrorCode::unsupported_media_type,
          "Content-Type must be application/json (got " + shown(type.value_or("none")) + ")");
}

json parse_body(const HttpRequest& r, int max_depth) {
  require_json_body(r);
  if (r.body.empty()) raise(ErrorCode::invalid_json, "the request body is empty");
  if (json_depth(r.body) > max_depth)
    raise(ErrorCode::invalid_json,
          "the request body nests deeper than " + std::to_string(max_depth) + " levels");
  json body;
  try {
    body = json::parse(r.body);
  } catch (const json::exception& e) {
    raise(ErrorCode::invalid_json, std::string("the request body is not valid JSON: ") + e.what());
  }
  if (!body.is_object()) raise(ErrorCode::invalid_json, "the request body must be a JSON object");
  return body;
}

// Runs a core parser, turning its InputError into the API's error, the field placed under
// `prefix` ("config" gives "config.ga.population").
template <class F>
auto parse_with(ErrorCode code, const std::string& prefix, F&& parse) {
  try {
    return parse();
  } catch (const InputError& e) {
    std::string field = e.field();
    std::string message = e.what();
    if (!prefix.empty()) {
      field = field.empty() ? prefix : prefix + "." + field;
      message = prefix + (e.field().empty() ? ": " : ".") + message;
    }
    raise(code, message, field);
  } catch (const json::exception& e) {
    raise(code, (prefix.empty() ? std::string() : prefix + ": ") + e.what(), prefix);
  }
}

json genome_json(const StoredGenome& g, std::int64_t job) {
  const JobConfig config = parse_job_config(json::parse(g.config_json));
  GenomeFile file;
  file.network = NetworkShape::from(config.network);
  file.genes = g.genes;
  file.fitness = g.fitness;
  file.job = job;
  file.run = g.run;
  file.generation = g.generation;
  return to_json(file);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::optional<std::int64_t> parse_integer(std::string_view s, std::int64_t min, std::int64_t max) {
  if (s.empty() || s.size() > 18) return std::nullopt;
  for (char c : s)
    if (c < '0' || c > '9') return std::nullopt;
  if (s.size() > 1 && s.front() == '0') return std::nullopt;
  std::int64_t v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size() || v < min || v > max) return std::nullopt;
  return v;
}

int json_depth(std::string_view text) {
  int depth = 0;
  int deepest = 0;
  bool in_string = false;
  bool escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

bool secure_equals(std::string_view a, std::string_view b) {
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff |= static_cast<unsigned char>(x ^ y);
  }
  return diff == 0;
}

json to_json(const JobSummary& job) {
  auto opt = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  json runs = json::array();
  for (const RunSummary& r : job.runs) {
    runs.push_back({{"run", r.run},
                    {"seed", r.seed},
                    {"status", to_string(r.status)},
                    {"generation", r.generation},
                    {"best", opt(r.best)},
                    {"mean", opt(r.mean)},
                    {"solved", r.solved},
                    {"started_at", opt(r.started_at)},
                    {"finished_at", opt(r.finished_at)},
                    {"wall_ms", opt(r.wall_ms)}});
  }
  json j = {{"id", job.id},
            {"name", job.name},
            {"status", to_string(job.status)},
            {"config", json::parse(job.config_json)},
            {"created_at", job.created_at},
            {"started_at", opt(job.started_at)},
            {"finished_at", opt(job.finished_at)},
            {"queue_position", opt(job.queue_position)},
            {"runs", std::move(runs)},
            {"best", opt(job.best)},
            {"best_run", opt(job.best_run)}};
  if (job.error) j["error"] = *job.error;
  return j;
}

// ---------------------------------------------------------------------------------------------

Api::Api(StorePool& stores, Scheduler& scheduler, EventHub& hub, Metrics& metrics,
         const StaticFiles& web, ApiOptions options)
    : stores_(stores), scheduler_(scheduler), hub_(hub), metrics_(metrics), web_(web),
      options_(std::move(options)) {}

const std::vector<Api::Route>& Api::routes() {
  static const std::vector<Route> table = {
      {"GET", "/api/v1/defaults", &Api::get_defaults},
      {"GET", "/api/v1/jobs", &Api::list_jobs},
      {"POST", "/api/v1/jobs", &Api::post_job},
      {"GET", "/api/v1/jobs/{id}", &Api::get_job},
      {"DELETE", "/api/v1/jobs/{id}", &Api::delete_job},
      {"GET", "/api/v1/jobs/{id}/stats", &Api::get_stats},
      {"GET", "/api/v1/jobs/{id}/events", &Api::get_events},
      {"GET", "/api/v1/jobs/{id}/best", &Api::get_best},
      {"GET", "/api/v1/jobs/{id}/best/life", &Api::get_best_life},
      {"GET", "/api/v1/jobs/{id}/runs/{run}/best", &Api::get_run_best},
      {"POST", "/api/v1/jobs/{id}/cancel", &Api::post_cancel},
      {"POST", "/api/v1/evaluate", &Api::post_evaluate},
      {"GET", "/api/v1/openapi.json", &Api::get_openapi},
  };
  return table;
}

namespace {

// Matches `path` against a pattern of literal segments and {placeholders}.
bool match(std::string_view pattern, std::string_view path, std::vector<std::string>& params) {
  params.clear();
  while (!pattern.empty() || !path.empty()) {
    if (pattern.empty() || path.empty() || pattern.front() != '/' || path.front() != '/')
      return false;
    pattern.remove_prefix(1);
    path.remove_prefix(1);
    const std::string_view p = pattern.substr(0, pattern.find('/'));
    const std::string_view s = path.substr(0, path.find('/'));
    if (p.size() > 1 && p.front() == '{') {
      if (s.empty()) return false;
      params.emplace_back(s);
    } else if (p != s) {
      return false;
    }
    pattern.remove_prefix(p.size());
    path.remove_prefix(s.size());
  }
  return true;
}

}  // namespace

HttpResponse Api::handle(const HttpRequest& request) {
  HttpResponse response;
  try {
    response = dispatch(request);
  } catch (const ApiError& e) {
    response = error_response(e);
  } catch (const std::exception& e) {
    spdlog::error("{} {}: {}", request.method, request.path, e.what());
    response = error_response({ErrorCode::internal, "internal error"});
  }
  if (response.route.empty()) response.route = "unmatched";
  metrics_.count_request(request.method, response.route, response.status);
  if (response.status >= 500)
    spdlog::error("{} {} -> {}", request.method, request.path, response.status);
  else if (response.status >= 400)
    spdlog::info("{} {} -> {} {}", request.method, request.path, response.status,
                 response.body.substr(0, 200));
  return response;
}

HttpResponse Api::dispatch(const HttpRequest& request) {
  if (request.body.size() > options_.max_body)
    raise(ErrorCode::body_too_large, "the request body is larger than " +
                                         std::to_string(options_.max_body) + " bytes");
  const std::string& path = request.path;
  const bool get = request.method == "GET" || request.method == "HEAD";
  if (path == "/livez" || path == "/readyz" || path == "/metrics") {
    HttpResponse r;
    if (!get) {
      r = error_response({ErrorCode::method_not_allowed, request.method + " is not allowed here"});
      r.headers.emplace_back("Allow", "GET, HEAD");
    } else if (path == "/livez") {
      r = json_response(200, {{"status", "alive"}});
    } else if (path == "/readyz") {
      const Readiness state = readiness_.load();
      r = state == Readiness::ready
              ? json_response(200, {{"status", "ready"}})
              : error_response({ErrorCode::not_ready, state == Readiness::starting
                                                          ? "starting"
                                                          : "stopping"});
    } else if (!authorised(request, false)) {
      r = error_response({ErrorCode::unauthorized, "a valid bearer token is required"});
    } else {
      r.content_type = "text/plain; version=0.0.4";
      r.body = metrics_.render(stores_.lease()->counts(), scheduler_.runs_active());
    }
    r.route = path;
    return r;
  }
  if (path == "/api" || path.starts_with("/api/")) return route_api(request);
  if (get) {
    if (auto file = web_.serve(path)) return *file;
  }
  raise(ErrorCode::not_found, "no such page: " + shown(path));
}

bool Api::authorised(const HttpRequest& request, bool allow_query_token) const {
  if (!options_.token) return true;
  if (auto header = request.header("Authorization")) {
    constexpr std::string_view kBearer = "Bearer ";
    if (header->size() > kBearer.size() &&
        iequals(std::string_view(*header).substr(0, kBearer.size()), kBearer))
      return secure_equals(std::string_view(*header).substr(kBearer.size()), *options_.token);
    return false;
  }
  if (allow_query_token)
    if (auto token = request.param("token")) return secure_equals(*token, *options_.token);
  return false;
}

HttpResponse Api::route_api(const HttpRequest& request) {
  const std::string method = request.method == "HEAD" ? "GET" : request.method;
  Params params;
  std::string allowed;
  const Route* found = nullptr;
  for (const Route& r : routes()) {
    if (!match(r.pattern, request.path, params)) continue;
    if (method == r.method) {
      found = &r;
      break;
    }
    allowed += allowed.empty() ? r.method : std::string(", ") + r.method;
  }
  if (found) match(found->pattern, request.path, params);
  const bool events = found && found->handler == &Api::get_events;
  if (!authorised(request, events)) {
    HttpResponse r = error_response({ErrorCode::unauthorized, "a valid bearer token is required"});
    r.route = found ? found->pattern : "";
    return r;
  }
  if (!found && !allowed.empty()) {
    HttpResponse r = error_response(
        {ErrorCode::method_not_allowed, request.method + " is not allowed on this route"});
    r.headers.emplace_back("Allow", allowed);
    return r;
  }
  if (!found) raise(ErrorCode::not_found, "no such route: " + shown(request.path));
  HttpResponse r;
  try {
    r = (this->*found->handler)(request, params);
  } catch (const ApiError& e) {
    r = error_response(e);
  }
  r.route = found->pattern;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Routes

HttpResponse Api::get_defaults(const HttpRequest&, const Params&) {
  return json_response(200, job_config_to_json(parse_job_config(json::object())));
}

HttpResponse Api::post_job(const HttpRequest& request, const Params&) {
  std::optional<std::string> key = request.header("Idempotency-Key");
  if (key) {
    const bool printable = std::all_of(key->begin(), key->end(), [](char c) {
      return c >= 0x21 && c <= 0x7e;
    });
    if (key->empty() || key->size() > kMaxIdempotencyKey || !printable)
      raise(ErrorCode::invalid_parameter,
            "Idempotency-Key: must be 1 to " + std::to_string(kMaxIdempotencyKey) +
                " visible ASCII characters",
            "Idempotency-Key");
  }
  const json body = parse_body(request, options_.max_json_depth);
  const JobConfig config =
      parse_with(ErrorCode::invalid_config, "", [&] { return parse_job_config(body); });
  SubmitResult result;
  try {
    result = stores_.lease()->submit(config, key);
  } catch (const IdempotencyConflict& e) {
    raise(ErrorCode::idempotency_conflict, e.what(), "Idempotency-Key");
  }
  if (result.created) {
    spdlog::info("job {}: queued ({} runs, population {}, {} generations)", result.job.id,
                 config.runs, config.ga.population, config.ga.max_generations);
    hub_.publish();
    scheduler_.wake();
  }
  HttpResponse r = json_response(result.created ? 201 : 200, to_json(result.job));
  r.headers.emplace_back("Location", "/api/v1/jobs/" + std::to_string(result.job.id));
  if (!result.created) r.headers.emplace_back("Idempotent-Replayed", "true");
  return r;
}

HttpResponse Api::list_jobs(const HttpRequest& request, const Params&) {
  std::optional<Status> status;
  if (auto s = request.param("status")) {
    status = status_from_string(*s);
    if (!status)
      raise(ErrorCode::invalid_parameter,
            "status: must be one of queued, running, completed, cancelled, failed (got " +
                shown(*s) + ")",
            "status");
  }
  const int limit = int(int_param(request, "limit", 1, kMaxJobsLimit).value_or(kDefaultJobsLimit));
  const auto before = int_param(request, "before", 1, kMaxId);
  const std::vector<JobSummary> jobs = stores_.lease()->jobs(status, limit, before);
  json list = json::array();
  for (const JobSummary& j : jobs) list.push_back(to_json(j));
  json next = nullptr;
  if (int(jobs.size()) == limit && !jobs.empty()) next = jobs.back().id;
  return json_response(200, {{"jobs", std::move(list)}, {"next_before", next}});
}

HttpResponse Api::get_job(const HttpRequest&, const Params& params) {
  const std::int64_t id = job_id(params);
  auto job = stores_.lease()->job(id);
  if (!job) raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
  return json_response(200, to_json(*job));
}

HttpResponse Api::get_stats(const HttpRequest& request, const Params& params) {
  const std::int64_t id = job_id(params);
  const auto run = int_param(request, "run", 0, 1'000'000);
  const auto after = int_param(request, "after", 0, 1'000'000'000);
  const int limit =
      int(int_param(request, "limit", 1, kMaxStatsLimit).value_or(kDefaultStatsLimit));
  auto stats = stores_.lease()->stats(
      id, run ? std::optional<int>(int(*run)) : std::nullopt,
      after ? std::optional<int>(int(*after)) : std::nullopt, limit);
  if (!stats) raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
  json list = json::array();
  for (const GenerationStats& s : *stats) list.push_back(to_json(s));
  return json_response(200, {{"stats", std::move(list)}});
}

HttpResponse Api::get_events(const HttpRequest& request, const Params& params) {
  const std::int64_t id = job_id(params);
  std::int64_t last = 0;
  const auto header = request.header("Last-Event-ID");
  const auto param = request.param("last_event_id");
  if (header || param) {
    const std::string& text = header ? *header : *param;
    auto n = parse_integer(text, 0, kMaxId);
    if (!n)
      raise(ErrorCode::invalid_parameter,
            "Last-Event-ID: must be a non-negative integer (got " + shown(text) + ")",
            "Last-Event-ID");
    last = *n;
  }
  if (!stores_.lease()->job_exists(id))
    raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
  // Each open stream holds one transport thread: past the cap, refuse rather than starve the API.
  if (streams_->fetch_add(1) >= options_.max_streams) {
    streams_->fetch_sub(1);
    raise(ErrorCode::too_many_streams,
          "too many event streams open (" + std::to_string(options_.max_streams) + ")");
  }
  // Holds the stream's place under the cap for as long as the transport keeps the stream.
  struct Slot {
    explicit Slot(std::shared_ptr<std::atomic<int>> c) : count(std::move(c)) {}
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() { count->fetch_sub(1); }
    std::shared_ptr<std::atomic<int>> count;
  };
  auto slot = std::make_shared<Slot>(streams_);
  HttpResponse r;
  r.content_type = "text/event-stream";
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("X-Accel-Buffering", "no");
  StorePool* stores = &stores_;
  EventHub* hub = &hub_;
  const EventStreamOptions options = options_.events;
  r.stream = [slot, stores, hub, id, last, options](const StreamWriter& write) {
    stream_job_events(*stores, *hub, id, last, write, options);
  };
  return r;
}

HttpResponse Api::best_genome(std::int64_t id, std::optional<int> run) {
  auto store = stores_.lease();
  auto job = store->job(id);
  if (!job) raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
  if (run && *run >= int(job->runs.size()))
    raise(ErrorCode::not_found, "job " + std::to_string(id) + " has no run " +
                                    std::to_string(*run), "run");
  auto best = store->best(id, run);
  if (!best)
    raise(ErrorCode::not_available, "no generation has completed yet");
  return json_response(200, genome_json(*best, id));
}

HttpResponse Api::get_best(const HttpRequest&, const Params& params) {
  return best_genome(job_id(params), std::nullopt);
}

HttpResponse Api::get_run_best(const HttpRequest&, const Params& params) {
  const std::int64_t id = job_id(params);
  auto run = parse_integer(params.at(1), 0, 1'000'000);
  if (!run)
    raise(ErrorCode::invalid_id,
          "run: must be a non-negative integer (got " + shown(params.at(1)) + ")", "run");
  return best_genome(id, int(*run));
}

HttpResponse Api::get_best_life(const HttpRequest&, const Params& params) {
  const std::int64_t id = job_id(params);
  auto best = [&] {
    auto store = stores_.lease();
    if (!store->job_exists(id))
      raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
    auto b = store->best(id, std::nullopt);
    if (!b) raise(ErrorCode::not_available, "no generation has completed yet");
    return *b;
  }();
  const JobConfig config = parse_job_config(json::parse(best.config_json));
  const Environment env(config);
  return json_response(200, to_json(live_recorded(env, best.genes)));
}

HttpResponse Api::post_cancel(const HttpRequest&, const Params& params) {
  const std::int64_t id = job_id(params);
  const CancelResult result = stores_.lease()->cancel(id);
  switch (result) {
    case CancelResult::not_found:
      raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
    case CancelResult::finished:
      raise(ErrorCode::job_finished, "job " + std::to_string(id) + " has already finished");
    case CancelResult::cancelled:
      spdlog::info("job {}: cancel requested", id);
      hub_.publish();
      break;
    case CancelResult::already_cancelled: break;
  }
  scheduler_.cancel(id, options_.cancel_wait);
  auto job = stores_.lease()->job(id);
  if (!job) raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
  return json_response(200, to_json(*job));
}

HttpResponse Api::delete_job(const HttpRequest&, const Params& params) {
  const std::int64_t id = job_id(params);
  switch (stores_.lease()->remove(id)) {
    case DeleteResult::not_found:
      raise(ErrorCode::not_found, "job " + std::to_string(id) + " does not exist");
    case DeleteResult::running:
      raise(ErrorCode::job_running,
            "job " + std::to_string(id) + " is running; cancel it first");
    case DeleteResult::deleted: break;
  }
  spdlog::info("job {}: deleted", id);
  hub_.publish();  // streams of the job notice it is gone
  HttpResponse r;
  r.status = 204;
  r.content_type.clear();
  return r;
}

HttpResponse Api::post_evaluate(const HttpRequest& request, const Params&) {
  const json body = parse_body(request, options_.max_json_depth);
  for (const auto& [key, value] : body.items())
    if (key != "genome" && key != "config")
      raise(ErrorCode::invalid_json, key + ": unknown field (expected genome, config)", key);
  if (!body.contains("genome"))
    raise(ErrorCode::invalid_genome, "genome: is required", "genome");
  const GenomeFile genome = parse_with(ErrorCode::invalid_genome, "genome", [&] {
    if (!body["genome"].is_object()) throw InputError("", "must be an object");
    return genome_file_from_json(body["genome"]);
  });
  json config_json = json::object();
  if (body.contains("config")) {
    if (!body["config"].is_object())
      raise(ErrorCode::invalid_config, "config: must be an object", "config");
    config_json = body["config"];
  }
  // Without a network in the configuration, the genome's own network is the one that lives.
  const bool own_network = !config_json.contains("network");
  JobConfig config = parse_with(ErrorCode::invalid_config, "config",
                                [&] { return parse_job_config(config_json); });
  if (own_network) {
    config.network = network_config(genome.network);
  } else if (!(NetworkShape::from(config.network) == genome.network)) {
    raise(ErrorCode::invalid_genome,
          "genome.network: does not match config.network (hidden, context and activation must "
          "agree)",
          "genome.network");
  }
  const Environment env(config);
  return json_response(200, to_json(live_recorded(env, genome.genes)));
}

}  // namespace ala::daemon
