#include "progress.hpp"

#include <algorithm>
#include <cstdio>
#include <unistd.h>

namespace hs::app {

Progress::Progress(std::string label, double total)
    : label_(std::move(label)), total_(total), tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

Progress::~Progress() {
  if (!finished_) finish();
}

void Progress::update(double done, const std::string& note) {
  if (!tty_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100) && done < total_) return;
  last_ = now;
  const double frac = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  const int width = 30;
  const int fill = static_cast<int>(frac * width);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = frac > 1e-6 ? elapsed * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3.0f%%  %.0fs elapsed, %.0fs left  %s\033[K", label_.c_str(), fill,
               "##############################", width - fill, "", 100.0 * frac, elapsed, eta, note.c_str());
  std::fflush(stderr);
}

void Progress::finish(const std::string& note) {
  if (finished_) return;
  finished_ = true;
  if (!tty_) return;
  update(total_, note);
  std::fprintf(stderr, "\n");
}

}  // namespace hs::app
