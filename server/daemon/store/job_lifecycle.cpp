#include "daemon/store/job_lifecycle.hpp"

namespace ala::daemon::lifecycle {

std::vector<JobEvent> submitted(std::int64_t job) {
  return {job_status_event(job, Status::queued)};
}

bool claims_whole_job(const JobConfig& config) {
  return config.stop_when_solved == StopWhenSolved::job;
}

bool claim_starts_job(Status job_status) { return job_status == Status::queued; }

std::vector<JobEvent> claimed(std::int64_t job, bool starts_job, std::span<const RunAt> runs) {
  std::vector<JobEvent> events;
  for (const RunAt& r : runs)
    events.push_back(run_status_event(job, r.run, Status::running, r.generation));
  if (starts_job) events.push_back(job_status_event(job, Status::running));
  return events;
}

Status released_as(Status requested, Status job_status) {
  if (requested == Status::queued && job_status == Status::cancelled) return Status::cancelled;
  return requested;
}

bool keeps_checkpoint(Status run_status) {
  return !is_terminal(run_status) || run_status == Status::cancelled;
}

JobEvent released(std::int64_t job, int run, Status status, int generation) {
  return run_status_event(job, run, status, generation);
}

std::optional<CancelResult> cancel_refused(std::optional<Status> job_status) {
  if (!job_status) return CancelResult::not_found;
  if (*job_status == Status::cancelled) return CancelResult::already_cancelled;
  if (is_terminal(*job_status)) return CancelResult::finished;
  return std::nullopt;
}

std::vector<JobEvent> cancelled(std::int64_t job, std::span<const RunAt> queued_runs) {
  std::vector<JobEvent> events;
  for (const RunAt& r : queued_runs)
    events.push_back(run_status_event(job, r.run, Status::cancelled, r.generation));
  return events;
}

JobEvent cancel_without_end(std::int64_t job) { return job_status_event(job, Status::cancelled); }

std::optional<DeleteResult> delete_refused(std::optional<Status> job_status,
                                           std::int64_t runs_running) {
  if (!job_status) return DeleteResult::not_found;
  if (*job_status == Status::running || runs_running > 0) return DeleteResult::running;
  return std::nullopt;
}

std::optional<ExtendResult> extend_refused(std::optional<Status> job_status,
                                           std::int64_t open_runs) {
  if (!job_status) return ExtendResult::not_found;
  if (!is_terminal(*job_status) || open_runs > 0) return ExtendResult::not_finished;
  if (*job_status == Status::failed) return ExtendResult::failed;
  return std::nullopt;
}

bool extends_run(Status run_status, int generation, bool solved, const JobConfig& before) {
  if (run_status == Status::cancelled) return true;
  if (run_status != Status::completed || generation < before.ga.max_generations) return false;
  return !(solved && before.stop_when_solved != StopWhenSolved::never);
}

bool extends_job(const JobConfig& before, std::size_t extending, std::size_t runs) {
  if (extending == 0) return false;
  return !claims_whole_job(before) || extending == runs;
}

std::vector<JobEvent> extended(std::int64_t job, std::span<const RunAt> runs) {
  std::vector<JobEvent> events;
  for (const RunAt& r : runs)
    events.push_back(run_status_event(job, r.run, Status::queued, r.generation));
  events.push_back(job_status_event(job, Status::queued));
  return events;
}

std::optional<Status> job_end(Status job_status, bool already_finished, const RunTally& runs) {
  if (already_finished || runs.open > 0) return std::nullopt;
  if (job_status == Status::cancelled || runs.cancelled > 0) return Status::cancelled;
  if (runs.failed > 0) return Status::failed;
  return Status::completed;
}

std::optional<double> shown_best(std::optional<std::int64_t> best_score, const JobConfig& config) {
  if (!best_score) return std::nullopt;
  return double(*best_score) / double(fitness_scale(config));
}

std::vector<JobEvent> ended(std::int64_t job, Status final, std::optional<std::int64_t> best_score,
                            const JobConfig& config) {
  return {job_status_event(job, final), end_event(job, final, shown_best(best_score, config))};
}

void summarise_best(JobSummary& job) {
  job.best.reset();
  job.best_run.reset();
  for (const RunSummary& r : job.runs) {
    if (r.best && (!job.best || *r.best > *job.best)) {
      job.best = r.best;
      job.best_run = r.run;
    }
  }
}

}  // namespace ala::daemon::lifecycle
