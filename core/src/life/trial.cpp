#include "ala/life/trial.hpp"

#include <tuple>

#include "ala/life/life.hpp"

namespace ala {

std::vector<Trial> draw_trials(const Environment& env, std::uint64_t seed, int generation,
                               TrialStream stream) {
  std::vector<Trial> trials;
  trials.reserve(env.worlds.size() * std::size_t(env.episodes));
  const std::uint64_t base =
      Random::mix(Random::mix(seed, std::uint64_t(stream)), std::uint64_t(generation));
  for (int w = 0; w < int(env.worlds.size()); ++w) {
    for (int e = 0; e < env.episodes; ++e) {
      const int index = w * env.episodes + e;
      Trial t;
      t.world = w;
      std::tie(t.start_row, t.start_col) = env.start(w);
      if (is_stochastic(env.agent)) {
        // Each life has its own generator, so a life's draws do not depend on the others.
        Random rng(Random::mix(base, std::uint64_t(index)));
        t.slip_key = rng.next();
        if (env.agent.random_start) {
          const World& world = env.worlds[std::size_t(w)];
          std::vector<int> empty;
          for (int r = 0; r < world.rows(); ++r)
            for (int c = 0; c < world.cols(); ++c)
              if (world.cell(r, c) == Cell::empty) empty.push_back(r * world.cols() + c);
          const int cell = empty[rng.below(std::uint32_t(empty.size()))];
          t.start_row = cell / world.cols();
          t.start_col = cell % world.cols();
        }
      }
      trials.push_back(t);
    }
  }
  return trials;
}

}  // namespace ala
