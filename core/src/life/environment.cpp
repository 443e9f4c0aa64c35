// The Environment of a life (life.hpp): the compiled worlds with the job's agent and network.
#include "ala/life/life.hpp"

#include "ala/config/config.hpp"

namespace ala {

Environment::Environment(const JobConfig& c) : Environment(c, training_worlds(c)) {}

Environment::Environment(const JobConfig& c, std::vector<WorldConfig> w)
    : world_configs(std::move(w)),
      agent(c.agent),
      network(c.network),
      aggregate(c.aggregate),
      episodes(c.episodes) {
  worlds.reserve(world_configs.size());
  for (const WorldConfig& wc : world_configs) worlds.emplace_back(wc, agent.variables);
  if (!agent.senses.paper())
    for (const World& world : worlds) sense_tables.emplace_back(world, int(agent.variables.size()));
}

std::pair<int, int> Environment::start(int w) const {
  return world_configs[std::size_t(w)].start.value_or(std::pair{agent.start_row, agent.start_col});
}

}  // namespace ala
