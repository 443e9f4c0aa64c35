// What `alad train` and `alad study` keep of a job while it runs and write when it ends: the
// observer that streams every generation to stats.jsonl (and stats.csv, when asked) and the
// progress display and keeps each
// run's figures, and a run's best genome as a genome file (its fitness as an age, with its test
// results when the job has test worlds). Not thread-safe: the one thread driving the Job uses it.
#pragma once

#include <atomic>
#include <cstdint>
#include <fstream>

#include <nlohmann/json.hpp>
#include <vector>

#include "ala/run/genome_file.hpp"
#include "ala/run/job.hpp"
#include "cli/progress.hpp"

namespace ala::cli {

// A monotonic clock in milliseconds (the core's Clock).
double now_ms();

class JobOutputObserver : public JobObserver {
 public:
  struct RunFigures {
    GenerationStats last;
    std::uint64_t agent_steps = 0;
    double wall_ms = 0;  // from the job's start to this run's last generation
  };

  // `interrupted` is read between generations: true stops every run where it is.
  JobOutputObserver(std::ofstream& stats, Progress& progress, int runs, double start_ms,
                    const std::atomic<bool>& interrupted)
      : stats_(stats),
        progress_(progress),
        figures_(std::size_t(runs)),
        start_ms_(start_ms),
        wall_before_(std::size_t(runs), 0.0),
        interrupted_(interrupted) {}

  // Writes every generation to `csv` too (generation_csv.hpp; the header line at once), with
  // the test columns when `tests`.
  void also_csv(std::ostream& csv, bool tests, bool header = true);
  // A run resumed from a job's folder: its figures go on from what the folder's summary says.
  void continue_from(int run, double mean, std::uint64_t agent_steps, double wall_ms);

  void on_generation(const GenerationStats& s) override;
  void on_run_finished(const Run& r) override { progress_.run_finished(r.index(), r.solved()); }
  bool stop_requested() override { return interrupted_; }

  const std::vector<RunFigures>& figures() const { return figures_; }

 private:
  std::ofstream& stats_;
  std::ostream* csv_ = nullptr;
  bool csv_tests_ = false;
  Progress& progress_;
  std::vector<RunFigures> figures_;
  double start_ms_;
  std::vector<double> wall_before_;  // per run: the wall time of the job it goes on from
  const std::atomic<bool>& interrupted_;
};

// Run `r`'s line of summary.json: seed, generations, solved, best age, the last generation's
// mean, agent-steps, wall time, and the best genome's test-world figures when there are some.
nlohmann::json run_summary(const Run& r, const JobOutputObserver::RunFigures& f);

// Run `r`'s best genome so far as a genome file (SPEC section 10).
GenomeFile genome_file(const JobConfig& c, const Run& r);

}  // namespace ala::cli
