// The exact searches of survival_bound.hpp. A life's state is stepped as the reference evaluator
// steps it (reference_life.cpp), the network left out: every action is tried instead.
#include "ala/life/survival_bound.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>

#include "ala/life/life.hpp"
#include "ala/world/world.hpp"

namespace ala {
namespace {

constexpr int kForEver = INT_MAX;

struct State {
  int row = 0, col = 0;
  double energy = 0, maintenance = 0;
  std::vector<double> level;  // the further variables'
  std::vector<int> empty_for, var_empty_for;
};

std::string key_of(const State& s) {
  std::string k;
  auto put = [&](const void* p, std::size_t n) { k.append(static_cast<const char*>(p), n); };
  put(&s.row, sizeof s.row);
  put(&s.col, sizeof s.col);
  put(&s.energy, sizeof s.energy);
  put(&s.maintenance, sizeof s.maintenance);
  put(s.level.data(), s.level.size() * sizeof(double));
  for (int t : s.empty_for) k.push_back(char(std::min(t, 127)));
  for (int t : s.var_empty_for) k.push_back(char(std::min(t, 127)));
  return k;
}

// The body in one world: the start state, one step, and what the paper's senses read.
struct Body {
  Body(const WorldConfig& w, const AgentConfig& agent)
      : world(w, agent.variables), wc(w), a(agent) {}

  State start() const {
    State s;
    std::tie(s.row, s.col) = wc.start.value_or(std::pair{a.start_row, a.start_col});
    s.energy = a.initial_energy;
    s.maintenance = a.initial_maintenance;
    for (const VariableConfig& v : a.variables) s.level.push_back(v.initial);
    s.empty_for.assign(std::size_t(world.energy_cells()), 0);
    s.var_empty_for.assign(std::size_t(world.variable_cells()), 0);
    return s;
  }

  // SPEC section 2, steps 4-9. Returns false when the agent dies in this step.
  bool step(State& s, Action action) const {
    const Cell here = world.cell(s.row, s.col);
    const int e = world.energy_index(s.row, s.col);
    const int here_var = world.variable(s.row, s.col);
    const int slot = world.variable_slot(s.row, s.col);
    const bool on_full_var = here_var >= 0 && s.var_empty_for[std::size_t(slot)] == 0;
    world.move(action, s.row, s.col);
    s.energy -= a.energy_cost;
    s.maintenance -= a.maintenance_cost;
    for (std::size_t v = 0; v < a.variables.size(); ++v) s.level[v] -= a.variables[v].cost;
    int emptied = -1, var_emptied = -1;
    if (action == Action::stay) {
      if (here == Cell::home)
        s.maintenance = std::min(a.max_maintenance, s.maintenance + wc.maintenance_per_home);
      if (here == Cell::energy && s.empty_for[std::size_t(e)] == 0) {
        s.energy = std::min(a.max_energy, s.energy + wc.energy_per_cell);
        s.empty_for[std::size_t(e)] = wc.energy_regrowth_delay;
        emptied = e;
      }
      if (on_full_var) {
        const VariableConfig& v = a.variables[std::size_t(here_var)];
        s.level[std::size_t(here_var)] = std::min(v.max, s.level[std::size_t(here_var)] + v.refill);
        s.var_empty_for[std::size_t(slot)] = v.regrowth_delay;
        var_emptied = slot;
      }
    }
    for (int c = 0; c < int(s.empty_for.size()); ++c)
      if (c != emptied && s.empty_for[std::size_t(c)] > 0) --s.empty_for[std::size_t(c)];
    for (int c = 0; c < int(s.var_empty_for.size()); ++c)
      if (c != var_emptied && s.var_empty_for[std::size_t(c)] > 0)
        --s.var_empty_for[std::size_t(c)];
    if (s.energy <= kEmptyLevel || s.maintenance <= kEmptyLevel) return false;
    for (double l : s.level)
      if (l <= kEmptyLevel) return false;
    return true;
  }

  // What the paper's senses (and the variables') read on the agent's cell, but the levels.
  int sensed(const State& s) const {
    const Cell here = world.cell(s.row, s.col);
    const int e = world.energy_index(s.row, s.col);
    const int v = world.variable(s.row, s.col);
    int code = (here == Cell::home ? 1 : 0) | (here == Cell::energy ? 2 : 0) |
               (e >= 0 && s.empty_for[std::size_t(e)] == 0 ? 4 : 0);
    if (v >= 0)
      code |= (v + 1) << 3 |
              (s.var_empty_for[std::size_t(world.variable_slot(s.row, s.col))] == 0 ? 1 << 8 : 0);
    return code;
  }

  World world;
  const WorldConfig& wc;
  const AgentConfig& a;
};

// The most steps an agent that knows the world can still live from a state (kForEver when it
// can come back to a state it was in), by a depth-first search memoised over states.
class FullKnowledge {
 public:
  FullKnowledge(const WorldConfig& w, const AgentConfig& a, std::uint64_t max_states)
      : body_(w, a), max_states_(max_states) {}

  const Body& body() const { return body_; }
  std::uint64_t states() const { return states_.size(); }
  bool exhausted() const { return exhausted_; }

  // -1 when the state limit was met.
  int most_steps(const State& from) {
    const int root = intern(from);
    if (root < 0) return -1;
    if (color_[std::size_t(root)] == 2) return value_[std::size_t(root)];
    struct Frame {
      int id;
      int action;
      int best;
    };
    std::vector<Frame> stack{{root, 0, 0}};
    color_[std::size_t(root)] = 1;
    while (!stack.empty()) {
      Frame& f = stack.back();
      if (f.action < 5 && f.best != kForEver) {
        State next = states_[std::size_t(f.id)];
        const bool alive = body_.step(next, Action(f.action++));
        if (!alive) continue;
        const int t = intern(next);
        if (t < 0) return -1;
        if (color_[std::size_t(t)] == 1) {
          f.best = kForEver;
        } else if (color_[std::size_t(t)] == 2) {
          f.best = std::max(f.best, plus_one(value_[std::size_t(t)]));
        } else {
          color_[std::size_t(t)] = 1;
          stack.push_back({t, 0, 0});
        }
        continue;
      }
      const int id = f.id, best = f.best;
      value_[std::size_t(id)] = best;
      color_[std::size_t(id)] = 2;
      stack.pop_back();
      if (!stack.empty()) stack.back().best = std::max(stack.back().best, plus_one(best));
    }
    return value_[std::size_t(root)];
  }

 private:
  static int plus_one(int v) { return v == kForEver ? kForEver : v + 1; }

  int intern(const State& s) {
    const std::string k = key_of(s);
    if (auto it = ids_.find(k); it != ids_.end()) return it->second;
    if (states_.size() >= max_states_) {
      exhausted_ = true;
      return -1;
    }
    const int id = int(states_.size());
    ids_.emplace(k, id);
    states_.push_back(s);
    value_.push_back(0);
    color_.push_back(0);
    return id;
  }

  Body body_;
  std::uint64_t max_states_;
  std::unordered_map<std::string, int> ids_;
  std::vector<State> states_;
  std::vector<int> value_;
  std::vector<char> color_;
  bool exhausted_ = false;
};

// The search of blind_bound over the paths of the group that has found nothing yet.
class BlindSearch {
 public:
  BlindSearch(const std::vector<WorldConfig>& worlds, const AgentConfig& a, std::uint64_t max_nodes)
      : a_(a), max_nodes_(max_nodes) {
    for (const WorldConfig& w : worlds) known_.emplace_back(w, a, 2'000'000);
  }

  // Each world of a group in its own state (a bounded world's walls, a different start: the
  // same actions may lead to different cells), all having sensed the same so far.
  using Group = std::vector<std::pair<int, State>>;

  // Worlds of `group` (after `age` steps) that the best path from here survives.
  int best(const Group& group, int age, std::vector<int>& path) {
    if (group.empty()) return 0;
    if (age >= a_.max_age) return int(group.size());
    std::string key;
    for (const auto& [w, s] : group) {
      key.append(reinterpret_cast<const char*>(&w), sizeof w);
      key += key_of(s);
    }
    // Groups are memoised by two 64-bit hashes of their states, not the states themselves,
    // which would take kilobytes a path.
    const std::pair<std::size_t, std::size_t> id{std::hash<std::string>{}(key),
                                                 std::hash<std::string>{}(key + "#")};
    if (auto it = memo_.find(id); it != memo_.end()) {
      path = paths_[std::size_t(it->second.second)];
      return it->second.first;
    }
    if (++nodes_ > max_nodes_) {
      decided_ = false;
      return int(group.size());  // an upper bound still
    }
    int best_value = 0;
    std::vector<int> best_path;
    for (int action = 0; action < 5; ++action) {
      std::map<int, Group> parts;
      for (const auto& [w, s] : group) {
        State next = s;
        if (known_[std::size_t(w)].body().step(next, Action(action)))
          parts[known_[std::size_t(w)].body().sensed(next)].emplace_back(w, std::move(next));
      }
      if (parts.empty()) continue;
      auto largest = parts.begin();
      for (auto it = parts.begin(); it != parts.end(); ++it)
        if (it->second.size() > largest->second.size()) largest = it;
      int value = 0;
      for (auto it = parts.begin(); it != parts.end(); ++it) {
        if (it == largest) continue;
        for (const auto& [w, s] : it->second) value += survives(w, s, age + 1) ? 1 : 0;
      }
      std::vector<int> rest;
      value += best(largest->second, age + 1, rest);
      if (value > best_value || best_path.empty()) {
        best_value = value;
        best_path = {action};
        best_path.insert(best_path.end(), rest.begin(), rest.end());
      }
    }
    paths_.push_back(best_path);
    memo_[id] = {best_value, int(paths_.size() - 1)};
    path = best_path;
    return best_value;
  }

  State start(int w) const { return known_[std::size_t(w)].body().start(); }
  int sensed(int w, const State& s) const { return known_[std::size_t(w)].body().sensed(s); }
  // Whether world w, known, can be survived from s after `age` steps (undecided counts: this is
  // an upper bound).
  bool survives(int w, const State& s, int age) {
    const int steps = known_[std::size_t(w)].most_steps(s);
    if (steps < 0) decided_ = false;
    return steps < 0 || steps >= a_.max_age - age;
  }
  bool decided() const { return decided_; }
  std::uint64_t nodes() const { return nodes_; }

 private:
  const AgentConfig& a_;
  std::uint64_t max_nodes_;
  std::vector<FullKnowledge> known_;
  struct PairHash {
    std::size_t operator()(const std::pair<std::size_t, std::size_t>& p) const {
      return p.first ^ (p.second * 0x9e3779b97f4a7c15ull);
    }
  };
  std::unordered_map<std::pair<std::size_t, std::size_t>, std::pair<int, int>, PairHash> memo_;
  std::vector<std::vector<int>> paths_;
  std::uint64_t nodes_ = 0;
  bool decided_ = true;
};

}  // namespace

SurvivalVerdict can_survive(const WorldConfig& w, const AgentConfig& a, std::uint64_t max_states) {
  FullKnowledge k(w, a, max_states);
  const int steps = k.most_steps(k.body().start());
  SurvivalVerdict v;
  v.decided = steps >= 0;
  v.survivable = steps >= a.max_age;
  v.for_ever = steps == kForEver;
  v.states = k.states();
  return v;
}

BlindBound blind_bound(const std::vector<WorldConfig>& worlds, const AgentConfig& a,
                       std::uint64_t max_nodes) {
  BlindBound b;
  b.worlds = int(worlds.size());
  if (worlds.empty()) return b;
  BlindSearch search(worlds, a, max_nodes);
  // The worlds split first by what the agent senses where it starts; as at every split, the
  // largest group goes on blind and the others know their world from the start.
  std::map<int, BlindSearch::Group> groups;
  for (int w = 0; w < int(worlds.size()); ++w) {
    const State s = search.start(w);
    groups[search.sensed(w, s)].emplace_back(w, s);
  }
  auto largest = groups.begin();
  for (auto it = groups.begin(); it != groups.end(); ++it)
    if (it->second.size() > largest->second.size()) largest = it;
  for (auto it = groups.begin(); it != groups.end(); ++it) {
    if (it == largest) continue;
    for (const auto& [w, s] : it->second) b.survivable += search.survives(w, s, 0) ? 1 : 0;
  }
  b.survivable += search.best(largest->second, 0, b.path);
  b.decided = search.decided();
  b.nodes = search.nodes();
  return b;
}

}  // namespace ala
