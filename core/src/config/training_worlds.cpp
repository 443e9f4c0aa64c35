#include "ala/config/training_worlds.hpp"

#include "ala/config/config.hpp"

namespace ala {

bool resamples(const JobConfig& c) {
  for (const WorldConfig& w : c.worlds)
    if (w.resample) return true;
  return false;
}

bool redraws_at(const JobConfig& c, int generation) {
  if (generation <= 1) return false;
  for (const WorldConfig& w : c.worlds)
    if (w.resample &&
        draw_of(w.resample->every, generation) != draw_of(w.resample->every, generation - 1))
      return true;
  return false;
}

std::set<std::string> held_out_tasks(const JobConfig& c) {
  std::set<std::string> keys;
  for (const WorldConfig& w : c.test_worlds) keys.insert(task_key(w));
  return keys;
}

std::vector<WorldConfig> training_worlds_at(const JobConfig& c, std::uint64_t run_seed,
                                            int generation) {
  std::vector<WorldConfig> worlds = training_worlds(c);
  if (!resamples(c)) return worlds;
  const std::set<std::string> held_out = held_out_tasks(c);
  for (WorldConfig& w : worlds)
    if (w.resample) {
      const int draw = draw_of(w.resample->every, generation);
      if (draw > 0) w = draw_world(w, *w.resample, run_seed, draw, held_out);
    }
  return worlds;
}

}  // namespace ala
