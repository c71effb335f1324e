#include "progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

Progress::Progress(double t_end, double dt, bool quiet)
    : t_end_(t_end),
      dt_(dt),
      quiet_(quiet),
      terminal_(::isatty(STDERR_FILENO) != 0),
      start_(clock::now()),
      last_(start_) {}

void Progress::update(double t, long step, long total) {
  if (quiet_) return;
  const auto now = clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (terminal_ ? 0.2 : 10.0) && step != total) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = step > 0 ? elapsed * static_cast<double>(total - step) / static_cast<double>(step) : 0.0;
  const std::string line = fmt::format("t = {:.6g} / {:g}  step {}/{}  dt = {:g}  elapsed {:.1f} s  ETA {:.1f} s", t,
                                       t_end_, step, total, dt_, elapsed, eta);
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
