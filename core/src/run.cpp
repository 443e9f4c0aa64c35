#include "ala/run.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "ala/network_shape.hpp"
#include "ala/optimiser.hpp"
#include "ala/population_evaluator.hpp"
#include "ala/thread_pool.hpp"
#include "ala/world_resample.hpp"

namespace ala {
namespace {

// The fitness of a genome that repeats an earlier one, until complete_generation copies it: not
// unknown, so no evaluator lives it.
constexpr int kCopyOfEarlier = -2;

std::uint64_t hash_genes(std::span<const double> g) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = reinterpret_cast<const unsigned char*>(g.data());
  for (std::size_t i = 0; i < g.size_bytes(); ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

Run::Run(std::shared_ptr<const JobConfig> config, int index)
    : config_(std::move(config)),
      env_(std::make_shared<const Environment>(
          *config_, training_worlds_at(*config_, run_seed(*config_, index), 1))),
      test_env_(config_->test_worlds.empty()
                    ? nullptr
                    : std::make_shared<const Environment>(*config_, config_->test_worlds)),
      stochastic_(is_stochastic(config_->agent)),
      index_(index),
      seed_(run_seed(*config_, index)),
      rng_(seed_),
      optimiser_(make_optimiser(*config_)),
      population_(population_size(*config_), genome_length(config_->network)),
      next_(population_.size(), population_.length) {
  optimiser_->first_generation(rng_, population_);
  trials_ = draw_trials(*env_, seed_, 1, TrialStream::training);
  if (stochastic_) mark_copies();
}

void Run::mark_copies() {
  const std::size_t n = population_.size();
  copy_of_.assign(n, -1);
  std::vector<std::uint64_t> hash(n);
  for (std::size_t i = 0; i < n; ++i) hash[i] = hash_genes(population_.genome(i));
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return hash[a] != hash[b] ? hash[a] < hash[b] : a < b;
  });
  const std::size_t bytes = population_.length * sizeof(double);
  for (std::size_t k = 0; k < n;) {
    std::size_t end = k + 1;
    while (end < n && hash[order[end]] == hash[order[k]]) ++end;
    // Within one hash, each genome repeats the first equal one (lowest index) if there is one.
    for (std::size_t a = k + 1; a < end; ++a) {
      for (std::size_t b = k; b < a; ++b) {
        const std::size_t i = order[a], j = order[b];
        if (copy_of_[j] < 0 &&
            std::memcmp(population_.genome(i).data(), population_.genome(j).data(), bytes) == 0) {
          copy_of_[i] = std::int32_t(j);
          population_.fitness[i] = kCopyOfEarlier;
          break;
        }
      }
    }
    k = end;
  }
}

TestResult Run::test(int generation) const {
  const std::vector<Trial> trials = draw_trials(*test_env_, seed_, generation, TrialStream::test);
  PopulationEvaluator evaluator(*test_env_);
  const double* genome = best_.genes.data();
  std::vector<Life> lives(trials.size());
  evaluator.evaluate(std::span<const double* const>(&genome, 1), trials, lives);
  double sum = 0;
  int survived = 0;
  for (const Life& l : lives) {
    sum += l.age;
    survived += l.cause == DeathCause::max_age ? 1 : 0;
  }
  return TestResult{sum / double(lives.size()), double(survived) / double(lives.size())};
}

void Run::restored() {
  if (resamples(*config_))
    env_ = std::make_shared<const Environment>(
        *config_, training_worlds_at(*config_, seed_, generation_ + 1));
  trials_ = draw_trials(*env_, seed_, generation_ + 1, TrialStream::training);
  if ((stochastic_ || redraws_at(*config_, generation_ + 1)) && !finished_) mark_copies();
  best_test_.reset();
  if (test_env_ && generation_ > 0 && best_.fitness != kUnknownFitness)
    best_test_ = test(generation_);
}

double Run::best_age() const { return double(best_.fitness) / double(fitness_scale(*config_)); }

Run::Run(Run&& o) noexcept { *this = std::move(o); }

Run& Run::operator=(Run&& o) noexcept {
  config_ = std::move(o.config_);
  env_ = std::move(o.env_);
  test_env_ = std::move(o.test_env_);
  stochastic_ = o.stochastic_;
  trials_ = std::move(o.trials_);
  copy_of_ = std::move(o.copy_of_);
  best_test_ = o.best_test_;
  index_ = o.index_;
  seed_ = o.seed_;
  generation_ = o.generation_;
  finished_ = o.finished_;
  solved_ = o.solved_;
  rng_ = o.rng_;
  optimiser_ = std::move(o.optimiser_);
  population_ = std::move(o.population_);
  next_ = std::move(o.next_);
  best_ = std::move(o.best_);
  pending_steps_.store(o.pending_steps_.load());
  return *this;
}

Run::~Run() = default;

void Run::evaluate(PopulationEvaluator& evaluator, std::size_t begin, std::size_t end) {
  pending_steps_ += evaluator.evaluate(population_, begin, end, trials_);
}

GenerationStats Run::complete_generation() {
  ++generation_;
  for (std::size_t i = 0; i < copy_of_.size(); ++i)
    if (copy_of_[i] >= 0) population_.fitness[i] = population_.fitness[std::size_t(copy_of_[i])];
  const int solved_at = solved_score(*config_);
  GenerationStats s = summarise(population_.fitness, solved_at, fitness_scale(*config_));
  s.run = index_;
  s.generation = generation_;
  s.agent_steps = pending_steps_.exchange(0);

  // The best of this generation is its first genome of the highest age; it replaces the run's
  // best only when strictly better, so the earliest find is kept.
  // With worlds redrawn during training, scores of different generations are of different
  // worlds: the run's best is then the best of its last generation.
  const auto top = std::max_element(population_.fitness.begin(), population_.fitness.end());
  if (*top > best_.fitness || resamples(*config_)) {
    const auto i = std::size_t(top - population_.fitness.begin());
    const auto genes = population_.genome(i);
    best_.genes.assign(genes.begin(), genes.end());
    best_.fitness = *top;
    best_.generation = generation_;
  }

  if (test_env_) {
    best_test_ = test(generation_);
    s.test_mean = best_test_->mean;
    s.test_survived = best_test_->survived;
  }

  solved_ = *top == solved_at;
  finished_ = (solved_ && config_->stop_when_solved != StopWhenSolved::never) ||
              generation_ >= config_->ga.max_generations;
  copy_of_.clear();
  if (!finished_) breed();
  return s;
}

void Run::breed() {
  optimiser_->next_generation(population_, rng_, next_);
  std::swap(population_, next_);
  // Fresh worlds (world_resample.hpp) for the next generation.
  const bool redrawn = redraws_at(*config_, generation_ + 1);
  if (redrawn)
    env_ = std::make_shared<const Environment>(
        *config_, training_worlds_at(*config_, seed_, generation_ + 1));
  if (stochastic_ || redrawn) {
    // New draws: what a genome scored last generation says nothing certain about this one.
    std::fill(population_.fitness.begin(), population_.fitness.end(), kUnknownFitness);
    mark_copies();
    trials_ = draw_trials(*env_, seed_, generation_ + 1, TrialStream::training);
  }
}

GenerationStats Run::step(ThreadPool& pool, const Clock& clock) {
  const double start = clock ? clock() : 0.0;
  Run* self = this;
  evaluate_generation(pool, std::span<Run* const>(&self, 1));
  GenerationStats s = complete_generation();
  s.elapsed_ms = clock ? clock() - start : 0.0;  // evaluation and breeding
  return s;
}

void evaluate_generation(ThreadPool& pool, std::span<Run* const> runs) {
  if (runs.empty()) return;
  const std::size_t n = runs.front()->population().size();
  const std::size_t chunks = (n + kEvaluationChunk - 1) / kEvaluationChunk;
  pool.parallel_for(runs.size() * chunks, [&](std::size_t task) {
    Run& r = *runs[task / chunks];
    const std::size_t c = task % chunks;
    PopulationEvaluator evaluator(r.environment());
    r.evaluate(evaluator, c * kEvaluationChunk, std::min(n, (c + 1) * kEvaluationChunk));
  });
}

}  // namespace ala
