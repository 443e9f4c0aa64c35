#include "ala/run.hpp"

#include <algorithm>

#include "ala/network_shape.hpp"
#include "ala/optimiser.hpp"
#include "ala/population_evaluator.hpp"
#include "ala/thread_pool.hpp"

namespace ala {

Run::Run(std::shared_ptr<const JobConfig> config, int index)
    : config_(std::move(config)),
      env_(std::make_shared<const Environment>(*config_)),
      index_(index),
      seed_(run_seed(*config_, index)),
      rng_(seed_),
      optimiser_(make_optimiser(*config_)),
      population_(population_size(*config_), genome_length(config_->network)),
      next_(population_.size(), population_.length) {
  optimiser_->first_generation(rng_, population_);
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
  optimiser_ = std::move(o.optimiser_);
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
    optimiser_->next_generation(population_, rng_, next_);
    std::swap(population_, next_);
  }
  return s;
}

GenerationStats Run::step(ThreadPool& pool, const Clock& clock) {
  const double start = clock ? clock() : 0.0;
  const std::size_t n = population_.size();
  const std::size_t chunks = (n + kEvaluationChunk - 1) / kEvaluationChunk;
  pool.parallel_for(chunks, [&](std::size_t c) {
    PopulationEvaluator evaluator(*env_);
    evaluate(evaluator, c * kEvaluationChunk, std::min(n, (c + 1) * kEvaluationChunk));
  });
  GenerationStats s = complete_generation();
  s.elapsed_ms = clock ? clock() - start : 0.0;  // evaluation and breeding
  return s;
}

}  // namespace ala
