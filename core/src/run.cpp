#include "ala/run.hpp"

#include <algorithm>

#include "ala/breeding.hpp"
#include "ala/network_shape.hpp"
#include "ala/population_evaluator.hpp"
#include "ala/thread_pool.hpp"

namespace ala {

Run::Run(std::shared_ptr<const JobConfig> config, int index)
    : config_(std::move(config)),
      env_(std::make_shared<const Environment>(*config_)),
      index_(index),
      seed_(run_seed(*config_, index)),
      rng_(seed_),
      population_(std::size_t(config_->ga.population), genome_length(config_->network)),
      next_(population_.size(), population_.length) {
  for (double& g : population_.genes) g = rng_.gene();
}

Run::Run(Run&& o) noexcept { *this = std::move(o); }

Run& Run::operator=(Run&& o) noexcept {
  config_ = std::move(o.config_);
  env_ = std::move(o.env_);
  index_ = o.index_;
  seed_ = o.seed_;
  generation_ = o.generation_;
  finished_ = o.finished_;
  solved_ = o.solved_;
  rng_ = o.rng_;
  population_ = std::move(o.population_);
  next_ = std::move(o.next_);
  best_ = std::move(o.best_);
  pending_steps_.store(o.pending_steps_.load());
  return *this;
}

Run::~Run() = default;

void Run::evaluate(PopulationEvaluator& evaluator, std::size_t begin, std::size_t end) {
  pending_steps_ += evaluator.evaluate(population_, begin, end);
}

GenerationStats Run::complete_generation() {
  ++generation_;
  const int max_age = config_->agent.max_age;
  GenerationStats s = summarise(population_.fitness, max_age);
  s.run = index_;
  s.generation = generation_;
  s.agent_steps = pending_steps_.exchange(0);

  // The best of this generation is its first genome of the highest age; it replaces the run's
  // best only when strictly better, so the earliest find is kept.
  const auto top = std::max_element(population_.fitness.begin(), population_.fitness.end());
  if (*top > best_.fitness) {
    const auto i = std::size_t(top - population_.fitness.begin());
    const auto genes = population_.genome(i);
    best_.genes.assign(genes.begin(), genes.end());
    best_.fitness = *top;
    best_.generation = generation_;
  }

  solved_ = s.best == max_age;
  finished_ = solved_ || generation_ >= config_->ga.max_generations;
  if (!finished_) {
    breed(population_, config_->ga, rng_, next_);
    std::swap(population_, next_);
  }
  return s;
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
