// Senses are what the agent perceives each step beyond its own levels (agent.senses). The paper's
// agent has one: "cell", its own cell (home? energy? full energy?) and its two levels, the five
// inputs of SPEC section 2, always first. Further senses append inputs, after those of the
// further variables (variable_config.hpp), in this fixed order whatever the order of the list:
//
//   neighbours (12)   for each neighbour, north, east, south, west (the cell a move that way
//                     would reach: across the edge on a torus; in a bounded world a wall reads as
//                     the agent's own cell, where such a move leaves it): 1 if it is a home, 1 if
//                     it is an energy cell, 1 if it is an energy cell that is full now.
//   smell (15)        three scents, each sensed on the agent's cell and then on each neighbour
//                     (same order, same walls): of full energy cells, of all energy cells (full
//                     or not), of home cells. A scent is 1 - d / (rows + cols) for the nearest
//                     such cell at distance d (steps of the topology: the Manhattan distance, the
//                     shorter way round on a torus), and 0 when the world has none. So a step
//                     towards the nearest cell raises it by 1 / (rows + cols), and the direction
//                     can be read from one step's inputs.
//   last_action (5)   1 for the action taken on the previous step (stay, north, east, south,
//                     west), all 0 on the first step.
//
// With ["cell"], the default, a network has the paper's five inputs, exactly.
// Plain values; thread-safe to share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ala {

enum class Sense { cell, neighbours, smell, last_action };

struct Senses {
  bool neighbours = false;
  bool smell = false;
  bool last_action = false;
  bool operator==(const Senses&) const = default;
  // Only "cell": the paper's agent.
  bool paper() const { return !neighbours && !smell && !last_action; }
};

inline constexpr int kNeighbourInputs = 12;
inline constexpr int kSmellInputs = 15;
inline constexpr int kLastActionInputs = 5;
inline constexpr int kMaxSenseInputs = kNeighbourInputs + kSmellInputs + kLastActionInputs;

// The inputs the senses add beyond the paper's five.
int sense_inputs(const Senses& s);

// The scent of the nearest cell at distance d in a world of rows x cols cells (d < 0: none).
inline double scent(int d, int rows, int cols) {
  return d < 0 ? 0.0 : 1.0 - double(d) / double(rows + cols);
}

// Reads agent.senses (`j` may be null: ["cell"]): a list of distinct names that holds "cell".
// Throws InputError naming the field, e.g. "agent.senses[1]".
Senses parse_senses(const nlohmann::json* j);
// The list, in the inputs' order.
nlohmann::json senses_to_json(const Senses& s);
const char* to_string(Sense s);

}  // namespace ala
