// Progress of a long run: one updating line on a terminal, a log line every 10 s otherwise.
#pragma once

#include <chrono>

class Progress {
 public:
  Progress(double t_end, bool quiet);
  // total: the steps of a fixed-step run, 0 when adaptive (the ETA then from t); dt: the last step.
  void update(double t, long step, long total, double dt);
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  double t_end_, t_start_ = -1.0;
  bool quiet_, terminal_, drawn_ = false;
  clock::time_point start_, last_;
};
