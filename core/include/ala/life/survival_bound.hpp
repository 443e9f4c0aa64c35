// The ceiling of generalisation: what the best possible agent could do in a world.
//
// can_survive() decides, for one world and the agent's body, whether an agent that knew the
// world (every cell and every timer) could live to max_age from its start: an exact search over
// the states of a life (position, levels, the timers of emptied cells), following SPEC section 2
// step by step without a network. From each state it finds the most steps the agent can still
// live, memoised; a state that can come back to itself can be lived in for ever.
//
// blind_bound() is the ceiling for the paper's senses over a set of worlds. An agent that senses
// only its own cell takes the same actions in every world until what it senses differs; so the
// worlds split, step by step, into groups that have sensed the same (each world in its own state:
// where the agent starts, or a wall, may differ unseen). The bound follows one
// group, the largest after every split (the worlds where nothing was found yet), through every
// sequence of actions (a search over fixed paths), and grants every world that splits off full
// knowledge from that moment on (can_survive from the state it is in). No agent with the
// paper's senses, whatever its memory, survives more of the worlds than the best path does.
//
// Pure functions; thread-safe.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "ala/agent/agent_config.hpp"
#include "ala/world/world_config.hpp"

namespace ala {

struct SurvivalVerdict {
  bool decided = true;       // false: the search met its state limit before it could tell
  bool survivable = false;   // some way of acting lives to max_age (alive after that step)
  bool for_ever = false;     // some way of acting lives for ever
  std::uint64_t states = 0;  // states of a life the search looked at
};

// REQUIRES: `w` and `a` valid together (they came from parse_job_config), start inside w.
SurvivalVerdict can_survive(const WorldConfig& w, const AgentConfig& a,
                            std::uint64_t max_states = 20'000'000);

struct BlindBound {
  bool decided = true;
  int survivable = 0;  // worlds the best fixed path can survive (an upper bound)
  int worlds = 0;
  std::vector<int> path;    // the best path's actions until its group is empty or dies
  std::uint64_t nodes = 0;  // paths looked at
};

// REQUIRES: `a` is valid for every world. Worlds of other sizes, topologies or starts are
// fine: the agent does not sense them.
BlindBound blind_bound(const std::vector<WorldConfig>& worlds, const AgentConfig& a,
                       std::uint64_t max_nodes = 50'000'000);

}  // namespace ala
