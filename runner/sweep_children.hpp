// runner sweep: each point a child process of the runner (fork + exec of this executable as a
// plain `runner --model ... --output DIR/pNNNN`), and the signals the sweep forwards to them
// (sweep.cpp explains why).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace strand::runner {

// SIGINT and SIGTERM received by the sweep, counted by the handler install_signal_handlers sets;
// the loop that waits for the points forwards them.
extern volatile std::sig_atomic_t signals_received;
void install_signal_handlers();

// A pause between two polls of the children and the messages (a signal ends it at once).
void nap();

// A finished child.
struct Done {
  std::size_t point = 0;
  int exit_code = 0;  // the process's, or 128 + signal when a signal ended it
  int signal = 0;     // the signal that ended it, if any
  bool timed_out = false;
};

// The points this process runs at once, as child processes.
class Children {
 public:
  // Every point gets this process's environment with OMP_NUM_THREADS = threads; one running
  // longer than timeout seconds (0: no limit) is stopped.
  Children(int threads, double timeout);

  std::size_t running() const { return kids_.size(); }

  // Runs this executable with `args` (its stdout and stderr appended to `log`).
  void start(std::size_t point, const std::vector<std::string>& args, const std::filesystem::path& log);

  // Signal n (1, 2, ...) received by the sweep: the first asks every point to stop after its
  // step (SIGTERM), any later one kills them.
  void forward(int n);

  // The points that ended since the last call; stops those past the timeout.
  std::vector<Done> poll();

 private:
  struct Kid {
    pid_t pid;
    std::size_t point;
    std::chrono::steady_clock::time_point started;
    bool timed_out = false;
  };
  std::string self_;
  double timeout_;
  std::vector<std::string> env_;
  std::vector<Kid> kids_;
};

}  // namespace strand::runner
