#include "cli/job_output.hpp"

#include <chrono>

#include <nlohmann/json.hpp>

#include "ala/network/network_shape.hpp"
#include "csv/generation_csv.hpp"

namespace ala::cli {

double now_ms() {
  using namespace std::chrono;
  return duration<double, std::milli>(steady_clock::now().time_since_epoch()).count();
}

void JobOutputObserver::also_csv(std::ostream& csv, bool tests, bool header) {
  csv_ = &csv;
  csv_tests_ = tests;
  if (header) csv << generation_csv_header(tests);
}

void JobOutputObserver::continue_from(int run, double mean, std::uint64_t agent_steps,
                                      double wall_ms) {
  RunFigures& f = figures_[std::size_t(run)];
  f.last.mean = mean;
  f.agent_steps = agent_steps;
  f.wall_ms = wall_ms;
  wall_before_[std::size_t(run)] = wall_ms;
}

void JobOutputObserver::on_generation(const GenerationStats& s) {
  stats_ << to_json(s).dump() << '\n';
  if (csv_) *csv_ << generation_csv_row(s, csv_tests_);
  RunFigures& f = figures_[std::size_t(s.run)];
  f.last = s;
  f.agent_steps += s.agent_steps;
  f.wall_ms = wall_before_[std::size_t(s.run)] + now_ms() - start_ms_;
  progress_.update(s);
}

nlohmann::json run_summary(const Run& r, const JobOutputObserver::RunFigures& f) {
  nlohmann::json entry = {{"run", r.index()},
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
  return entry;
}

GenomeFile genome_file(const JobConfig& c, const Run& r) {
  GenomeFile g;
  g.network = NetworkShape::from(c.network);
  g.genes = r.best().genes;
  g.fitness = r.best_age();  // the score as an age: a mean over the genome's lives
  if (r.best_test()) {
    g.test_mean = r.best_test()->mean;
    g.test_survived = r.best_test()->survived;
  }
  g.run = r.index();
  g.generation = r.best().generation;
  g.origin = c;
  return g;
}

}  // namespace ala::cli
