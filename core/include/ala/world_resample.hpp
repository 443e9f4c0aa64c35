// Fresh training worlds: a generator entry of a job's `worlds` with "resample_every": N is drawn
// anew every N generations, so that a population cannot learn its training worlds by heart and
// must learn what they have in common. Draw b of a world (generations b*N + 1 ... (b+1)*N) is a
// pure function of the generator, the world's index in its entry, the run's seed and b, so a run
// is the same at any thread count and after a checkpoint and resume. Draw 0 is the same for every
// run: it is the layout the job's configuration lists (and shows). A draw never repeats a held-out
// task: a layout that is the same task as one of the job's test worlds (task_key) is skipped.
// Plain values and pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "ala/world_generator.hpp"

namespace ala {

struct JobConfig;
struct WorldConfig;

struct WorldResample {
  WorldGenerator generator;  // the entry's generator (its count and seed)
  VariableCells variables;   // the entry's cells of further variables
  int index = 0;             // which world of the entry
  int every = 1;             // generations per draw
  // agent.start when it was given, else the start is the first home cell of each draw.
  std::optional<std::pair<int, int>> start;
};

// Whether any training world of the job is redrawn.
bool resamples(const JobConfig& c);
// The draw (0, 1, ...) that generation g (1-based) of a world redrawn every `every` lives in.
inline int draw_of(int every, int generation) { return (generation - 1) / every; }
// Whether generation g lives in other worlds than generation g - 1 (some world is redrawn).
bool redraws_at(const JobConfig& c, int generation);

// The training worlds of generation g of the run with seed `run_seed`: the job's worlds, each
// redrawn one replaced by its draw for g.
std::vector<WorldConfig> training_worlds_at(const JobConfig& c, std::uint64_t run_seed,
                                            int generation);

// A world as a task: its layout seen from where the agent starts (on a torus, shifted so that
// the start is the top-left cell; in a bounded world, the layout and the start), with its rules.
// Two worlds with one key give every genome the same life.
std::string task_key(const WorldConfig& w);

// Draw `draw` of a redrawn world (`w` gives its rules), skipping the tasks in `held_out`.
WorldConfig draw_world(const WorldConfig& w, const WorldResample& r, std::uint64_t run_seed,
                       int draw, const std::set<std::string>& held_out);
// The task keys of the job's test worlds.
std::set<std::string> held_out_tasks(const JobConfig& c);

}  // namespace ala
