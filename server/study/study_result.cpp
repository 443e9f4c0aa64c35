#include "study/study_result.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ala::study {
namespace {

using nlohmann::ordered_json;

std::optional<Spread> spread(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  Spread s;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  s.median = median(v);
  return s;
}

std::string percent(double x) {
  char t[16];
  std::snprintf(t, sizeof t, "%.0f%%", 100 * x);
  return t;
}

std::string p_text(double p) {
  char t[32];
  std::snprintf(t, sizeof t, "%.3g", p);
  return t;
}

std::string describe(const ArmResult& a) {
  return a.label + " solved " + std::to_string(a.solved) + " of " + std::to_string(a.finished) +
         " runs (" + percent(a.rate) + ", 95% interval " + percent(a.wilson.low) + "-" +
         percent(a.wilson.high) + ")";
}

std::string verdict_text(const StudyResult& r, int ia, int ib) {
  const ArmResult& a = r.arms[std::size_t(ia)];
  const ArmResult& b = r.arms[std::size_t(ib)];
  std::string text;
  if (!r.complete())
    text = "So far (" + std::to_string(r.runs_finished) + " of " + std::to_string(r.runs_planned) +
           " runs finished; the early finishers lean towards solved runs): ";
  if (a.finished == 0 || b.finished == 0)
    return text + (a.finished == 0 ? a.label : b.label) + " has no finished run yet.";
  const double p = p_value(r, ia, ib);
  text += describe(a) + "; " + describe(b) + ". ";
  if (p < 0.05)
    text += a.label + " solves " + (a.rate > b.rate ? "more" : "less") + " often than " + b.label +
            ": Fisher's exact test gives p = " + p_text(p) + " (two-sided), below 0.05.";
  else
    text +=
        "The difference is not significant at the 5% level (Fisher's exact test, two-sided "
        "p = " +
        p_text(p) + "): these runs do not show that either solves more often.";
  return text;
}

ordered_json spread_json(const std::optional<Spread>& s) {
  if (!s) return nullptr;
  return {{"min", s->min}, {"median", s->median}, {"max", s->max}};
}

// RFC 4180: quote a cell holding a comma, a quote or a line break; double inner quotes.
std::string cell(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// A whole number as an integer, anything else as the shortest text that reads back the same.
std::string number(double x) {
  if (x == std::floor(x) && std::abs(x) < 1e15) return std::to_string((long long)x);
  return nlohmann::json(x).dump();
}

void spread_cells(std::ostringstream& o, const std::optional<Spread>& s) {
  if (s)
    o << ',' << number(s->min) << ',' << number(s->median) << ',' << number(s->max);
  else
    o << ",,,";
}

// Test lives of each run of the arm: its jobs share one configuration but for name and seeds.
// 0 when the arm has no test worlds.
int test_lives(const Study& study, std::size_t arm) {
  const JobConfig& c = study.jobs[std::size_t(study.arms[arm].first_job)].config;
  return int(c.test_worlds.size()) * c.episodes;
}

bool any_test_worlds(const Study& study) {
  for (std::size_t i = 0; i < study.arms.size(); ++i)
    if (test_lives(study, i) > 0) return true;
  return false;
}

// A run's best fitness as an age, as `alad train` and the job's statistics report it.
double best_age(const Study& study, const RunOutcome& o) {
  return double(o.best_score) / fitness_scale(study.jobs.at(std::size_t(o.job)).config);
}

ordered_json test_json(const std::optional<TestFigures>& t) {
  if (!t) return nullptr;
  return {{"lives", t->lives},
          {"runs", t->runs},
          {"mean_age", spread_json(t->mean_age)},
          {"survived", spread_json(t->survived)},
          {"all_survived", t->all_survived}};
}

void optional_cell(std::ostringstream& o, const std::optional<double>& x) {
  o << ',';
  if (x) o << number(*x);
}

}  // namespace

StudyResult study_result(const Study& study, std::span<const RunOutcome> outcomes,
                         std::optional<std::pair<int, int>> pair) {
  const std::size_t arms = study.arms.size();
  std::vector<std::vector<double>> gens(arms), wall(arms), failed(arms), test_mean(arms),
      test_survived(arms);
  StudyResult r;
  r.arms.resize(arms);
  for (std::size_t i = 0; i < arms; ++i) {
    r.arms[i].label = study.arms[i].label;
    r.arms[i].planned = study.arms[i].seeds;
    if (const int lives = test_lives(study, i); lives > 0) {
      r.arms[i].test.emplace();
      r.arms[i].test->lives = lives;
    }
  }
  std::set<std::pair<int, int>> seen;
  for (const RunOutcome& o : outcomes) {
    if (o.job < 0 || o.job >= int(study.jobs.size()) || o.run < 0 ||
        o.run >= study.jobs[std::size_t(o.job)].config.runs)
      throw std::invalid_argument("study_result: job " + std::to_string(o.job) + " run " +
                                  std::to_string(o.run) + " is not a run of the study");
    if (!seen.insert({o.job, o.run}).second)
      throw std::invalid_argument("study_result: job " + std::to_string(o.job) + " run " +
                                  std::to_string(o.run) + " reported twice");
    const std::size_t arm = std::size_t(study.jobs[std::size_t(o.job)].arm);
    ArmResult& a = r.arms[arm];
    ++a.finished;
    a.agent_steps += o.agent_steps;
    if (o.test_mean || o.test_survived) {
      if (!a.test || !o.test_mean || !o.test_survived)
        throw std::invalid_argument("study_result: job " + std::to_string(o.job) + " run " +
                                    std::to_string(o.run) +
                                    (a.test ? " has half its test figures"
                                            : " has test figures but its job no test worlds"));
      ++a.test->runs;
      test_mean[arm].push_back(*o.test_mean);
      test_survived[arm].push_back(*o.test_survived);
      a.test->all_survived += *o.test_survived == 1.0 ? 1 : 0;
    }
    if (o.solved) {
      ++a.solved;
      gens[arm].push_back(o.generations);
      wall[arm].push_back(o.wall_ms);
    } else {
      failed[arm].push_back(best_age(study, o));
    }
  }
  for (std::size_t i = 0; i < arms; ++i) {
    ArmResult& a = r.arms[i];
    a.rate = a.finished ? double(a.solved) / a.finished : 0.0;
    a.wilson = wilson_interval(a.solved, a.finished);
    a.generations_to_solution = spread(gens[i]);
    a.wall_ms_to_solution = spread(wall[i]);
    a.failed_best_age = spread(failed[i]);
    if (a.test) {
      a.test->mean_age = spread(test_mean[i]);
      a.test->survived = spread(test_survived[i]);
    }
    r.runs_planned += a.planned;
    r.runs_finished += a.finished;
  }
  for (int a = 0; a < int(arms); ++a)
    for (int b = a + 1; b < int(arms); ++b) {
      const ArmResult &x = r.arms[std::size_t(a)], &y = r.arms[std::size_t(b)];
      r.comparisons.push_back({a, b,
                               fisher_exact_two_sided(x.solved, x.finished - x.solved, y.solved,
                                                      y.finished - y.solved)});
    }
  const auto chosen = pair.value_or(study.compare);
  if (chosen.first >= 0) {
    if (chosen.first == chosen.second || chosen.first >= int(arms) || chosen.second >= int(arms) ||
        chosen.second < 0)
      throw std::invalid_argument("study_result: the verdict needs two different arms");
    r.verdict_pair = chosen;
    r.verdict = verdict_text(r, chosen.first, chosen.second);
  }
  return r;
}

double p_value(const StudyResult& r, int a, int b) {
  if (a > b) std::swap(a, b);
  for (const Comparison& c : r.comparisons)
    if (c.a == a && c.b == b) return c.p_value;
  throw std::invalid_argument("p_value: no such pair of arms");
}

ordered_json to_json(const StudyResult& r) {
  ordered_json arms = ordered_json::array(), pairs = ordered_json::array();
  for (const ArmResult& a : r.arms)
    arms.push_back({{"arm", a.label},
                    {"planned", a.planned},
                    {"finished", a.finished},
                    {"solved", a.solved},
                    {"rate", a.rate},
                    {"wilson_95", {a.wilson.low, a.wilson.high}},
                    {"generations_to_solution", spread_json(a.generations_to_solution)},
                    {"wall_ms_to_solution", spread_json(a.wall_ms_to_solution)},
                    {"failed_best_age", spread_json(a.failed_best_age)},
                    {"agent_steps", a.agent_steps},
                    {"test", test_json(a.test)}});
  for (const Comparison& c : r.comparisons)
    pairs.push_back({{"arms", {r.arms[std::size_t(c.a)].label, r.arms[std::size_t(c.b)].label}},
                     {"p_value", c.p_value}});
  ordered_json verdict = nullptr;
  if (r.verdict_pair.first >= 0)
    verdict = {{"arms",
                {r.arms[std::size_t(r.verdict_pair.first)].label,
                 r.arms[std::size_t(r.verdict_pair.second)].label}},
               {"p_value", p_value(r, r.verdict_pair.first, r.verdict_pair.second)},
               {"text", r.verdict}};
  return {{"runs_planned", r.runs_planned}, {"runs_finished", r.runs_finished},
          {"complete", r.complete()},       {"arms", arms},
          {"comparisons", pairs},           {"verdict", verdict}};
}

std::string arms_csv(const Study& study, const StudyResult& r) {
  std::ostringstream o;
  o << "arm,variant";
  for (const GridField& g : study.grid) o << ',' << cell(g.path);
  o << ",planned,finished,solved,rate,wilson_low,wilson_high,generations_min,"
       "generations_median,generations_max,wall_ms_min,wall_ms_median,wall_ms_max,"
       "failed_best_min,failed_best_median,failed_best_max,agent_steps";
  const bool tests = any_test_worlds(study);
  if (tests)
    o << ",test_lives,test_runs,test_mean_min,test_mean_median,test_mean_max,test_survived_min,"
         "test_survived_median,test_survived_max,test_all_survived";
  o << "\r\n";
  for (std::size_t i = 0; i < r.arms.size(); ++i) {
    const ArmResult& a = r.arms[i];
    const Arm& arm = study.arms[i];
    o << cell(a.label) << ',' << cell(study.variants[std::size_t(arm.variant)].name);
    for (const auto& v : arm.grid_values)
      o << ',' << cell(v.is_string() ? v.get<std::string>() : v.dump());
    o << ',' << a.planned << ',' << a.finished << ',' << a.solved << ',' << number(a.rate) << ','
      << number(a.wilson.low) << ',' << number(a.wilson.high);
    spread_cells(o, a.generations_to_solution);
    spread_cells(o, a.wall_ms_to_solution);
    spread_cells(o, a.failed_best_age);
    o << ',' << a.agent_steps;
    if (tests && a.test) {
      o << ',' << a.test->lives << ',' << a.test->runs;
      spread_cells(o, a.test->mean_age);
      spread_cells(o, a.test->survived);
      o << ',' << a.test->all_survived;
    } else if (tests) {
      o << ",,,,,,,,,";  // no test worlds: no figures, not zeros
    }
    o << "\r\n";
  }
  return o.str();
}

std::string comparisons_csv(const StudyResult& r) {
  std::ostringstream o;
  o << "arm_a,arm_b,solved_a,finished_a,solved_b,finished_b,p_value\r\n";
  for (const Comparison& c : r.comparisons) {
    const ArmResult &a = r.arms[std::size_t(c.a)], &b = r.arms[std::size_t(c.b)];
    o << cell(a.label) << ',' << cell(b.label) << ',' << a.solved << ',' << a.finished << ','
      << b.solved << ',' << b.finished << ',' << number(c.p_value) << "\r\n";
  }
  return o.str();
}

std::string runs_csv(const Study& study, std::span<const RunOutcome> outcomes) {
  std::vector<RunOutcome> sorted(outcomes.begin(), outcomes.end());
  std::sort(sorted.begin(), sorted.end(), [](const RunOutcome& x, const RunOutcome& y) {
    return std::pair(x.job, x.run) < std::pair(y.job, y.run);
  });
  std::ostringstream o;
  const bool tests = any_test_worlds(study);
  o << "arm,job,run,seed,solved,generations,best,mean,agent_steps,wall_ms"
    << (tests ? ",test_mean,test_survived\r\n" : "\r\n");
  for (const RunOutcome& x : sorted) {
    const int arm = study.jobs.at(std::size_t(x.job)).arm;
    o << cell(study.arms[std::size_t(arm)].label) << ',' << x.job << ',' << x.run << ',' << x.seed
      << ',' << (x.solved ? 1 : 0) << ',' << x.generations << ',' << number(best_age(study, x))
      << ',' << number(x.mean) << ',' << x.agent_steps << ',' << number(x.wall_ms);
    if (tests) {
      optional_cell(o, x.test_mean);
      optional_cell(o, x.test_survived);
    }
    o << "\r\n";
  }
  return o.str();
}

}  // namespace ala::study
