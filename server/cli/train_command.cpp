#include "cli/train_command.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ala/input/input_error.hpp"
#include "ala/network/network_shape.hpp"
#include "ala/run/genome_file.hpp"
#include "ala/run/job.hpp"
#include "ala/run/thread_pool.hpp"
#include "cli/counted.hpp"
#include "cli/input_files.hpp"
#include "cli/job_output.hpp"
#include "cli/progress.hpp"
#include "cli/usage_error.hpp"

namespace ala::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};  // the signal that interrupted the job
extern "C" void on_interrupt(int signal) {
  g_signal = signal;
  g_interrupted = true;
}

std::string clock_time(double ms) {
  const auto total = static_cast<long long>(ms);
  char text[32];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld.%03lld", total / 3600000,
                total / 60000 % 60, total / 1000 % 60, total % 1000);
  return text;
}

void write_json(const fs::path& path, const json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

void print_table(const Job& job, const std::vector<JobOutputObserver::RunFigures>& figures,
                 double wall_ms) {
  const bool tests = !job.config().test_worlds.empty();
  std::printf("\n%-5s %-16s %11s %12s %9s%s\n", "Run", "Running time", "Generations", "Average age",
              "Best age", tests ? "  Test age  Test survived" : "");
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
  if (!n.further.empty() || !n.activations.empty()) {
    const json net = job_config_to_json(job.config())["network"];
    const json& act = net["activation"];  // one name, or one per layer
    std::printf("network: hidden %s, context %d, %s; %zu genes\n", net["hidden"].dump().c_str(),
                n.context, act.is_string() ? act.get<std::string>().c_str() : act.dump().c_str(),
                genome_length(n));
  }
  // So do declared internal variables beyond energy and maintenance (docs/bodies.md).
  const std::vector<VariableConfig>& vars = job.config().agent.variables;
  if (!vars.empty()) {
    std::string line;
    for (const VariableConfig& v : vars) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    " on %c (initial %g, max %g, cost %g, refill %g, regrowth delay %d)", v.cell,
                    v.initial, v.max, v.cost, v.refill, v.regrowth_delay);
      line += (line.empty() ? "" : "; ") + v.name + buf;
    }
    std::printf("variables: %s; %d network inputs\n", line.c_str(), n.inputs);
  }
  // And senses beyond the paper's (docs/generalisation.md), and worlds redrawn in training.
  const Senses& senses = job.config().agent.senses;
  if (!senses.paper())
    std::printf("senses: %s; %d network inputs\n", senses_to_json(senses).dump().c_str(), n.inputs);
  for (const WorldConfig& w : job.config().worlds)
    if (w.resample && w.resample->index == 0)
      std::printf("worlds: %d of %dx%d drawn anew every %s\n", w.resample->generator.count,
                  w.resample->generator.rows, w.resample->generator.cols,
                  w.resample->every == 1
                      ? "generation"
                      : (std::to_string(w.resample->every) + " generations").c_str());
}

// What train writes into its folder: anything else there is left alone, even with --force.
bool is_result_entry(const fs::path& name) {
  return name == "stats.jsonl" || name == "stats.csv" || name == "summary.json" ||
         name == "best.json" || name == "runs";
}

// Creates `out`, or checks that it is empty; with `force`, removes an earlier job's results from
// it first, so that no runs/R of the earlier job is left beside the new ones.
void prepare_out(const fs::path& out, bool force) {
  std::error_code ec;
  if (fs::exists(out, ec) && fs::is_directory(out, ec) && !fs::is_empty(out, ec)) {
    if (!force)
      throw UsageError("--out " + out.string() +
                       ": the folder is not empty (results of an earlier job?); give --force to "
                       "replace them, or another folder");
    for (const auto& entry : fs::directory_iterator(out, ec))
      if (is_result_entry(entry.path().filename())) fs::remove_all(entry.path(), ec);
    if (ec)
      throw UsageError(out.string() + ": cannot remove the earlier results (" + ec.message() + ")");
  }
  fs::create_directories(out / "runs", ec);
  if (ec) throw UsageError(out.string() + ": cannot create the folder (" + ec.message() + ")");
}

std::vector<std::uint8_t> read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path.string() + ": cannot be read");
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

// --resume DIR: the configuration of the job in DIR with the new limit, and its runs restored
// from their checkpoints (runs/R/checkpoint.bin). Figures go on from DIR/summary.json.
struct Resumed {
  std::shared_ptr<const JobConfig> config;
  std::vector<Run> runs;
  json previous_runs;
};

Resumed resume_from(const fs::path& dir, const std::string& max_generations) {
  const fs::path summary_path = dir / "summary.json";
  if (!fs::exists(summary_path))
    throw UsageError("--resume " + dir.string() + ": no summary.json there (not a job's folder?)");
  const json summary = read_json(summary_path.string());
  if (summary.value("interrupted", false))
    throw UsageError("--resume " + dir.string() +
                     ": the job there was interrupted; --resume takes a finished job further");
  if (max_generations.empty())
    throw UsageError("--resume needs --max-generations N, above the job's own");
  json raw = summary.at("config");
  const int before = raw.at("ga").at("max_generations").get<int>();
  const int n = integer_option("--max-generations", max_generations, before + 1, 1000000);
  raw["ga"]["max_generations"] = n;
  Resumed r;
  r.config = std::make_shared<const JobConfig>(job_config_from_json(raw, summary_path.string()));
  for (int k = 0; k < r.config->runs; ++k) {
    const fs::path file = dir / "runs" / std::to_string(k) / "checkpoint.bin";
    if (!fs::exists(file))
      throw UsageError(file.string() + ": missing (written by alad train since it can resume)");
    try {
      r.runs.push_back(Run::restore(r.config, k, read_bytes(file)));
    } catch (const InputError& e) {
      throw UsageError(file.string() + ": " + e.what());
    }
  }
  r.previous_runs = summary.at("runs");
  return r;
}

}  // namespace

void add_train_options(CLI::App& train, TrainOptions& o) {
  const std::string about =
      "Runs a training job (SPEC.md section 9; every field optional) on this machine and writes\n"
      "  DIR/stats.jsonl        every generation of every run, one JSON record a line\n"
      "  DIR/stats.csv          the same as CSV, with --csv\n"
      "  DIR/summary.json       the configuration with defaults filled in, one entry per run,\n"
      "                         and whether the job was interrupted\n"
      "  DIR/best.json          the job's best genome\n"
      "  DIR/runs/R/best.json   each run's best genome\n"
      "  DIR/runs/R/checkpoint.bin  each run's end, for --resume\n"
      "then prints a summary like the paper's Table 2 (with test worlds: the best genome's mean\n"
      "test age and the fraction of test lives that reached max_age; or, with --json, the\n"
      "summary as JSON).";
  // As before CLI11: an option given twice takes its last value (a script can append one).
  train.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  train.add_option("--config", o.config, "the job configuration (default: Table 1 of the paper)")
      ->type_name("JOB.json");
  train.add_option("--out", o.out, "where the results go: a new or empty folder")
      ->type_name("DIR")
      ->default_str("ala-out");
  train.add_option("--threads", o.threads, "evaluation threads (default: one per core)")
      ->type_name("N");
  train.add_flag("--json", o.json,
                 "print the summary as one JSON document on stdout instead of the table");
  train.add_flag("-q,--quiet", o.quiet, "no progress on stderr and no table (errors only)");
  train.add_flag("--force", o.force,
                 "replace the results of an earlier job in --out (other files stay)");
  train.add_flag("--csv", o.csv, "also write the statistics as CSV, DIR/stats.csv");
  train
      .add_option("--resume", o.resume,
                  "take the finished job in DIR on to --max-generations, from its checkpoints "
                  "(the result equals a job that had that many from the start)")
      ->type_name("DIR");
  train
      .add_option("--max-generations", o.max_generations,
                  "with --resume: the new ga.max_generations, above the job's own")
      ->type_name("N");
  train.footer(about +
               "\nCtrl-C stops between generations and still writes the results so far (exit "
               "code 130; SIGTERM 143).");
}

int train_main(const TrainOptions& o) {
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = o.threads.empty() ? cores : integer_option("--threads", o.threads, 1, 1024);
  // The file is read once ("-" is standard input), and its JSON kept to see whether it names
  // the job: without a name, the job is called after its file rather than Table 1's default.
  std::optional<Resumed> resumed;
  if (!o.resume.empty()) {
    if (!o.config.empty())
      throw UsageError("--resume takes the job's own configuration: no --config");
    resumed = resume_from(o.resume, o.max_generations);
  } else if (!o.max_generations.empty()) {
    throw UsageError("--max-generations goes with --resume (a new job sets ga.max_generations)");
  }
  const json raw = o.config.empty() ? json::object() : read_json(o.config);
  auto config = resumed ? resumed->config
                        : std::make_shared<const JobConfig>(
                              o.config.empty() ? JobConfig{} : job_config_from_json(raw, o.config));
  const std::string title =
      resumed ? "\"" + config->name + "\" from " + o.resume
      : o.config.empty() || raw.contains("name")
          ? "\"" + config->name + "\""
          : (o.config == "-" ? std::string("standard input") : o.config) + " (no name)";
  const fs::path out = resumed ? fs::path(o.resume) : fs::path(o.out);
  if (out.empty()) throw UsageError("--out needs a folder");
  if (!resumed) prepare_out(out, o.force);
  // A resumed job appends to its statistics (and to its CSV, if it has one).
  const auto mode = resumed ? std::ios::app : std::ios::trunc;
  std::ofstream stats(out / "stats.jsonl", std::ios::out | mode);
  if (!stats) throw UsageError((out / "stats.jsonl").string() + ": cannot be written");
  const bool with_csv = resumed ? fs::exists(out / "stats.csv") : o.csv;
  std::ofstream csv;
  if (with_csv) {
    csv.open(out / "stats.csv", std::ios::binary | std::ios::out | mode);
    if (!csv) throw UsageError((out / "stats.csv").string() + ": cannot be written");
  }

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  ThreadPool pool(threads);
  std::ostringstream discarded;  // --quiet: progress goes nowhere
  Progress progress(o.quiet ? static_cast<std::ostream&>(discarded) : std::cerr,
                    !o.quiet && isatty(STDERR_FILENO) != 0, config->runs,
                    config->ga.max_generations);
  const double start = now_ms();
  JobOutputObserver observer(stats, progress, config->runs, start, g_interrupted);
  if (with_csv) observer.also_csv(csv, !config->test_worlds.empty(), !resumed);
  if (resumed)
    for (const json& r : resumed->previous_runs)
      observer.continue_from(r.at("run").get<int>(), r.at("mean").get<double>(),
                             r.at("agent_steps").get<std::uint64_t>(),
                             r.at("wall_ms").get<double>());
  Job job = resumed ? Job(config, std::move(resumed->runs)) : Job(config);
  if (!o.quiet)
    std::fprintf(stderr,
                 "training %s: %s, population %zu, up to %s, %s\n"
                 "optimiser: %s\n",
                 title.c_str(), counted(config->runs, "run").c_str(), population_size(*config),
                 counted(config->ga.max_generations, "generation").c_str(),
                 counted(threads, "thread").c_str(), describe_optimiser(*config).c_str());
  job.run_to_end(pool, observer, now_ms);
  const double wall_ms = now_ms() - start;
  progress.finish();
  stats.flush();
  if (with_csv) {
    csv.flush();
    if (!csv) throw std::runtime_error((out / "stats.csv").string() + ": cannot be written");
  }

  json runs = json::array();
  std::uint64_t agent_steps = 0;
  int solved = 0;
  for (const Run& r : job.runs()) {
    const auto& f = observer.figures()[std::size_t(r.index())];
    runs.push_back(run_summary(r, f));
    agent_steps += f.agent_steps;
    solved += r.solved() ? 1 : 0;
    fs::create_directories(out / "runs" / std::to_string(r.index()));
    write_json(out / "runs" / std::to_string(r.index()) / "best.json",
               to_json(genome_file(*config, r)));
    // What --resume goes on from: a run that stopped at its limit, as it would stand with a
    // higher one (Run::continuation); any other as it ended.
    write_bytes(out / "runs" / std::to_string(r.index()) / "checkpoint.bin",
                r.at_limit() ? r.continuation() : r.checkpoint());
  }
  const json summary = {{"config", job_config_to_json(*config)},
                        {"runs", runs},
                        {"interrupted", g_interrupted.load()}};
  write_json(out / "summary.json", summary);
  if (const int best = job.best_run(); best >= 0)
    write_json(out / "best.json", to_json(genome_file(*config, job.runs()[std::size_t(best)])));

  if (o.json) {
    // summary.json, and the job's totals: what a script would otherwise read off the table.
    json doc = summary;
    doc["out"] = out.string();
    doc["best"] = job.best_run() >= 0 ? json(job.runs()[std::size_t(job.best_run())].best().fitness)
                                      : json(nullptr);
    doc["best_run"] = job.best_run() >= 0 ? json(job.best_run()) : json(nullptr);
    doc["solved"] = solved;
    doc["agent_steps"] = agent_steps;
    doc["wall_ms"] = wall_ms;
    std::cout << doc.dump() << std::endl;
  } else if (!o.quiet) {
    print_table(job, observer.figures(), wall_ms);
    std::printf("results in %s\n", out.string().c_str());
  }
  if (g_interrupted) {
    std::fprintf(stderr, "interrupted: the results so far are in %s\n", out.string().c_str());
    return 128 + g_signal.load();  // the shell's convention: 130 for SIGINT
  }
  return 0;
}

}  // namespace ala::cli
