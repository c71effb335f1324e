#include "progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

Progress::Progress(double t_end, bool quiet)
    : t_end_(t_end), quiet_(quiet), terminal_(::isatty(STDERR_FILENO) != 0), start_(clock::now()), last_(start_) {}

void Progress::update(double t, long step, long total, double dt) {
  if (quiet_) return;
  if (t_start_ < 0.0) t_start_ = t - dt;  // a restarted run's first update
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (terminal_ ? 0.2 : 10.0) && step != total && t < t_end_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = t > t_start_ ? elapsed * (t_end_ - t) / (t - t_start_) : 0.0;
  const std::string steps = total > 0 ? fmt::format("{}/{}", step, total) : fmt::format("{}", step);
  const std::string line = fmt::format("t = {:.6g} / {:g}  step {}  dt = {:.3g}  elapsed {:.1f} s  ETA {:.1f} s", t,
                                       t_end_, steps, dt, elapsed, eta);
  if (terminal_) {
    std::fprintf(stderr, "\r%-90s", line.c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else {
    spdlog::info("{}", line);
  }
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}
