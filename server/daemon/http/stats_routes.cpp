// Statistics and events: a job's stored generations, and its event log as Server-Sent Events.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "csv/generation_csv.hpp"
#include "daemon/http/request_parsing.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"

namespace ala::daemon {
namespace {

constexpr int kDefaultStatsLimit = 1000;
constexpr int kMaxStatsLimit = 10000;

// A stats cursor, "<run>.<generation>" of the last record a page held; opaque to clients.
struct StatsCursor {
  int run = 0;
  std::optional<int> generation;  // none: from the run's first record
};

StatsCursor parse_cursor(const std::string& text) {
  const auto dot = text.find('.');
  const auto run =
      dot == std::string::npos ? std::nullopt : parse_integer(text.substr(0, dot), 0, 1'000'000);
  const auto gen = dot == std::string::npos ? std::nullopt
                                            : parse_integer(text.substr(dot + 1), 0, 1'000'000'000);
  if (!run || !gen)
    raise(ErrorCode::invalid_parameter,
          "cursor: must be the `next` of an earlier page (got " + shown(text) + ")", "cursor");
  return {int(*run), int(*gen)};
}

// Pages through a whole job in (run, generation) order: the runs one after the other, from the
// cursor on. One record more than the page is read, so that `next` is null on the last page.
HttpResponse get_stats_pages(ApiContext& api, std::int64_t id, const HttpRequest& request,
                             int limit) {
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  StatsCursor at;
  if (auto text = request.param("cursor")) at = parse_cursor(*text);
  std::vector<GenerationStats> page;
  const std::size_t wanted = std::size_t(limit) + 1;
  for (int run = at.run; run < int(job->runs.size()) && page.size() < wanted; ++run) {
    const auto after = run == at.run ? at.generation : std::nullopt;
    auto part = api.store.stats(id, run, after, int(wanted - page.size()));
    if (!part) raise_no_such_job(id);
    page.insert(page.end(), part->begin(), part->end());
  }
  nlohmann::json next = nullptr;
  if (page.size() > std::size_t(limit)) {
    page.resize(std::size_t(limit));
    next = std::to_string(page.back().run) + "." + std::to_string(page.back().generation);
  }
  nlohmann::json body = stats_view(page);
  body["next"] = next;
  return json_response(200, body);
}

// ?format=csv: every record that `run` and `after` select, as CSV, streamed a page of the
// store at a time (a whole job may be millions of records), for download.
HttpResponse get_stats_csv(ApiContext& api, std::int64_t id, const HttpRequest& request,
                           std::optional<std::int64_t> run, std::optional<std::int64_t> after) {
  for (const char* name : {"limit", "cursor"})
    if (request.param(name))
      raise(ErrorCode::invalid_parameter,
            std::string(name) + ": not with format=csv (the CSV holds every record)", name);
  auto job = api.store.job(id);
  if (!job) raise_no_such_job(id);
  if (run && *run >= std::int64_t(job->runs.size()))
    raise(ErrorCode::not_found, "job " + std::to_string(id) + " has no run " + std::to_string(*run),
          "run");
  const bool tests = !job->config->test_worlds.empty();
  const int first = run ? int(*run) : 0;
  const int last = run ? int(*run) : int(job->runs.size()) - 1;
  const std::optional<int> from = after ? std::optional<int>(int(*after)) : std::nullopt;
  HttpResponse r;
  r.content_type = "text/csv; charset=utf-8";
  r.headers.emplace_back("Content-Disposition",
                         "attachment; filename=\"job-" + std::to_string(id) +
                             (run ? "-run-" + std::to_string(*run) : std::string()) +
                             "-stats.csv\"");
  JobStore* store = &api.store;
  r.stream = [store, id, first, last, from, tests](const ChunkWriter& write) {
    if (!write(generation_csv_header(tests))) return;
    for (int each = first; each <= last; ++each) {
      std::optional<int> since = from;
      while (true) {
        const auto page = store->stats(id, each, since, kMaxStatsLimit);
        if (!page || page->empty()) break;  // done, or the job deleted meanwhile
        std::string chunk;
        for (const GenerationStats& s : *page) chunk += generation_csv_row(s, tests);
        if (!write(chunk)) return;
        if (int(page->size()) < kMaxStatsLimit) break;
        since = page->back().generation;
      }
    }
  };
  return r;
}

HttpResponse get_stats(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  const auto run = int_param(request, "run", 0, 1'000'000);
  const auto after = int_param(request, "after", 0, 1'000'000'000);
  if (const auto format = request.param("format"); format && *format != "json") {
    if (*format == "csv") return get_stats_csv(api, id, request, run, after);
    raise(ErrorCode::invalid_parameter, "format: must be json or csv (got " + shown(*format) + ")",
          "format");
  }
  const int limit =
      int(int_param(request, "limit", 1, kMaxStatsLimit).value_or(kDefaultStatsLimit));
  if (request.param("cursor") && (run || after))
    raise(ErrorCode::invalid_parameter, "cursor: not with run or after", "cursor");
  if (!run && !after) return get_stats_pages(api, id, request, limit);
  if (run) {
    // A run the job does not have is a 404, as for runs/{run}/best, not an empty page.
    auto job = api.store.job(id);
    if (!job) raise_no_such_job(id);
    if (*run >= std::int64_t(job->runs.size()))
      raise(ErrorCode::not_found,
            "job " + std::to_string(id) + " has no run " + std::to_string(*run), "run");
  }
  auto stats = api.store.stats(id, run ? std::optional<int>(int(*run)) : std::nullopt,
                               after ? std::optional<int>(int(*after)) : std::nullopt, limit);
  if (!stats) raise_no_such_job(id);
  return json_response(200, stats_view(*stats));
}

// Holds a stream's place under the cap for as long as the transport keeps the stream.
class StreamSlot {
 public:
  explicit StreamSlot(std::shared_ptr<std::atomic<int>> count) : count_(std::move(count)) {}
  StreamSlot(const StreamSlot&) = delete;
  StreamSlot& operator=(const StreamSlot&) = delete;
  ~StreamSlot() { count_->fetch_sub(1); }

 private:
  std::shared_ptr<std::atomic<int>> count_;
};

HttpResponse get_events(ApiContext& api, const HttpRequest& request, const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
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
  if (!api.store.job_exists(id)) raise_no_such_job(id);
  // Each open stream holds one transport thread: past the cap, refuse rather than starve the API.
  if (api.streams->fetch_add(1) >= api.options.max_streams) {
    api.streams->fetch_sub(1);
    raise(ErrorCode::too_many_streams,
          "too many event streams open (" + std::to_string(api.options.max_streams) + ")");
  }
  auto slot = std::make_shared<StreamSlot>(api.streams);
  HttpResponse r;
  r.content_type = "text/event-stream";
  r.headers.emplace_back("Cache-Control", "no-cache");
  r.headers.emplace_back("X-Accel-Buffering", "no");
  JobStore* store = &api.store;
  EventHub* hub = &api.hub;
  const EventStreamOptions options = api.options.events;
  r.stream = [slot, store, hub, id, last, options](const ChunkWriter& write) {
    stream_job_events(*store, *hub, id, last, write, options);
  };
  return r;
}

}  // namespace

void add_stats_routes(Router& router, ApiContext& api) {
  router.add("GET", "/api/v1/jobs/{id}/stats", Access::token,
             [&api](const HttpRequest& r, const RouteParams& p) { return get_stats(api, r, p); });
  router.add("GET", "/api/v1/jobs/{id}/events", Access::token_or_query,
             [&api](const HttpRequest& r, const RouteParams& p) { return get_events(api, r, p); });
}

}  // namespace ala::daemon
