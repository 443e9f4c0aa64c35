#include "cli/study_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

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
#include "study/study.hpp"
#include "study/study_result.hpp"

namespace ala::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;
using study::RunOutcome;
using study::Study;
using study::StudyResult;

constexpr const char* kUsage =
    R"(usage: alad study --config STUDY.json [--out DIR] [--threads N] [--compare A,B]
                  [--max-runs N] [--max-jobs N] [--json] [-q | --quiet] [--force]

Runs a study (docs/studies.md): a base job, named variants laid over it, an optional grid of
values, and seeds per variant, every run with its own seed. The whole study is checked first;
a bad one is refused with the field named and nothing is written. Then every job runs, one
after the other, and the results go to
  DIR/study.json          the study (defaults filled in), its plan (arms, jobs, seeds), the result
  DIR/study.csv           the result, one row per arm
  DIR/comparisons.csv     Fisher's exact test for every pair of arms
  DIR/runs.csv            every run: arm, job, seed, solved, generations, best age, ...
  DIR/jobs/J/             job J as `alad train` writes it (stats.jsonl, summary.json with the
                          job's study tag, best.json)
then prints a table of the arms and the verdict for the compared pair.

  --config STUDY.json  the study (required)
  --out DIR            where the results go (default: ala-study); must be new or empty
  --threads N          evaluation threads (default: one per core)
  --compare A,B        the two arms of the verdict (default: the study's compare, else the
                       first two arms)
  --max-runs N         refuse a study of more runs (default 10000)
  --max-jobs N         refuse a study of more jobs (default 1000)
  --json               print study.json (with out, wall_ms, interrupted) on stdout instead of
                       the table
  -q, --quiet          no progress on stderr and no table (errors only)
  --force              replace the results of an earlier study in --out (other files stay)
Ctrl-C stops between generations and still writes the result so far (exit code 130; SIGTERM
143).
)";

// study's own arguments, which main hands on unparsed: "--name value" or "--name=value", the
// last one given wins; --help and the flags take no value.
struct StudyArguments {
  bool help = false;
  bool json = false;
  bool quiet = false;
  bool force = false;
  std::map<std::string, std::string> values;

  std::optional<std::string> value(const std::string& name) const {
    auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  }
  std::optional<int> integer(const std::string& name, int lo, int hi) const {
    auto v = value(name);
    if (!v) return std::nullopt;
    return integer_option("--" + name, *v, lo, hi);
  }
};

StudyArguments parse_study_arguments(const std::vector<std::string>& args) {
  static const char* const kNames[] = {"config",  "out",      "threads",
                                       "compare", "max-runs", "max-jobs"};
  StudyArguments out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      out.help = true;
      continue;
    }
    if (arg == "--json" || arg == "--quiet" || arg == "-q" || arg == "--force") {
      (arg == "--json" ? out.json : arg == "--force" ? out.force : out.quiet) = true;
      continue;
    }
    if (!arg.starts_with("--") || arg.size() == 2)
      throw UsageError("unexpected argument '" + arg + "' (see alad study --help)");
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    if (std::find(std::begin(kNames), std::end(kNames), name) == std::end(kNames))
      throw UsageError("unknown option '--" + name + "' (see alad study --help)");
    if (inline_value) {
      out.values[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      out.values[name] = args[++i];
    } else {
      throw UsageError("option '--" + name + "' needs a value");
    }
  }
  return out;
}

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};  // the signal that interrupted the study
extern "C" void on_study_interrupt(int signal) {
  g_signal = signal;
  g_interrupted = true;
}

// What a study writes into its folder: anything else there is left alone, even with --force.
bool is_result_entry(const fs::path& name) {
  return name == "study.json" || name == "study.csv" || name == "comparisons.csv" ||
         name == "runs.csv" || name == "jobs";
}

template <class Json>
void write_text(const fs::path& path, const Json& j) {
  std::ofstream out(path);
  if constexpr (std::is_same_v<Json, std::string>)
    out << j;
  else
    out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path.string() + ": cannot be written");
}

// "A,B" where A and B are arm labels; labels may hold commas themselves (two grid fields), so
// every comma is tried.
std::pair<int, int> compare_option(const Study& s, const std::string& text) {
  for (std::size_t at = text.find(','); at != std::string::npos; at = text.find(',', at + 1)) {
    const int a = s.find_arm(text.substr(0, at)), b = s.find_arm(text.substr(at + 1));
    if (a >= 0 && b >= 0 && a != b) return {a, b};
  }
  std::string labels;
  for (const auto& arm : s.arms) labels += (labels.empty() ? "" : ", ") + arm.label;
  throw UsageError("--compare: must be two different arms A,B of the study (" + labels +
                   "), got '" + text + "'");
}

// A run ends by solving, by reaching max_generations, or (stop_when_solved "job") when a
// sibling solved; any other end is an interruption, which gives no outcome.
bool ended_by_its_rules(const Job& job, const Run& r) {
  if (r.solved() || r.generation() >= job.config().ga.max_generations) return true;
  if (job.config().stop_when_solved != StopWhenSolved::job) return false;
  for (const Run& other : job.runs())
    if (other.solved()) return true;
  return false;
}

// Runs job `index` of the study into DIR/jobs/index and adds its runs' outcomes.
// With `quiet`, nothing goes to stderr.
void run_job(const Study& s, int index, const fs::path& folder, ThreadPool& pool, int threads,
             bool quiet, std::vector<RunOutcome>& outcomes) {
  const study::StudyJob& sj = s.jobs[std::size_t(index)];
  auto config = std::make_shared<const JobConfig>(sj.config);
  fs::create_directories(folder / "runs");
  std::ofstream stats(folder / "stats.jsonl");
  if (!stats) throw std::runtime_error((folder / "stats.jsonl").string() + ": cannot be written");

  const auto& arm = s.arms[std::size_t(sj.arm)];
  std::ostringstream discarded;  // --quiet: progress goes nowhere
  std::ostream& log = quiet ? static_cast<std::ostream&>(discarded) : std::cerr;
  if (!quiet)
    std::fprintf(stderr, "job %d/%zu: %s, seeds %llu-%llu (%s, population %d, up to %s, %s)\n",
                 index + 1, s.jobs.size(), arm.label.c_str(), (unsigned long long)config->seed,
                 (unsigned long long)(config->seed + std::uint64_t(config->runs) - 1),
                 counted(config->runs, "run").c_str(), config->ga.population,
                 counted(config->ga.max_generations, "generation").c_str(),
                 counted(threads, "thread").c_str());
  Progress progress(log, !quiet && isatty(STDERR_FILENO) != 0, config->runs,
                    config->ga.max_generations, 250);
  const double start = now_ms();
  JobOutputObserver observer(stats, progress, config->runs, start, g_interrupted);
  Job job(config);
  job.run_to_end(pool, observer, now_ms);
  progress.finish();
  stats.flush();

  json runs = json::array();
  int solved = 0;
  for (const Run& r : job.runs()) {
    const auto& f = observer.figures()[std::size_t(r.index())];
    // As `alad train`'s summary.json.
    runs.push_back(run_summary(r, f));
    std::optional<double> test_mean, test_survived;
    if (r.best_test()) {
      test_mean = r.best_test()->mean;
      test_survived = r.best_test()->survived;
    }
    fs::create_directories(folder / "runs" / std::to_string(r.index()));
    write_text(folder / "runs" / std::to_string(r.index()) / "best.json",
               to_json(genome_file(*config, r)));
    if (!ended_by_its_rules(job, r)) continue;  // cut short by Ctrl-C: no outcome
    outcomes.push_back({index, r.index(), r.seed(), r.solved(), r.generation(), r.best().fitness,
                        f.last.mean, f.agent_steps, f.wall_ms, test_mean, test_survived});
    solved += r.solved() ? 1 : 0;
  }
  ordered_json summary{{"config", ordered_json(job_config_to_json(*config))},
                       {"runs", ordered_json(runs)},
                       {"study", study::job_tag(s, index)}};
  write_text(folder / "summary.json", summary);
  if (const int best = job.best_run(); best >= 0)
    write_text(folder / "best.json", to_json(genome_file(*config, job.runs()[std::size_t(best)])));
  if (!quiet)
    std::fprintf(stderr, "job %d/%zu: %s: %d of %d solved in %.1f s%s\n", index + 1, s.jobs.size(),
                 arm.label.c_str(), solved, config->runs, (now_ms() - start) / 1000.0,
                 g_interrupted ? " (interrupted)" : "");
}

std::string spread_text(const std::optional<study::Spread>& s, const char* format = "%g / %g / %g",
                        double scale = 1) {
  if (!s) return "-";
  char t[96];
  std::snprintf(t, sizeof t, format, s->min * scale, s->median * scale, s->max * scale);
  return t;
}

// The arms with test worlds: their best genomes' mean age and survival in those worlds.
void print_test_figures(const StudyResult& r) {
  std::size_t width = 3;
  bool any = false;
  for (const auto& a : r.arms) {
    width = std::max(width, a.label.size());
    any = any || a.test.has_value();
  }
  if (!any) return;
  const int w = int(width);
  std::printf("\nTest worlds (each run's best genome):\n");
  std::printf("%-*s %6s %10s  %-24s %-24s %13s\n", w, "Arm", "Lives", "Runs", "Test mean age",
              "Test survived, %", "All survived");
  std::printf("%-*s %6s %10s  %-24s %-24s %13s\n", w, "", "", "", "min / median / max",
              "min / median / max", "");
  for (const auto& a : r.arms) {
    if (!a.test) continue;
    char runs[32], all[32];
    std::snprintf(runs, sizeof runs, "%d/%d", a.test->runs, a.finished);
    std::snprintf(all, sizeof all, "%d/%d", a.test->all_survived, a.test->runs);
    std::printf("%-*s %6d %10s  %-24s %-24s %13s\n", w, a.label.c_str(), a.test->lives, runs,
                spread_text(a.test->mean_age, "%.2f / %.2f / %.2f").c_str(),
                spread_text(a.test->survived, "%.1f / %.1f / %.1f", 100).c_str(), all);
  }
}

void print_result(const Study& s, const StudyResult& r) {
  std::size_t width = 3;
  for (const auto& a : r.arms) width = std::max(width, a.label.size());
  const int w = int(width);
  std::printf("\n%-*s %9s %5s %11s  %-24s %-26s %-16s %13s\n", w, "Arm", "Solved", "Rate",
              "Wilson 95%", "Generations to solution", "Wall time to solution, s",
              "Failed best age", "Agent steps");
  std::printf("%-*s %9s %5s %11s  %-24s %-26s %-16s %13s\n", w, "", "", "", "",
              "min / median / max", "min / median / max", "min / med / max", "");
  for (const auto& a : r.arms) {
    char solved[32], rate[16], wilson[32];
    std::snprintf(solved, sizeof solved, "%d/%d", a.solved, a.finished);
    std::snprintf(rate, sizeof rate, "%.0f%%", 100 * a.rate);
    std::snprintf(wilson, sizeof wilson, "%.0f%%-%.0f%%", 100 * a.wilson.low, 100 * a.wilson.high);
    std::printf("%-*s %9s %5s %11s  %-24s %-26s %-16s %13llu\n", w, a.label.c_str(), solved, rate,
                wilson, spread_text(a.generations_to_solution).c_str(),
                spread_text(a.wall_ms_to_solution, "%.2f / %.2f / %.2f", 0.001).c_str(),
                spread_text(a.failed_best_age).c_str(), (unsigned long long)a.agent_steps);
  }
  print_test_figures(r);
  if (r.comparisons.size() > 1) {
    std::printf("\nFisher's exact test (two-sided) between arms:\n");
    for (const auto& c : r.comparisons)
      std::printf("  %s vs %s: p = %.3g\n", r.arms[std::size_t(c.a)].label.c_str(),
                  r.arms[std::size_t(c.b)].label.c_str(), c.p_value);
  }
  if (!r.verdict.empty()) std::printf("\nVerdict: %s\n", r.verdict.c_str());
  std::printf("\nstudy \"%s\": %d of %d runs finished in %zu jobs\n", s.name.c_str(),
              r.runs_finished, r.runs_planned, s.jobs.size());
}

}  // namespace

int study_main(const std::vector<std::string>& args) {
  const StudyArguments opts = parse_study_arguments(args);
  if (opts.help) {
    std::cout << kUsage;
    return 0;
  }
  if (!opts.value("config")) throw UsageError("--config STUDY.json is required (see --help)");
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = opts.integer("threads", 1, 1024).value_or(cores);
  study::StudyLimits limits;
  limits.max_runs = opts.integer("max-runs", 1, 1000000).value_or(limits.max_runs);
  limits.max_jobs = opts.integer("max-jobs", 1, 100000).value_or(limits.max_jobs);
  const std::string path = *opts.value("config");
  Study s;
  try {
    s = study::parse_study_text(read_file(path), limits);
  } catch (const InputError& e) {
    throw UsageError((path == "-" ? std::string("<stdin>") : path) + ": " + e.what());
  }
  std::optional<std::pair<int, int>> compare;
  if (auto c = opts.value("compare")) compare = compare_option(s, *c);

  const fs::path out = opts.value("out").value_or("ala-study");
  std::error_code ec;
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec))) {
    if (!opts.force || !fs::is_directory(out, ec))
      throw UsageError(out.string() +
                       ": exists and is not an empty folder (a study writes a fresh one; "
                       "--force replaces the results of an earlier study there)");
    for (const auto& entry : fs::directory_iterator(out, ec))
      if (is_result_entry(entry.path().filename())) fs::remove_all(entry.path(), ec);
    if (ec)
      throw UsageError(out.string() + ": cannot remove the earlier results (" + ec.message() + ")");
  }
  fs::create_directories(out / "jobs", ec);
  if (ec) throw UsageError(out.string() + ": cannot create the folder (" + ec.message() + ")");
  write_text(out / "study.json", ordered_json{{"study", study::study_to_json(s)},
                                              {"plan", study::study_plan_to_json(s)},
                                              {"result", nullptr}});

  std::signal(SIGINT, on_study_interrupt);
  std::signal(SIGTERM, on_study_interrupt);
  ThreadPool pool(threads);
  if (!opts.quiet)
    std::fprintf(
        stderr, "study \"%s\": %s, %s in %s, %s\n", s.name.c_str(),
        counted((long long)s.arms.size(), "arm").c_str(), counted(s.total_runs(), "run").c_str(),
        counted((long long)s.jobs.size(), "job").c_str(), counted(threads, "thread").c_str());
  const double start = now_ms();
  std::vector<RunOutcome> outcomes;
  for (int j = 0; j < int(s.jobs.size()) && !g_interrupted; ++j)
    run_job(s, j, out / "jobs" / std::to_string(j), pool, threads, opts.quiet, outcomes);

  const StudyResult result = study::study_result(s, outcomes, compare);
  const ordered_json document{{"study", study::study_to_json(s)},
                              {"plan", study::study_plan_to_json(s)},
                              {"result", study::to_json(result)},
                              {"interrupted", g_interrupted.load()}};
  write_text(out / "study.json", document);
  write_text(out / "study.csv", study::arms_csv(s, result));
  write_text(out / "comparisons.csv", study::comparisons_csv(result));
  write_text(out / "runs.csv", study::runs_csv(s, outcomes));
  const double wall_ms = now_ms() - start;
  if (opts.json) {
    ordered_json doc = document;
    doc["out"] = out.string();
    doc["wall_ms"] = wall_ms;
    std::cout << doc.dump() << std::endl;
  } else if (!opts.quiet) {
    print_result(s, result);
    std::printf("wall time %.1f s; results in %s\n", wall_ms / 1000.0, out.string().c_str());
  }
  if (g_interrupted) {
    std::fprintf(stderr, "interrupted: the result so far is in %s\n", out.string().c_str());
    return 128 + g_signal.load();  // the shell's convention: 130 for SIGINT
  }
  return 0;
}

}  // namespace ala::cli
