// runner sweep: one model run per point of a parameter grid.
//
//   runner sweep --model kirchhoff --config share/configs/sweeps/michell.toml
//       --vary model.gamma=0.5,1,2 --vary model.link=0:6:7 --output runs/michell [-j N]
//
// Every point is an ordinary output folder DIR/pNNNN/ and one row of DIR/sweep.csv (rewritten
// after every point, so it is current while the sweep runs). Before any point runs, each
// point's configuration is validated and the model configured with it, so a bad --vary is one
// line and exit 2. DIR/sweep.points lists the points with a hash of each resolved config: a
// rerun into DIR must define the same points, then skips the finished ones (run.json status
// completed or blew_up, both final results), continues interrupted ones from their checkpoint
// (`runner --restart`, bit for bit the uninterrupted run) and reruns the others from scratch
// in an emptied folder (a failed point, or one that never wrote a checkpoint).
//
// Each point is a child process of the runner (fork + exec of this executable as a plain
// `runner --model ... --output DIR/pNNNN`), not a Simulation in this process:
//  - a point that crashes (a segfault or abort in a plugin, the OOM killer) or hangs (stopped
//    by --timeout) ends only its own process; the sweep records its status and goes on;
//  - a point is exactly the run a user gets from the runner by hand (same code path, folder,
//    exit code), and nothing a model, FFTW or OpenMP keeps between runs can carry from one
//    point to the next: the numbers do not depend on -j, the ranks, or which points ran
//    before in the same process;
//  - each child is its own process group, so a Ctrl-C reaches only the sweep, which forwards
//    it once: every running point stops after its current step and writes its checkpoint; a
//    second signal kills the points at once (their last checkpoint stays). PR_SET_PDEATHSIG
//    stops a point whose sweep died (e.g. killed by a batch system).
// The price is one exec per point, milliseconds against a run's seconds.
//
// MPI (-DSTRAND_MPI=ON, when started by mpirun or srun): rank 0 hands out points one at a
// time as ranks ask for them (dynamic, so long and short points balance), runs points itself
// too, and writes sweep.csv from the point folders, which must be on a file system every rank
// sees. Each rank runs -j points at once (default 1: one point per rank).
#include "sweep.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "strand/config.hpp"
#include "strand/error.hpp"
#include "strand/output.hpp"
#include "strand/plugin.hpp"
#include "strand/simulation.hpp"

#ifdef STRAND_MPI
#include <mpi.h>
#endif

extern char** environ;

namespace strand::runner {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// --vary KEY=LIST

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Items separated by commas outside brackets, braces and quotes (a TOML array or a formula
// string may hold commas).
std::vector<std::string> split_items(const std::string& list) {
  std::vector<std::string> items(1);
  int depth = 0;
  char quote = 0;
  for (char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      items.emplace_back();
      continue;
    }
    items.back() += c;
  }
  for (auto& i : items) i = trim(i);
  return items;
}

std::vector<std::string> split_colons(const std::string& s) {
  std::vector<std::string> out(1);
  for (char c : s)
    if (c == ':')
      out.emplace_back();
    else
      out.back().push_back(c);
  return out;
}

// 15 significant digits: a range's values as a user would write them (0.3, not
// 0.30000000000000004), and the same text on every machine.
std::string range_value(double v) { return fmt::format("{:.15g}", v == 0.0 ? 0.0 : v); }

// One --vary option: the key and its values as TOML text. Throws InputError for a malformed
// LIST (empty, count 0, a log range through zero, ...).
struct Vary {
  std::string option;  // as given: "time.dt=log:1e-3:1e-1:3"
  std::string key;
  std::vector<std::string> values;
};

Vary parse_vary(const std::string& option) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        fmt::format("--vary '{}': expected KEY=LIST (v1,v2,..., start:stop:count or "
                    "log:start:stop:count)",
                    option));
  Vary v;
  v.option = option;
  v.key = trim(std::string_view(option).substr(0, eq));
  const std::string list = trim(std::string_view(option).substr(eq + 1));
  if (v.key.find('.') == std::string::npos || v.key.front() == '.' || v.key.back() == '.')
    throw InputError(fmt::format("--vary {}: the key must be section.key, e.g. time.dt", option));
  if (list.empty()) throw InputError(fmt::format("--vary {}: empty list of values", option));
  const std::vector<std::string> parts = split_colons(list);
  const bool log = parts.size() == 4 && trim(parts[0]) == "log";
  const std::size_t first = log ? 1 : 0;
  // A range when the fields are start:stop:count with numbers for start and stop (a formula
  // such as "a < 1 ? 0 : 1" is a value, not a range).
  if (log || (parts.size() == 3 && number(trim(parts[0])) && number(trim(parts[1])))) {
    const auto start = number(trim(parts[first])), stop = number(trim(parts[first + 1]));
    const std::string count_text = trim(parts[first + 2]);
    const auto count = number(count_text);
    if (!start || !stop) throw InputError(fmt::format("--vary {}: start and stop of a range must be numbers", option));
    if (!count || count_text.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("--vary {}: the count '{}' must be a whole number", option, count_text));
    if (*count < 1) throw InputError(fmt::format("--vary {}: count 0: a range needs at least 1 value", option));
    if (*count > 1e6) throw InputError(fmt::format("--vary {}: count {} is more than 10^6 values", option, *count));
    if (log && !(*start > 0 && *stop > 0))
      throw InputError(fmt::format("--vary {}: a log range needs start > 0 and stop > 0", option));
    const long n = static_cast<long>(*count);
    for (long i = 0; i < n; ++i) {
      const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      const double x = i == n - 1 && n > 1 ? *stop
                       : log               ? *start * std::pow(*stop / *start, f)
                                           : *start + (*stop - *start) * f;
      v.values.push_back(range_value(x));
    }
    return v;
  }
  v.values = split_items(list);
  for (std::size_t i = 0; i < v.values.size(); ++i)
    if (v.values[i].empty()) throw InputError(fmt::format("--vary {}: value {} of the list is empty", option, i + 1));
  return v;
}

// ---------------------------------------------------------------------------------------------
// The points

struct Point {
  std::string name;                      // "p0001"
  std::vector<std::string> assignments;  // KEY=VALUE, one per --vary
  std::vector<std::string> values;
  std::string hash;  // of the resolved configuration (DIR/sweep.points)
};

std::vector<Point> make_points(const std::vector<Vary>& varies, bool zip) {
  std::size_t n = varies.empty() ? 0 : 1;
  for (const auto& v : varies) {
    if (zip && v.values.size() != varies[0].values.size())
      throw InputError(
          fmt::format("--zip: --vary {} has {} values but --vary {} has {}; zipped lists must be "
                      "equally long",
                      v.key, v.values.size(), varies[0].key, varies[0].values.size()));
    if (!zip) n *= v.values.size();
    if (n > 10'000'000) throw InputError("sweep: more than 10^7 points");
  }
  if (zip) n = varies[0].values.size();
  const int width = std::max<int>(4, static_cast<int>(std::to_string(n).size()));
  std::vector<Point> points(n);
  for (std::size_t p = 0; p < n; ++p) {
    points[p].name = fmt::format("p{:0{}}", p + 1, width);
    // The Cartesian product in the order of the --vary options, the last varying fastest.
    std::size_t rest = p;
    std::vector<std::size_t> index(varies.size());
    for (std::size_t k = varies.size(); k-- > 0;) {
      index[k] = zip ? p : rest % varies[k].values.size();
      rest /= varies[k].values.size();
    }
    for (std::size_t k = 0; k < varies.size(); ++k) {
      points[p].values.push_back(varies[k].values[index[k]]);
      points[p].assignments.push_back(varies[k].key + "=" + varies[k].values[index[k]]);
    }
  }
  return points;
}

std::string hex_hash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---------------------------------------------------------------------------------------------
// What a point folder holds: run.json read generically (every number and boolean, nested
// objects flattened as "object.key"), and the last diagnostics row.

struct JsonField {
  std::string key, text;
  bool is_string = false;
};

class JsonReader {
 public:
  explicit JsonReader(const std::string& s) : s_(s) {}
  std::vector<JsonField> fields() {
    std::vector<JsonField> out;
    value("", out);
    return out;
  }

 private:
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  void expect(char c) {
    ws();
    if (i_ >= s_.size() || s_[i_] != c) throw std::runtime_error("malformed run.json");
    ++i_;
  }
  std::string string() {
    expect('"');
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\' && i_ < s_.size()) {
        c = s_[i_++];
        if (c == 'n') c = '\n';
        if (c == 't') c = '\t';
        if (c == 'u') {  // a control character: shown as a space
          i_ += 4;
          c = ' ';
        }
      }
      out += c;
    }
    expect('"');
    return out;
  }
  void value(const std::string& key, std::vector<JsonField>& out) {
    ws();
    if (i_ >= s_.size()) throw std::runtime_error("malformed run.json");
    if (s_[i_] == '{') {
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == '}') return void(++i_);
      do {
        const std::string k = string();
        expect(':');
        value(key.empty() ? k : key + "." + k, out);
        ws();
      } while (i_ < s_.size() && s_[i_] == ',' && ++i_);
      expect('}');
    } else if (s_[i_] == '[') {  // an array: read, not summarised
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == ']') return void(++i_);
      std::vector<JsonField> elements;
      do {
        value(key, elements);
        ws();
      } while (i_ < s_.size() && s_[i_] == ',' && ++i_);
      expect(']');
    } else if (s_[i_] == '"') {
      out.push_back({key, string(), true});
    } else {
      const std::size_t b = i_;
      while (i_ < s_.size() && std::string_view(",}] \n\r\t").find(s_[i_]) == std::string_view::npos) ++i_;
      const std::string text = s_.substr(b, i_ - b);
      out.push_back({key, text == "null" ? "" : text, false});
    }
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line)
    if (c == ',')
      out.emplace_back();
    else
      out.back().push_back(c);
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? "\"\"" : c == '\n' ? " " : std::string(1, c);
  return out + "\"";
}

struct Folder {
  std::optional<std::string> status, message;                  // run.json's
  std::vector<std::pair<std::string, std::string>> numbers;    // run.json's numbers and booleans
  std::vector<std::pair<std::string, std::string>> final_row;  // the last diagnostics row, without t
  bool checkpoint = false;
};

Folder read_folder(const fs::path& dir) {
  Folder f;
  f.checkpoint = fs::exists(dir / "checkpoint.bin");
  if (auto json = read_text(dir / "run.json")) {
    try {
      for (auto& field : JsonReader(*json).fields()) {
        if (field.key == "status" && field.is_string)
          f.status = field.text;
        else if (field.key == "message" && field.is_string)
          f.message = field.text;
        else if (!field.is_string)
          f.numbers.emplace_back(field.key, field.text);
      }
    } catch (const std::runtime_error&) {
      f = Folder{};
      f.checkpoint = fs::exists(dir / "checkpoint.bin");
    }
  }
  if (auto csv = read_text(dir / "diagnostics.csv")) {
    // Complete lines only: the header and the last row written.
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = csv->find('\n', b)) != std::string::npos; b = e + 1)
      lines.push_back(csv->substr(b, e - b));
    if (lines.size() >= 2) {
      const auto names = split_csv_line(lines.front()), values = split_csv_line(lines.back());
      for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
        if (names[i] != "t") f.final_row.emplace_back(names[i], values[i]);
    }
  }
  return f;
}

bool finished_status(const std::optional<std::string>& s) { return s && (*s == "completed" || *s == "blew_up"); }

// The runner's exit codes (main.cpp) as statuses.
std::string status_of_exit(int code) {
  switch (code) {
    case 0:
      return "completed";
    case 2:
      return "bad_input";
    case 3:
      return "blew_up";
    case 4:
      return "plugin_failure";
    case 5:
      return "failed";
    case 130:
      return "interrupted";
  }
  return fmt::format("exit_{}", code);
}

// One row of sweep.csv.
struct Row {
  std::string status = "pending";
  std::optional<int> exit_code;
  std::string message;
  Folder folder;
};

// ---------------------------------------------------------------------------------------------
// Signals: counted, forwarded to the running points by the loop that waits for them.

volatile std::sig_atomic_t signals_received = 0;
extern "C" void count_signal(int) { signals_received = signals_received + 1; }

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
  Children(int threads, double timeout) : self_(fs::read_symlink("/proc/self/exe").string()), timeout_(timeout) {
    // The environment of every point: this one with OMP_NUM_THREADS set.
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env_.emplace_back(*e);
    env_.push_back(fmt::format("OMP_NUM_THREADS={}", threads));
  }

  std::size_t running() const { return kids_.size(); }

  // Runs this executable with `args` (its stdout and stderr appended to `log`).
  void start(std::size_t point, const std::vector<std::string>& args, const fs::path& log) {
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

  // Signal n (1, 2, ...) received by the sweep: the first asks every point to stop after its
  // step (SIGTERM), any later one kills them.
  void forward(int n) {
    for (auto& k : kids_) kill(k.pid, n == 1 ? SIGTERM : SIGKILL);
  }

  std::vector<Done> poll() {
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

// ---------------------------------------------------------------------------------------------
// MPI, when this process was started by an MPI launcher.

class Ranks {
 public:
  enum Tag { request = 1, assign = 2, result = 3, bye = 4 };
  explicit Ranks(bool wanted) {
#ifdef STRAND_MPI
    // Started by mpirun or srun (their environment); a plain `runner sweep` does not
    // initialise MPI (a singleton MPI_Init would start Open MPI's daemon for nothing).
    if (wanted && (std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_SIZE"))) {
      MPI_Init(nullptr, nullptr);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
      MPI_Comm_size(MPI_COMM_WORLD, &size_);
      active_ = true;
    }
#else
    (void)wanted;
#endif
  }
  ~Ranks() {
#ifdef STRAND_MPI
    if (!active_) return;
    // Wait for every rank without spinning (a rank done early would otherwise busy-wait in
    // MPI_Finalize, taking a core from the points still running).
    MPI_Request r;
    MPI_Ibarrier(MPI_COMM_WORLD, &r);
    for (int flag = 0; MPI_Test(&r, &flag, MPI_STATUS_IGNORE), !flag;) nap();
    MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  int max(int v) const {
#ifdef STRAND_MPI
    if (active_) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
#endif
    return v;
  }
  [[noreturn]] void abort() const {
#ifdef STRAND_MPI
    if (active_) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    std::exit(1);
  }
  // Messages of three integers.
  void send(int to, Tag tag, long a = 0, long b = 0, long c = 0) const {
#ifdef STRAND_MPI
    if (!active_) return;
    long m[3] = {a, b, c};
    MPI_Send(m, 3, MPI_LONG, to, tag, MPI_COMM_WORLD);
#else
    (void)to, (void)tag, (void)a, (void)b, (void)c;
#endif
  }
  // A message waiting for this rank: its source, tag and content.
  struct Message {
    int from = 0, tag = 0;
    long m[3] = {0, 0, 0};
  };
  std::optional<Message> receive(bool wait, int from = -1) const {
#ifdef STRAND_MPI
    if (!active_) return std::nullopt;
    const int source = from < 0 ? MPI_ANY_SOURCE : from;
    MPI_Status st;
    if (!wait) {
      int flag = 0;
      MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) return std::nullopt;
    } else {
      MPI_Probe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    }
    Message msg;
    MPI_Recv(msg.m, 3, MPI_LONG, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    msg.from = st.MPI_SOURCE, msg.tag = st.MPI_TAG;
    return msg;
#else
    (void)wait, (void)from;
    return std::nullopt;
#endif
  }

 private:
  int rank_ = 0, size_ = 1;
  bool active_ = false;
};

// ---------------------------------------------------------------------------------------------

class Sweep {
 public:
  explicit Sweep(const SweepOptions& opt) : opt_(opt), dir_(opt.output) {
    if (opt.model.empty()) throw InputError("sweep: --model is required");
    if (opt.varies.empty()) throw InputError("sweep: give at least one --vary KEY=LIST");
    if (opt.output.empty() && !opt.list) throw InputError("sweep: --output DIR is required");
    for (const auto& o : opt.varies) {
      varies_.push_back(parse_vary(o));
      for (std::size_t k = 0; k + 1 < varies_.size(); ++k)
        if (varies_[k].key == varies_.back().key)
          throw InputError(fmt::format("--vary {}: the key {} is varied twice", o, varies_.back().key));
    }
    points_ = make_points(varies_, opt.zip);
    if (opt.point && (*opt.point < 1 || static_cast<std::size_t>(*opt.point) > points_.size()))
      throw InputError(fmt::format("--point {}: the sweep has points 1 to {}", *opt.point, points_.size()));
  }

  // Every point's configuration validated and the model configured with it, so that a bad
  // value is reported before any point runs; each point's resolved config hashed.
  void validate() {
    const PluginLoader loader;
    const PluginInfo info = loader.info(opt_.model);
    LoadedModel model = loader.create(opt_.model);
    for (auto& p : points_) {
      Config c = opt_.config.empty() ? Config::from_string(info.default_toml, opt_.model + " default.toml")
                                     : Config::from_file(opt_.config);
      for (const auto& s : opt_.sets) c.set(s);
      for (std::size_t k = 0; k < varies_.size(); ++k) c.set(p.assignments[k], "--vary " + varies_[k].option);
      validated_spec(*model, c);
      const Simulation configured(*model, c);
      p.hash = hex_hash(c.to_toml());
    }
  }

  const std::vector<Point>& points() const { return points_; }

  std::string listing() const {
    std::string out;
    for (const auto& p : points_) out += fmt::format("{} {}\n", p.name, fmt::join(p.assignments, " "));
    return out;
  }

  // DIR/sweep.points: written on the first run, compared on a rerun.
  void claim_folder() const {
    std::string points;
    for (const auto& p : points_) points += fmt::format("{} {} {}\n", p.name, p.hash, fmt::join(p.assignments, " "));
    const fs::path manifest = dir_ / "sweep.points";
    // The points are compared, not the heading: the same config may be named by another path.
    if (auto old = read_text(manifest)) {
      if (old->substr(old->find('\n') + 1) == points) return;
      throw InputError(
          fmt::format("--output {}: the folder holds another sweep ({} defines other points or "
                      "configurations); give another --output",
                      dir_.string(), manifest.string()));
    }
    fs::create_directories(dir_ / "logs");
    write_atomically(manifest, fmt::format("# runner sweep --model {} --config {}: each point's folder, the hash of "
                                           "its resolved configuration and its values\n",
                                           opt_.model, opt_.config.empty() ? "(default)" : opt_.config) +
                                   points);
  }

  // The points still to run, in order; the rows of the finished ones filled in.
  std::vector<std::size_t> todo() {
    rows_.assign(points_.size(), Row{});
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      Row& r = rows_[i];
      r.folder = read_folder(dir_ / points_[i].name);
      if (finished_status(r.folder.status)) {
        r.status = *r.folder.status;
        r.exit_code = r.status == "completed" ? 0 : 3;
        r.message = r.folder.message.value_or("");
        ++skipped_;
      } else {
        if (r.folder.status) r.status = "pending (" + *r.folder.status + ")";
        out.push_back(i);
      }
    }
    return out;
  }

  // Starts point i: continued from its checkpoint when it was interrupted (or killed before
  // it wrote run.json) and the checkpoint is readable, else from scratch in an emptied folder
  // (the folder of a failed point holds a run the new one must not mix with).
  void start(Children& kids, std::size_t i) const {
    const Point& p = points_[i];
    const fs::path dir = dir_ / p.name;
    const Folder f = read_folder(dir);
    std::vector<std::string> args{"-q"};
    if (f.checkpoint && f.status.value_or("interrupted") == "interrupted" && readable_checkpoint(dir)) {
      args.insert(args.end(), {"--restart", dir.string()});
    } else {
      fs::remove_all(dir);
      args.insert(args.end(), {"--model", opt_.model});
      if (!opt_.config.empty()) args.insert(args.end(), {"--config", opt_.config});
      for (const auto& s : opt_.sets) args.insert(args.end(), {"--set", s});
      for (const auto& a : p.assignments) args.insert(args.end(), {"--set", a});
      args.insert(args.end(), {"--output", dir.string()});
    }
    fs::create_directories(dir_ / "logs");
    kids.start(i, args, dir_ / "logs" / (p.name + ".log"));
  }

  bool readable_checkpoint(const fs::path& dir) const {
    try {
      std::string model;
      read_checkpoint(dir / "checkpoint.bin", model);
      return model == opt_.model;
    } catch (const InputError&) {
      return false;
    }
  }

  // A point ended: its row from its folder and how its process ended.
  void record(const Done& d) {
    Row& r = rows_[d.point];
    r.folder = read_folder(dir_ / points_[d.point].name);
    r.exit_code = d.exit_code;
    r.message = r.folder.message.value_or("");
    if (d.timed_out) {
      r.status = "timeout";
      r.message = fmt::format("stopped after --timeout {:g} s", opt_.timeout);
    } else if (d.signal) {
      r.status = "crashed";
      r.message = fmt::format("killed by signal {} ({})", d.signal, strsignal(d.signal));
    } else {
      r.status = status_of_exit(d.exit_code);
      if (d.exit_code == 2 || d.exit_code == 4 || d.exit_code == 127)
        r.message = fmt::format("see {}", (dir_ / "logs" / (points_[d.point].name + ".log")).string());
    }
    ++ended_;
    if (!opt_.quiet)
      std::cout << fmt::format("{}{} {}: {}{}",
                               opt_.point ? "" : fmt::format("[{}/{}] ", ended_ + skipped_, points_.size()),
                               points_[d.point].name, fmt::join(points_[d.point].assignments, " "), r.status,
                               r.message.empty() ? "" : " (" + r.message + ")")
                << std::endl;
    if (!opt_.point) write_csv();
  }

  bool finished(std::size_t i) const { return finished_status(rows_[i].status); }

  void write_csv() const {
    std::vector<std::string> numbers, finals;
    auto add = [](std::vector<std::string>& names, const std::string& n) {
      if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
    };
    for (const auto& r : rows_) {
      for (const auto& [k, v] : r.folder.numbers) add(numbers, k);
      for (const auto& [k, v] : r.folder.final_row) add(finals, k);
    }
    auto lookup = [](const std::vector<std::pair<std::string, std::string>>& fields, const std::string& name) {
      for (const auto& [k, v] : fields)
        if (k == name) return v;
      return std::string();
    };
    std::string csv = "point";
    for (const auto& v : varies_) csv += "," + csv_field(v.key);
    csv += ",status,exit_code";
    for (const auto& n : numbers) csv += "," + n;
    // A diagnostic named like a run.json field is written final_<name>.
    for (const auto& n : finals)
      csv += "," + (std::find(numbers.begin(), numbers.end(), n) == numbers.end() ? n : "final_" + n);
    csv += ",message\n";
    for (std::size_t i = 0; i < points_.size(); ++i) {
      const Row& r = rows_[i];
      csv += points_[i].name;
      for (const auto& v : points_[i].values) csv += "," + csv_field(v);
      csv += "," + r.status + "," + (r.exit_code ? std::to_string(*r.exit_code) : "");
      for (const auto& n : numbers) csv += "," + lookup(r.folder.numbers, n);
      for (const auto& n : finals) csv += "," + lookup(r.folder.final_row, n);
      csv += "," + csv_field(r.message) + "\n";
    }
    write_atomically(dir_ / "sweep.csv", csv);
  }

  // The sweep's exit code and its summary line.
  int summary(bool interrupted) const {
    std::map<std::string, int> by_status;
    for (const auto& r : rows_) ++by_status[r.status];
    std::string counts;
    for (const auto& [s, n] : by_status) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, s);
    const int unfinished = static_cast<int>(points_.size()) - by_status["completed"] - by_status["blew_up"];
    if (!opt_.quiet || interrupted || unfinished > 0)
      (interrupted || unfinished > 0 ? std::cerr : std::cout)
          << fmt::format("{}sweep: {} points ({}; {} finished earlier); {}{}\n",
                         interrupted      ? "error: interrupted; "
                         : unfinished > 0 ? "error: "
                                          : "",
                         points_.size(), counts, skipped_, (dir_ / "sweep.csv").string(),
                         unfinished > 0 ? "; run the same command again to continue or retry the rest" : "");
    return interrupted ? 130 : unfinished > 0 ? 5 : 0;
  }

 private:
  const SweepOptions& opt_;
  fs::path dir_;
  std::vector<Vary> varies_;
  std::vector<Point> points_;
  std::vector<Row> rows_;
  std::size_t skipped_ = 0, ended_ = 0;
};

int default_jobs(const Ranks& ranks) {
  if (ranks.distributed()) return 1;
  return std::max(1u, std::thread::hardware_concurrency());
}

// Runs the points of `todo` with `jobs` at a time here and, on rank 0 of several, hands the rest
// out to the other ranks as they ask. Returns whether the sweep was interrupted.
bool run_points(Sweep& sweep, const std::vector<std::size_t>& todo, int jobs, const Ranks& ranks, Children& kids) {
  std::size_t next = 0;
  int forwarded = 0;
  int workers = ranks.size() - 1;  // ranks that may still ask for points
  auto stopping = [] { return signals_received > 0; };
  while (true) {
    if (signals_received > forwarded) kids.forward(++forwarded);
    while (!stopping() && next < todo.size() && kids.running() < static_cast<std::size_t>(jobs))
      sweep.start(kids, todo[next++]);
    bool busy = false;
    for (const Done& d : kids.poll()) sweep.record(d), busy = true;
    while (auto msg = ranks.receive(false)) {
      busy = true;
      if (msg->tag == Ranks::request) {
        if (!stopping() && next < todo.size()) {
          ranks.send(msg->from, Ranks::assign, static_cast<long>(todo[next++]));
        } else {
          ranks.send(msg->from, Ranks::assign, -1);
          --workers;
        }
      } else if (msg->tag == Ranks::result) {
        // The third number is the signal that ended the point, negative (-1 - signal) after a timeout.
        const long s = msg->m[2];
        sweep.record({static_cast<std::size_t>(msg->m[0]), static_cast<int>(msg->m[1]),
                      static_cast<int>(s < 0 ? -1 - s : s), s < 0});
      } else if (msg->tag == Ranks::bye) {
        --workers;
      }
    }
    if (kids.running() == 0 && workers == 0 && (next == todo.size() || stopping())) break;
    if (!busy) nap();
  }
  return stopping();
}

// A rank other than 0: asks rank 0 for a point whenever it has a free slot, reports each
// point's end, and leaves when told there is nothing left (or when stopped).
bool work(const Sweep& sweep, int jobs, const Ranks& ranks, Children& kids) {
  bool done = false;
  int forwarded = 0;
  while (true) {
    const bool stopping = signals_received > 0;
    if (signals_received > forwarded) kids.forward(++forwarded);
    bool busy = false;
    while (!done && !stopping && kids.running() < static_cast<std::size_t>(jobs)) {
      ranks.send(0, Ranks::request);
      const auto msg = ranks.receive(true, 0);
      if (msg->m[0] < 0) {
        done = true;
      } else {
        sweep.start(kids, static_cast<std::size_t>(msg->m[0]));
        busy = true;
      }
    }
    for (const Done& d : kids.poll())
      ranks.send(0, Ranks::result, static_cast<long>(d.point), d.exit_code, d.timed_out ? -1 - d.signal : d.signal),
          busy = true;
    if (kids.running() == 0 && (done || stopping)) break;
    if (!busy) nap();
  }
  if (!done) ranks.send(0, Ranks::bye);
  return signals_received > 0;
}

}  // namespace

bool sweep_has_mpi() {
#ifdef STRAND_MPI
  return true;
#else
  return false;
#endif
}

int sweep(const SweepOptions& opt) {
  const Ranks ranks(!opt.list && !opt.point);
  // Every rank parses the points; rank 0 validates them, claims the folder and reports an error
  // (the others leave quietly with its exit code).
  std::exception_ptr error;
  int code = 0;
  std::optional<Sweep> s;
  std::vector<std::size_t> todo;
  try {
    s.emplace(opt);
    if (ranks.rank() == 0) {
      s->validate();
      if (opt.list) {
        std::cout << s->listing();
        return 0;
      }
      s->claim_folder();
    }
  } catch (const InputError&) {
    error = std::current_exception(), code = 2;
  } catch (const PluginError&) {
    error = std::current_exception(), code = 4;
  }
  code = ranks.max(code);
  if (code != 0) {
    if (error) std::rethrow_exception(error);
    return code;
  }
  const int jobs = opt.jobs > 0 ? opt.jobs : default_jobs(ranks);
  Children kids(opt.threads, opt.timeout);
  install_signal_handlers();
  try {
    if (opt.point) {  // one point (a job array's task): its own exit code, no sweep.csv
      const std::size_t i = static_cast<std::size_t>(*opt.point - 1);
      todo = s->todo();
      const std::string& name = s->points()[i].name;
      if (std::find(todo.begin(), todo.end(), i) == todo.end()) {
        if (!opt.quiet) std::cout << fmt::format("{}: finished earlier\n", name);
        return 0;
      }
      if (run_points(*s, {i}, 1, ranks, kids)) return 130;
      return s->finished(i) ? 0 : 5;
    }
    if (ranks.rank() > 0) return work(*s, jobs, ranks, kids) ? 130 : 0;
    todo = s->todo();
    s->write_csv();
    if (!opt.quiet)
      std::cout << fmt::format("sweep: {} points, {} to run{}, {} at a time{}; output in {}\n", s->points().size(),
                               todo.size(), todo.size() < s->points().size() ? " (the others finished earlier)" : "",
                               std::min<std::size_t>(jobs, std::max<std::size_t>(todo.size(), 1)),
                               ranks.distributed() ? fmt::format(" on each of {} ranks", ranks.size()) : "",
                               opt.output);
    const bool interrupted = run_points(*s, todo, jobs, ranks, kids);
    s->write_csv();
    return s->summary(interrupted);
  } catch (const std::exception& e) {
    if (!ranks.distributed()) throw;
    std::cerr << fmt::format("error: rank {}: {}\n", ranks.rank(), e.what());
    ranks.abort();
  }
}

}  // namespace strand::runner
