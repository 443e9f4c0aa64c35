#include "cli/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

namespace ala::cli {

Progress::Progress(std::ostream& out, bool terminal, int runs, int max_generations, int every)
    : out_(out),
      terminal_(terminal),
      max_generations_(max_generations),
      every_(every),
      lines_(std::size_t(runs)) {}

void Progress::update(const GenerationStats& s) {
  Line& line = lines_[std::size_t(s.run)];
  line.last = s;
  line.best = std::max(line.best, s.best);
  line.started = true;
  if (terminal_) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_draw_ > std::chrono::milliseconds(100)) {
      last_draw_ = now;
      redraw();
    }
  } else if (s.generation % every_ == 0) {
    print_plain(line, "");
  }
}

void Progress::run_finished(int run, bool solved) {
  Line& line = lines_[std::size_t(run)];
  line.done = true;
  line.solved = solved;
  if (terminal_)
    redraw();
  else
    print_plain(line, solved ? "  solved" : "  finished");
}

void Progress::finish() {
  if (terminal_) redraw();
  out_.flush();
}

void Progress::print_plain(const Line& line, const char* note) {
  char text[160];
  std::snprintf(text, sizeof text, "run %d: generation %d/%d  best %g  mean %.1f%s", line.last.run,
                line.last.generation, max_generations_, line.best, line.last.mean, note);
  out_ << text << '\n' << std::flush;
}

void Progress::redraw() {
  if (drawn_) out_ << "\x1b[" << lines_.size() << "F";  // back to the first run's line
  drawn_ = true;
  constexpr int kBar = 24;
  for (std::size_t r = 0; r < lines_.size(); ++r) {
    const Line& line = lines_[r];
    const int filled = int(double(kBar) * line.last.generation / max_generations_);
    std::string bar(std::size_t(filled), '#');
    bar.resize(kBar, '.');
    char text[200];
    std::snprintf(text, sizeof text, "run %2zu [%s] gen %5d/%d  best %4g  mean %7.2f  %s", r,
                  bar.c_str(), line.last.generation, max_generations_, line.best, line.last.mean,
                  line.solved    ? "solved"
                  : line.done    ? "done"
                  : line.started ? ""
                                 : "waiting");
    out_ << "\x1b[2K" << text << '\n';
  }
  out_.flush();
}

}  // namespace ala::cli
