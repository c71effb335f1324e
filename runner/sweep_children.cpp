#include "sweep_children.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

extern char** environ;

namespace strand::runner {

namespace fs = std::filesystem;

namespace {
extern "C" void count_signal(int) { signals_received = signals_received + 1; }
}  // namespace

volatile std::sig_atomic_t signals_received = 0;

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = count_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a signal ends the poll's sleep at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void nap() {
  const timespec ts{0, 20'000'000};  // 20 ms between polls of the children and messages
  nanosleep(&ts, nullptr);
}

Children::Children(int threads, double timeout)
    : self_(fs::read_symlink("/proc/self/exe").string()), timeout_(timeout) {
  // The environment of every point: this one with OMP_NUM_THREADS set.
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_.emplace_back(*e);
  env_.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
}

void Children::start(std::size_t point, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv{self_.data()}, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env_) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(fmt::format("fork: {}", std::strerror(errno)));
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    const int out = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0) _exit(127);
    dup2(in, 0), dup2(out, 1), dup2(out, 2);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigaction(SIGINT, &dfl, nullptr), sigaction(SIGTERM, &dfl, nullptr);
    execve(self_.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so that no signal to the group can come before the child's own call
  kids_.push_back({pid, point, std::chrono::steady_clock::now()});
}

void Children::forward(int n) {
  for (auto& k : kids_) kill(k.pid, n == 1 ? SIGTERM : SIGKILL);
}

std::vector<Done> Children::poll() {
  std::vector<Done> done;
  const auto now = std::chrono::steady_clock::now();
  for (auto it = kids_.begin(); it != kids_.end();) {
    int status = 0;
    const pid_t r = waitpid(it->pid, &status, WNOHANG);
    if (r == it->pid) {
      Done d{it->point, 0, 0, it->timed_out};
      if (WIFEXITED(status))
        d.exit_code = WEXITSTATUS(status);
      else
        d.signal = WTERMSIG(status), d.exit_code = 128 + d.signal;
      done.push_back(d);
      it = kids_.erase(it);
      continue;
    }
    // --timeout: a point past its time is asked to stop, and killed 10 s later.
    const double age = std::chrono::duration<double>(now - it->started).count();
    if (timeout_ > 0 && age > timeout_ && !it->timed_out) kill(it->pid, SIGTERM), it->timed_out = true;
    if (timeout_ > 0 && age > timeout_ + 10.0) kill(it->pid, SIGKILL);
    ++it;
  }
  return done;
}

}  // namespace strand::runner
