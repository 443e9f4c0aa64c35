#include "cli/train_command.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "ala/genome_file.hpp"
#include "ala/job.hpp"
#include "ala/network_shape.hpp"
#include "ala/thread_pool.hpp"
#include "cli/arguments.hpp"
#include "cli/input_files.hpp"
#include "cli/progress.hpp"

namespace ala::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kUsage = R"(usage: alad train [--config JOB.json] [--out DIR] [--threads N]

Runs a training job (SPEC.md section 9; every field optional) on this machine and writes
  DIR/stats.jsonl        every generation of every run, one JSON record a line
  DIR/summary.json       the configuration with defaults filled in (generated worlds as the
                         layouts used), and one entry per run
  DIR/best.json          the job's best genome
  DIR/runs/R/best.json   each run's best genome
then prints a summary like the paper's Table 2 (with test worlds: the best genome's mean test
age and the fraction of test lives that reached max_age).

  --config JOB.json  the job configuration (default: Table 1 of the paper)
  --out DIR          where the results go (default: ala-out)
  --threads N        evaluation threads (default: one per core)
Ctrl-C stops between generations and still writes the results so far (exit code 1).
)";

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

std::string clock_time(double ms) {
  const auto total = static_cast<long long>(ms);
  char text[32];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld.%03lld", total / 3600000,
                total / 60000 % 60, total / 1000 % 60, total % 1000);
  return text;
}

// Streams statistics to stats.jsonl and the progress display, and keeps each run's figures.
class TrainObserver : public JobObserver {
 public:
  struct RunFigures {
    GenerationStats last;
    std::uint64_t agent_steps = 0;
    double wall_ms = 0;
  };

  TrainObserver(std::ofstream& stats, Progress& progress, int runs, double start_ms)
      : stats_(stats), progress_(progress), figures_(std::size_t(runs)), start_ms_(start_ms) {}

  void on_generation(const GenerationStats& s) override {
    stats_ << to_json(s).dump() << '\n';
    RunFigures& f = figures_[std::size_t(s.run)];
    f.last = s;
    f.agent_steps += s.agent_steps;
    f.wall_ms = now_ms() - start_ms_;
    progress_.update(s);
  }
  void on_run_finished(const Run& r) override { progress_.run_finished(r.index(), r.solved()); }
  bool stop_requested() override { return g_interrupted; }

  const std::vector<RunFigures>& figures() const { return figures_; }

 private:
  std::ofstream& stats_;
  Progress& progress_;
  std::vector<RunFigures> figures_;
  double start_ms_;
};

GenomeFile genome_file(const JobConfig& c, const Run& r) {
  GenomeFile g;
  g.network = NetworkShape::from(c.network);
  g.genes = r.best().genes;
  g.fitness = r.best_age();
  if (r.best_test()) {
    g.test_mean = r.best_test()->mean;
    g.test_survived = r.best_test()->survived;
  }
  g.run = r.index();
  g.generation = r.best().generation;
  return g;
}

void write_json(const fs::path& path, const json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

void print_table(const Job& job, const std::vector<TrainObserver::RunFigures>& figures,
                 double wall_ms) {
  const bool tests = !job.config().test_worlds.empty();
  std::printf("\n%-5s %-16s %11s %12s %9s%s\n", "Run", "Running time", "Generations",
              "Average age", "Best age", tests ? "  Test age  Test survived" : "");
  std::uint64_t steps = 0;
  int solved = 0;
  for (const Run& r : job.runs()) {
    const auto& f = figures[std::size_t(r.index())];
    std::printf("%-5d %-16s %11d %12.3f %9g", r.index(), clock_time(f.wall_ms).c_str(),
                r.generation(), f.last.mean, r.best_age());
    if (tests && r.best_test())
      std::printf("  %8.3f  %12.1f%%", r.best_test()->mean, 100.0 * r.best_test()->survived);
    std::printf("\n");
    steps += f.agent_steps;
    solved += r.solved() ? 1 : 0;
  }
  std::printf("\nsolved %d of %zu runs; wall time %.2f s; %llu agent-steps, %.3g agent-steps/s\n",
              solved, job.runs().size(), wall_ms / 1000.0, (unsigned long long)steps,
              wall_ms > 0 ? double(steps) / (wall_ms / 1000.0) : 0.0);
  // A network other than the paper's one hidden layer says what it was (the paper's stays quiet).
  const NetworkConfig& n = job.config().network;
  if (!n.further.empty())
    std::printf("network: hidden %s, context %d, %s; %zu genes\n",
                job_config_to_json(job.config())["network"]["hidden"].dump().c_str(), n.context,
                to_string(n.activation), genome_length(n));
}

}  // namespace

int train_main(const std::vector<std::string>& args) {
  const auto opts = Arguments::parse(
      args, {{"config"}, {"out"}, {"threads"}, {"help", false}});
  if (opts.has("help")) {
    std::cout << kUsage;
    return 0;
  }
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = opts.integer("threads", 1, 1024).value_or(cores);
  auto config = std::make_shared<const JobConfig>(
      opts.value("config") ? read_job_config(*opts.value("config")) : JobConfig{});
  const fs::path out = opts.value("out").value_or("ala-out");

  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw UsageError(out.string() + ": cannot create the folder (" + ec.message() + ")");
  std::ofstream stats(out / "stats.jsonl");
  if (!stats) throw UsageError((out / "stats.jsonl").string() + ": cannot be written");

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  ThreadPool pool(threads);
  Progress progress(std::cerr, isatty(STDERR_FILENO) != 0, config->runs,
                    config->ga.max_generations);
  const double start = now_ms();
  TrainObserver observer(stats, progress, config->runs, start);
  Job job(config);
  std::fprintf(stderr,
               "training \"%s\": %d runs, population %zu, up to %d generations, %d threads\n"
               "optimiser: %s\n",
               config->name.c_str(), config->runs, population_size(*config),
               config->ga.max_generations, threads, describe_optimiser(*config).c_str());
  job.run_to_end(pool, observer, now_ms);
  const double wall_ms = now_ms() - start;
  progress.finish();
  stats.flush();

  json runs = json::array();
  for (const Run& r : job.runs()) {
    const auto& f = observer.figures()[std::size_t(r.index())];
    json entry = {{"run", r.index()},
                  {"seed", r.seed()},
                  {"generations", r.generation()},
                  {"solved", r.solved()},
                  {"best", age_to_json(r.best_age())},
                  {"mean", f.last.mean},
                  {"agent_steps", f.agent_steps},
                  {"wall_ms", f.wall_ms}};
    if (r.best_test()) {
      entry["test_mean"] = r.best_test()->mean;
      entry["test_survived"] = r.best_test()->survived;
    }
    runs.push_back(std::move(entry));
    fs::create_directories(out / "runs" / std::to_string(r.index()));
    write_json(out / "runs" / std::to_string(r.index()) / "best.json",
               to_json(genome_file(*config, r)));
  }
  write_json(out / "summary.json", {{"config", job_config_to_json(*config)}, {"runs", runs}});
  if (const int best = job.best_run(); best >= 0)
    write_json(out / "best.json", to_json(genome_file(*config, job.runs()[std::size_t(best)])));

  print_table(job, observer.figures(), wall_ms);
  std::printf("results in %s\n", out.string().c_str());
  if (g_interrupted) {
    std::fprintf(stderr, "interrupted: the results so far are in %s\n", out.string().c_str());
    return 1;
  }
  return 0;
}

}  // namespace ala::cli
