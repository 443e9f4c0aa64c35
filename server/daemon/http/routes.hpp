// The API's routes, registered by resource (and the API's own description): each add_*_routes()
// puts its resource's routes on the router, with handlers that read and write through the store and
// tell the scheduler about new or cancelled work. Handlers parse with request_parsing.hpp, answer
// with views.hpp and fail by throwing ApiError. None touches SQL or cpp-httplib. The context is
// shared by every handler, from many transport threads at once.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "daemon/http/router.hpp"
#include "daemon/jobs/event_hub.hpp"
#include "daemon/jobs/event_stream.hpp"
#include "daemon/jobs/metrics.hpp"
#include "daemon/jobs/scheduler.hpp"
#include "daemon/store/job_store.hpp"
#include "daemon/store/sqlite/storage_health.hpp"
#include "study/study.hpp"

namespace ala::daemon {

enum class Readiness { starting, ready, stopping };

struct ApiOptions {
  std::optional<std::string> token;  // when set, /api/ and /metrics need it
  int max_streams = 32;              // concurrent event streams; 503 past it
  std::size_t max_body = 1 << 20;    // bytes; the transport enforces it before routing too
  int max_json_depth = 32;
  std::chrono::milliseconds cancel_wait{5000};  // how long cancel waits for running runs
  EventStreamOptions events;
  // When set, /readyz and the writes answer 503 while it reports a problem.
  StorageHealth* health = nullptr;
  study::StudyLimits studies;  // the most jobs and runs one study may make
};

// What the handlers work with. Thread-safe: every member is.
struct ApiContext {
  JobStore& store;
  Scheduler& scheduler;
  EventHub& hub;
  Metrics& metrics;
  const ApiOptions& options;
  const std::atomic<Readiness>& readiness;
  // Event streams open now; shared with the streams, which may outlive a request.
  std::shared_ptr<std::atomic<int>> streams;
};

// /api/v1/defaults, /api/v1/jobs (list, submit), /api/v1/jobs/{id} (get, delete), .../cancel
void add_job_routes(Router& router, ApiContext& context);
// /api/v1/jobs/{id}/stats and /api/v1/jobs/{id}/events (Server-Sent Events)
void add_stats_routes(Router& router, ApiContext& context);
// /api/v1/jobs/{id}/best, .../best/life, .../runs/{run}/best, /api/v1/evaluate
void add_genome_routes(Router& router, ApiContext& context);
// /api/v1/jobs/{id}/ceiling: the most of a job's worlds any agent could live in
void add_ceiling_routes(Router& router, ApiContext& context);
// /api/v1/studies (list, submit), /api/v1/studies/{id} (get, delete), .../cancel, .../*.csv
void add_study_routes(Router& router, ApiContext& context);
// /livez, /readyz, /metrics
void add_health_routes(Router& router, ApiContext& context);
// /api/v1/openapi.json, /api/v1/version
void add_meta_routes(Router& router, ApiContext& context);

}  // namespace ala::daemon
