// The ceiling of a job's worlds: how many of its test (or training) worlds an agent that knew
// each world could live in to max_age, and how many an agent with only the paper's senses could
// at most (survival_bound.hpp). The searches are pure CPU work done on the request's thread, once
// per job and set of worlds: a job's configuration never changes, so the answer is kept in memory
// and every later request (the dashboard asks on each refresh) is served from there.
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/life/survival_bound.hpp"
#include "daemon/http/request_parsing.hpp"
#include "daemon/http/routes.hpp"
#include "daemon/http/views.hpp"

namespace ala::daemon {
namespace {

using nlohmann::json;

// The answer for one job's worlds, as the route shows it.
json ceiling_of(std::vector<WorldConfig> worlds, const AgentConfig& agent, const char* set) {
  // The single `world` has no start of its own: agent.start applies (as in a life). A random
  // start is not searched: the bound is for the world's configured start, as `alad worlds` does.
  for (WorldConfig& w : worlds)
    if (!w.start) w.start = std::pair{agent.start_row, agent.start_col};
  int survivable = 0, for_ever = 0, undecided = 0;
  for (const WorldConfig& w : worlds) {
    const SurvivalVerdict v = can_survive(w, agent);
    survivable += v.survivable;
    for_ever += v.for_ever;
    undecided += !v.decided;
  }
  const double n = double(worlds.size());
  json out = {{"set", set},
              {"worlds", worlds.size()},
              {"max_age", agent.max_age},
              {"survivable", survivable},
              {"fraction", survivable / n},
              {"for_ever", for_ever},
              {"undecided", undecided},
              {"blind", nullptr}};
  // The blind bound compares the worlds cell by cell: it needs one size and topology.
  bool same = true;
  for (const WorldConfig& w : worlds)
    same = same && w.topology == worlds[0].topology && w.layout.size() == worlds[0].layout.size() &&
           w.layout[0].size() == worlds[0].layout[0].size();
  if (same) {
    const BlindBound b = blind_bound(worlds, agent);
    out["blind"] = {
        {"survivable", b.survivable}, {"fraction", b.survivable / n}, {"decided", b.decided}};
  }
  return out;
}

// The answers computed so far, by (job, test worlds?). A request that finds the answer being
// computed by another waits for it rather than computing it again. Thread-safe.
class CeilingCache {
 public:
  template <class Compute>
  json get(std::int64_t job, bool test, Compute&& compute) {
    const std::pair key{job, test};
    std::promise<json> promise;
    std::unique_lock lock(mu_);
    if (auto it = answers_.find(key); it != answers_.end()) {
      const std::shared_future<json> answer = it->second;
      lock.unlock();
      return answer.get();
    }
    // Job ids are never reused, so an entry is never stale; the oldest jobs go first.
    if (answers_.size() >= kMaxEntries) answers_.erase(answers_.begin());
    answers_.emplace(key, promise.get_future().share());
    lock.unlock();
    try {
      json value = compute();
      promise.set_value(value);
      return value;
    } catch (...) {
      promise.set_exception(std::current_exception());
      lock.lock();
      answers_.erase(key);
      throw;
    }
  }

 private:
  static constexpr std::size_t kMaxEntries = 4096;
  std::mutex mu_;
  std::map<std::pair<std::int64_t, bool>, std::shared_future<json>> answers_;  // guarded by mu_
};

HttpResponse get_ceiling(ApiContext& api, CeilingCache& cache, const HttpRequest& request,
                         const RouteParams& params) {
  const std::int64_t id = job_id_param(params);
  bool test = true;
  if (const auto w = request.param("worlds")) {
    if (*w != "test" && *w != "training")
      raise(ErrorCode::invalid_parameter,
            "worlds: must be \"test\" or \"training\" (got " + shown(*w) + ")", "worlds");
    test = *w == "test";
  }
  // Asked every time: a deleted job's answer is still in the cache.
  if (!api.store.job_exists(id)) raise_no_such_job(id);
  json answer = cache.get(id, test, [&] {
    auto job = api.store.job(id);
    if (!job) raise_no_such_job(id);
    const JobConfig& config = *job->config;
    if (test && config.test_worlds.empty())
      raise(ErrorCode::invalid_parameter,
            "worlds: the job has no test worlds (ask for its training worlds with "
            "?worlds=training)",
            "worlds");
    // Training worlds redrawn during training (resample_every) count as their first draw,
    // the layout the configuration lists.
    return test ? ceiling_of(config.test_worlds, config.agent, "test")
                : ceiling_of(training_worlds(config), config.agent, "training");
  });
  return json_response(200, answer);
}

}  // namespace

void add_ceiling_routes(Router& router, ApiContext& api) {
  auto cache = std::make_shared<CeilingCache>();
  router.add("GET", "/api/v1/jobs/{id}/ceiling", Access::token,
             [&api, cache](const HttpRequest& r, const RouteParams& p) {
               return get_ceiling(api, *cache, r, p);
             });
}

}  // namespace ala::daemon
