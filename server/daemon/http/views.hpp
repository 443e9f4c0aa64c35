// The JSON views of the API (docs/api.md): how a job, a list of jobs, statistics and a stored
// genome look on the wire, built from the store's typed values. The one place in the daemon where
// those values become JSON. Pure functions: thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "ala/run/generation_stats.hpp"
#include "daemon/http/http_message.hpp"
#include "daemon/store/job_store.hpp"

namespace ala::daemon {

// A JSON response; invalid UTF-8 in strings is replaced, never thrown on.
HttpResponse json_response(int status, const nlohmann::json& body);

// The JSON of a job.
nlohmann::json to_json(const JobSummary& job);
// {"jobs": [...], "next_before": id or null}; `limit` is the page size asked for, `jobs` may hold
// one more (then there is a next page and next_before is set).
// `summary`: each job in its light form (job_summary_view), without configuration and runs.
nlohmann::json job_list_view(const std::vector<JobSummary>& jobs, int limit, bool summary = false);
// A job at a glance, for lists: its name, status, tags and times, how many runs and how many
// solved, the furthest generation and the best age.
nlohmann::json job_summary_view(const JobSummary& job);
// {"stats": [...]}
nlohmann::json stats_view(const std::vector<GenerationStats>& stats);
// The genome file of a stored best genome (SPEC section 10), naming its job, run and generation.
nlohmann::json genome_view(const StoredGenome& g, std::int64_t job);

}  // namespace ala::daemon
