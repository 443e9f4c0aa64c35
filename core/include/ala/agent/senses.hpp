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
//   drive (5)         where to go for what the agent needs most: 1 for each of its cell and
//                     its four neighbours (as above) that is nearest, among the five, to a cell
//                     of it (0 for the others; all 0 when the world has none): all energy cells
//                     while energy is its lowest level, homes while maintenance is, a further
//                     variable's cells while that variable is. A level's height is its share of
//                     its maximum; ties go to energy, then maintenance, then the variables in
//                     order. A sense modulated by the body's state, as hunger sharpens a smell:
//                     it tells which way, not what to do there.
//   last_action (5)   1 for the action taken on the previous step (stay, north, east, south,
//                     west), all 0 on the first step.
//
// With ["cell"], the default, a network has the paper's five inputs, exactly.
//
// Which level drives the agent: 0 energy, 1 maintenance, 2 + v further variable v (the lowest
// share of its maximum, ties to the first). Both evaluators call this one function.
inline int driving_level(double energy, double max_energy, double maintenance,
                         double max_maintenance, const double* levels, const double* maxima,
                         int variables) {
  int which = 0;
  double low = energy / max_energy;
  if (maintenance / max_maintenance < low) {
    which = 1;
    low = maintenance / max_maintenance;
  }
  for (int v = 0; v < variables; ++v)
    if (levels[v] / maxima[v] < low) {
      which = 2 + v;
      low = levels[v] / maxima[v];
    }
  return which;
}
// Plain values; thread-safe to share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace ala {

enum class Sense { cell, neighbours, smell, drive, last_action };

struct Senses {
  bool neighbours = false;
  bool smell = false;
  bool drive = false;
  bool last_action = false;
  bool operator==(const Senses&) const = default;
  // Only "cell": the paper's agent.
  bool paper() const { return !neighbours && !smell && !drive && !last_action; }
};

inline constexpr int kNeighbourInputs = 12;
inline constexpr int kSmellInputs = 15;
inline constexpr int kDriveInputs = 5;
inline constexpr int kLastActionInputs = 5;
inline constexpr int kMaxSenseInputs =
    kNeighbourInputs + kSmellInputs + kDriveInputs + kLastActionInputs;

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
