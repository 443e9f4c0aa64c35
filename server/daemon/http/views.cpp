#include "daemon/http/views.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "ala/config/config.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/generation_stats.hpp"
#include "ala/run/genome_file.hpp"
#include "daemon/http/study_views.hpp"

namespace ala::daemon {
namespace {
// Wall times to the microsecond: more digits are noise from the clock, not information.
std::optional<double> rounded_ms(std::optional<double> ms) {
  if (!ms) return ms;
  return std::round(*ms * 1000.0) / 1000.0;
}
}  // namespace

using nlohmann::json;

HttpResponse json_response(int status, const json& body) {
  HttpResponse r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, json::error_handler_t::replace);
  return r;
}

json to_json(const JobSummary& job) {
  auto opt = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  // Stored best fitness is a score (a sum of ages over a genome's lives): shown as a mean age.
  const int scale = fitness_scale(*job.config);
  auto age = [&](const std::optional<int>& v) {
    return v ? age_to_json(double(*v) / scale) : json(nullptr);
  };
  json runs = json::array();
  for (const RunSummary& r : job.runs) {
    runs.push_back({{"run", r.run},
                    {"seed", r.seed},
                    {"status", to_string(r.status)},
                    {"generation", r.generation},
                    {"best", age(r.best)},
                    {"mean", opt(r.mean)},
                    {"solved", r.solved},
                    {"started_at", opt(r.started_at)},
                    {"finished_at", opt(r.finished_at)},
                    {"wall_ms", opt(rounded_ms(r.wall_ms))}});
  }
  json j = {{"id", job.id},
            {"name", job.name},
            {"status", to_string(job.status)},
            {"config", job_config_to_json(*job.config)},
            {"created_at", job.created_at},
            {"started_at", opt(job.started_at)},
            {"finished_at", opt(job.finished_at)},
            {"queue_position", opt(job.queue_position)},
            {"runs", std::move(runs)},
            {"best", age(job.best)},
            {"best_run", opt(job.best_run)}};
  if (job.error) j["error"] = *job.error;
  if (job.study) j["study"] = study_tag_view(*job.study);
  return j;
}

json job_summary_view(const JobSummary& job) {
  auto opt = [](const auto& v) { return v ? json(*v) : json(nullptr); };
  int solved = 0, generation = 0;
  for (const RunSummary& r : job.runs) {
    solved += r.solved ? 1 : 0;
    generation = std::max(generation, r.generation);
  }
  json j = {{"id", job.id},
            {"name", job.name},
            {"status", to_string(job.status)},
            {"tags", job.config->tags},
            {"created_at", job.created_at},
            {"started_at", opt(job.started_at)},
            {"finished_at", opt(job.finished_at)},
            {"runs", job.runs.size()},
            {"solved", solved},
            {"generation", generation},
            {"max_generations", job.config->ga.max_generations},
            {"best", job.best ? age_to_json(double(*job.best) / fitness_scale(*job.config))
                              : json(nullptr)}};
  if (job.study) j["study"] = study_tag_view(*job.study);
  return j;
}

json job_list_view(const std::vector<JobSummary>& jobs, int limit, bool summary) {
  json list = json::array();
  const std::size_t shown = std::min(jobs.size(), std::size_t(limit));
  for (std::size_t i = 0; i < shown; ++i)
    list.push_back(summary ? job_summary_view(jobs[i]) : to_json(jobs[i]));
  json next = nullptr;
  if (jobs.size() > shown) next = jobs[shown - 1].id;
  return {{"jobs", std::move(list)}, {"next_before", next}};
}

json stats_view(const std::vector<GenerationStats>& stats) {
  json list = json::array();
  for (const GenerationStats& s : stats) list.push_back(to_json(s));
  return {{"stats", std::move(list)}};
}

json genome_view(const StoredGenome& g, std::int64_t job) {
  GenomeFile file;
  file.network = NetworkShape::from(g.config->network);
  file.genes = g.genes;
  file.fitness = double(g.fitness) / fitness_scale(*g.config);  // the score as a mean age
  file.job = job;
  file.run = g.run;
  file.generation = g.generation;
  file.origin = *g.config;
  return to_json(file);
}

}  // namespace ala::daemon
