// The training worlds of a job generation by generation: the worlds its configuration lists,
// those of a generator entry with "resample_every" replaced by their draw (world_resample.hpp).
// Pure functions of the configuration, the run's seed and the generation; thread-safe.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "ala/world/world_config.hpp"

namespace ala {

struct JobConfig;

// Whether any training world of the job is redrawn.
bool resamples(const JobConfig& c);
// Whether generation g lives in other worlds than generation g - 1 (some world is redrawn).
bool redraws_at(const JobConfig& c, int generation);

// The training worlds of generation g of the run with seed `run_seed`: the job's worlds, each
// redrawn one replaced by its draw for g.
std::vector<WorldConfig> training_worlds_at(const JobConfig& c, std::uint64_t run_seed,
                                            int generation);

// The task keys of the job's test worlds.
std::set<std::string> held_out_tasks(const JobConfig& c);

}  // namespace ala
