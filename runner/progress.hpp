// Progress of a long run: one updating line on a terminal, a log line every 10 s otherwise.
#pragma once

#include <chrono>

class Progress {
 public:
  Progress(double t_end, double dt, bool quiet);
  void update(double t, long step, long total);
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  double t_end_, dt_;
  bool quiet_, terminal_, drawn_ = false;
  clock::time_point start_, last_;
};
