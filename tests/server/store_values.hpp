// Values the store tests write and read back: generation statistics that only survive a round
// trip bit for bit if nothing rounds them, and a run's progress of consecutive generations.
#pragma once

#include <cstdint>

#include "daemon/store/job_store.hpp"

namespace ala::daemon::testing {

inline GenerationStats stats(int run, int generation) {
  GenerationStats s;
  s.run = run;
  s.generation = generation;
  s.best = 10 + generation + (generation % 2 ? 0.5 : 0.0);  // a mean over lives need not be whole
  s.mean = 10.0 / 3.0 + generation;
  s.min = 10.25;
  s.median = 0.1 + 0.2;
  s.std = 1e-300 * generation;
  s.solved = generation % 2;
  s.agent_steps = 5'000'000'000ull + std::uint64_t(generation);
  s.elapsed_ms = 1.0 / 7.0;
  if (generation % 2) {  // test-world figures, and generations without them
    s.test_mean = 1.0 / 3.0 + generation;
    s.test_survived = 0.1 * generation;
  }
  return s;
}

inline RunProgress generations(int run, int from, int to) {
  RunProgress p;
  p.run = run;
  for (int g = from; g <= to; ++g) p.stats.push_back(stats(run, g));
  return p;
}

}  // namespace ala::daemon::testing
