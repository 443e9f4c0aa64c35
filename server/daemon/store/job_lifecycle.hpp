// The life cycle of a job and its runs, decided once for every store. These are pure functions:
// a store reads the facts inside its transaction (a job's status, how its runs stand), asks
// here what follows, and writes the answer with its own SQL. Neither store decides a status, an
// event or how a score is shown by itself, so the two cannot drift apart (the JobStore contract
// tests check that they do not).
//
//   queued --claim--> running --every run released terminal--> completed | cancelled | failed
//   queued | running --cancel--> cancelled (queued runs at once, running ones when let go)
//
// The events each transition appends, in the order they are appended, come from here too.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ala/config/config.hpp"
#include "daemon/model/job_event.hpp"
#include "daemon/model/status.hpp"
#include "daemon/store/job_store.hpp"

namespace ala::daemon::lifecycle {

// --- Submission ---
// A new job is stored `queued`, with its runs queued, and these events.
std::vector<JobEvent> submitted(std::int64_t job);

// --- Claims ---
// A run taken by a claim, at the generation stored for it (0, or where its checkpoint is).
struct RunAt {
  int run = 0;
  int generation = 0;
};
// Whether a claim takes every open run of the job at once (lockstep) or its first queued run.
bool claims_whole_job(const JobConfig& config);
// Whether the claim starts the job (status running, started_at now).
bool claim_starts_job(Status job_status);
// The events of a claim: each run's start, in run order, then the job's if the claim started it.
std::vector<JobEvent> claimed(std::int64_t job, bool starts_job, std::span<const RunAt> runs);

// --- Releases ---
// The status a run let go as `requested` is stored with: a job cancelled meanwhile keeps no
// queued runs.
Status released_as(Status requested, Status job_status);
// Whether a run keeps its checkpoint in `run_status`: an open run resumes from it, a cancelled one
// when its job is extended; a completed run keeps only the continuation written as it completes
// at its limit (after its status), a failed one nothing.
bool keeps_checkpoint(Status run_status);
JobEvent released(std::int64_t job, int run, Status status, int generation);

// --- Cancel and delete ---
// What cancel() answers without writing, or nothing when the job is to be cancelled.
std::optional<CancelResult> cancel_refused(std::optional<Status> job_status);
// The events of a cancel: each queued run's, then the job's own unless it ended (job_ended).
std::vector<JobEvent> cancelled(std::int64_t job, std::span<const RunAt> queued_runs);
JobEvent cancel_without_end(std::int64_t job);
// What remove() answers without deleting, or nothing when the job is to be deleted.
std::optional<DeleteResult> delete_refused(std::optional<Status> job_status,
                                           std::int64_t runs_running);

// --- Extension ---
// What extend() answers without writing, or nothing when the job may go on. A cancelled job
// whose running runs are still being let go (`open_runs`) has not finished.
std::optional<ExtendResult> extend_refused(std::optional<Status> job_status,
                                           std::int64_t open_runs);
// Whether a run of a job being extended from `before` goes on: a cancelled run, or a completed
// one that stopped at its limit (neither solved where solving stops it, nor stopped with a
// solved sibling of a lockstep job).
bool extends_run(Status run_status, int generation, bool solved, const JobConfig& before);
// Whether the job goes on with `extending` of its `runs` runs: at least one, and all of them for
// a lockstep job (whose runs are claimed together).
bool extends_job(const JobConfig& before, std::size_t extending, std::size_t runs);
// The events of an extension: each run's return to the queue, then the job's.
std::vector<JobEvent> extended(std::int64_t job, std::span<const RunAt> runs);

// --- A job's end ---
// How a job's runs stand, counted by status.
struct RunTally {
  std::int64_t open = 0;  // queued or running
  std::int64_t cancelled = 0;
  std::int64_t failed = 0;
};
// The status the job ends with, or nothing while a run is open (or when it ended already).
std::optional<Status> job_end(Status job_status, bool already_finished, const RunTally& runs);
// The stored best is a score, a sum of ages over a genome's lives: shown as a mean age.
std::optional<double> shown_best(std::optional<std::int64_t> best_score, const JobConfig& config);
// The events of the job's end: its status, then `end`, the last of its log.
std::vector<JobEvent> ended(std::int64_t job, Status final, std::optional<std::int64_t> best_score,
                            const JobConfig& config);

// --- Reading ---
// The job's best run: the highest stored score, ties to the lower run.
void summarise_best(JobSummary& job);

}  // namespace ala::daemon::lifecycle
