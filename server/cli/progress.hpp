// Progress shows a training job as it runs, on standard error. On a terminal it redraws one live
// line per run (generation, best age so far, mean age, a bar towards max_generations); otherwise it
// prints a plain line per run every `every` generations and when the run ends. Not thread-safe.
#pragma once

#include <chrono>
#include <ostream>
#include <vector>

#include "ala/run/generation_stats.hpp"

namespace ala::cli {

class Progress {
 public:
  Progress(std::ostream& out, bool terminal, int runs, int max_generations, int every = 50);

  void update(const GenerationStats& s);
  void run_finished(int run, bool solved);
  // Draws the final state (terminal) so that the lines stay on screen.
  void finish();

 private:
  struct Line {
    GenerationStats last;
    double best = 0;  // the run's best age so far
    bool started = false;
    bool done = false;
    bool solved = false;
  };
  void redraw();
  void print_plain(const Line& line, const char* note);

  std::ostream& out_;
  bool terminal_;
  int max_generations_;
  int every_;
  std::vector<Line> lines_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace ala::cli
