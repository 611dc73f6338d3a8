// A progress bar on the terminal (stderr), silent when stderr is not a terminal.
#pragma once

#include <chrono>
#include <string>

namespace hs::app {

class Progress {
 public:
  Progress(std::string label, double total);
  ~Progress();
  void update(double done, const std::string& note = {});
  void finish(const std::string& note = {});

 private:
  std::string label_;
  double total_;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace hs::app
