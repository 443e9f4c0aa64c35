// Fresh training worlds: a generator entry of a job's `worlds` with "resample_every": N is drawn
// anew every N generations, so that a population cannot learn its training worlds by heart and
// must learn what they have in common. Draw b of a world (generations b*N + 1 ... (b+1)*N) is a
// pure function of the generator, the world's index in its entry, the run's seed and b, so a run
// is the same at any thread count and after a checkpoint and resume. Draw 0 is the same for every
// run: it is the layout the job's configuration lists (and shows). A draw never repeats a held-out
// task: a layout that is the same task as one of the job's test worlds (task_key) is skipped.
// Which worlds of a job are redrawn when: training_worlds.hpp.
// Plain values and pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "ala/world/world_generator.hpp"

namespace ala {

struct WorldConfig;

struct WorldResample {
  WorldGenerator generator;  // the entry's generator (its count and seed)
  VariableCells variables;   // the entry's cells of further variables
  int index = 0;             // which world of the entry
  int every = 1;             // generations per draw
  // agent.start when it was given, else the start is the first home cell of each draw.
  std::optional<std::pair<int, int>> start;
};

// The draw (0, 1, ...) that generation g (1-based) of a world redrawn every `every` lives in.
inline int draw_of(int every, int generation) { return (generation - 1) / every; }

// A world as a task: its layout seen from where the agent starts (on a torus, shifted so that
// the start is the top-left cell; in a bounded world, the layout and the start), with its rules.
// Two worlds with one key give every genome the same life.
std::string task_key(const WorldConfig& w);

// Draw `draw` of a redrawn world (`w` gives its rules), skipping the tasks in `held_out`.
WorldConfig draw_world(const WorldConfig& w, const WorldResample& r, std::uint64_t run_seed,
                       int draw, const std::set<std::string>& held_out);

}  // namespace ala
