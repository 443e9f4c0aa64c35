// The paper's GA and the evolution strategies behind the Optimiser interface, and the factory.
#include "ala/evolve/optimiser.hpp"

#include <algorithm>
#include <numeric>

#include "ala/config/config.hpp"
#include "ala/evolve/breeding.hpp"
#include "ala/evolve/cma_es.hpp"
#include "ala/evolve/ga_plus.hpp"
#include "ala/evolve/snes.hpp"

namespace ala {
namespace {

// SPEC section 5, exactly as before optimisers were selectable: the same draws in the same
// order, so every default job keeps its results.
class PaperGa final : public Optimiser {
 public:
  explicit PaperGa(const GaConfig& ga) : ga_(ga) {}
  void first_generation(Random& rng, Population& p) override {
    for (double& g : p.genes) g = rng.gene();
  }
  void next_generation(const Population& evaluated, Random& rng, Population& next) override {
    breed(evaluated, ga_, rng, next);
  }

 private:
  GaConfig ga_;
};

// An evolution strategy on the genome: its mean starts at a genome drawn as the GA draws one,
// and each generation it ranks the population by age, best first (ties to the lower index).
class StrategyOptimiser final : public Optimiser {
 public:
  explicit StrategyOptimiser(const OptimiserConfig& o) : opt_(o) {}

  void first_generation(Random& rng, Population& p) override {
    std::vector<double> mean0(p.length);
    for (double& g : mean0) g = rng.gene();
    const std::size_t lambda = p.size();
    switch (opt_.kind) {
      case OptimiserKind::cma_es:
        strategy_ = std::make_unique<CmaEs>(mean0, lambda, opt_.sigma, CmaEs::Covariance::full);
        break;
      case OptimiserKind::sep_cma_es:
        strategy_ = std::make_unique<CmaEs>(mean0, lambda, opt_.sigma, CmaEs::Covariance::diagonal);
        break;
      default:
        strategy_ = std::make_unique<Snes>(mean0, lambda, opt_.sigma);
        break;
    }
    sample(rng, p);
  }

  void next_generation(const Population& evaluated, Random& rng, Population& next) override {
    std::vector<std::size_t> ranking(evaluated.size());
    std::iota(ranking.begin(), ranking.end(), 0);
    std::stable_sort(ranking.begin(), ranking.end(), [&](std::size_t a, std::size_t b) {
      return evaluated.fitness[a] > evaluated.fitness[b];
    });
    strategy_->update(evaluated.genes, ranking);
    sample(rng, next);
  }

  void save(StateWriter& w) const override { strategy_->save(w); }
  void load(StateReader& r) override { strategy_->load(r); }

 private:
  void sample(Random& rng, Population& p) const {
    strategy_->sample(rng, p.genes);
    std::fill(p.fitness.begin(), p.fitness.end(), kUnknownFitness);
  }

  OptimiserConfig opt_;
  std::unique_ptr<EvolutionStrategy> strategy_;
};

}  // namespace

std::unique_ptr<Optimiser> make_optimiser(const JobConfig& c) {
  switch (c.optimiser.kind) {
    case OptimiserKind::ga:
      return std::make_unique<PaperGa>(c.ga);
    case OptimiserKind::ga_plus:
      return std::make_unique<GaPlus>(c);
    default:
      return std::make_unique<StrategyOptimiser>(c.optimiser);
  }
}

}  // namespace ala
