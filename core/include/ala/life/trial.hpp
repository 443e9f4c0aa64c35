// A Trial is the circumstances of one life besides the genome: which world of the Environment,
// where the agent starts, and the key of its slips. The slip of step t is a pure function of
// (key, t) (slip_action), so both evaluators, any thread and a resumed run draw the same ones.
// All genomes of one generation live the same trials (common random numbers): draw_trials() is a
// pure function of the run's seed, the generation number and the stream (training or test), and
// never touches the run's breeding generator. Plain values; thread-safe.
#pragma once

#include <cstdint>
#include <vector>

#include "ala/random/random.hpp"

namespace ala {

struct Environment;

struct Trial {
  int world = 0;
  int start_row = 0;
  int start_col = 0;
  std::uint64_t slip_key = 0;
  bool operator==(const Trial&) const = default;
};

// Which draws a set of trials uses: training lives, test lives, or a lone evaluation.
enum class TrialStream : std::uint64_t { training = 1, test = 2, evaluation = 3 };

// A genome's lives in one generation: every world of `env` in order, `env.episodes` times each
// (trial index = world * episodes + episode). Without a random start or slips the trials do not
// depend on seed or generation.
std::vector<Trial> draw_trials(const Environment& env, std::uint64_t seed, int generation,
                               TrialStream stream);

// The action forced on step t (1-based) of a life with slip key `key`, or -1 when the agent's
// own choice stands: with probability p, a uniformly random action of the 5.
inline int slip_action(std::uint64_t key, int t, double p) {
  const std::uint64_t h = Random::mix(key, std::uint64_t(t));
  if (double(h >> 11) * 0x1.0p-53 >= p) return -1;
  return int(((Random::mix(h, 0x5bd1e995u) >> 32) * 5u) >> 32);
}

}  // namespace ala
