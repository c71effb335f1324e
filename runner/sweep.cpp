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
//
// The parts: sweep_grid (the points of the --vary options), sweep_children (a point's process
// and the signals), sweep_ranks (MPI), sweep_results (a point's folder read back, sweep.csv),
// sweep_resume (sweep.points, what a rerun continues); here the sweep that drives them.
#include "sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/output.hpp"
#include "strand/run/run_request.hpp"
#include "strand/run/simulation.hpp"
#include "sweep_children.hpp"
#include "sweep_grid.hpp"
#include "sweep_ranks.hpp"
#include "sweep_results.hpp"
#include "sweep_resume.hpp"

namespace strand::runner {

namespace fs = std::filesystem;

namespace {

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
    RunRequest every_point(info);
    every_point.file(opt_.config).set(opt_.sets);
    for (auto& p : points_) {
      RunRequest request = every_point;
      for (std::size_t k = 0; k < varies_.size(); ++k) request.set(p.assignments[k], "--vary " + varies_[k].option);
      const Config c = request.resolve(*model).config;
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
    runner::claim_folder(dir_, points_,
                         fmt::format("# runner sweep --model {} --config {}: each point's folder, the hash of its "
                                     "resolved configuration and its values",
                                     opt_.model, opt_.config.empty() ? "(default)" : opt_.config));
  }

  // The points still to run, in order; the rows of the finished ones filled in.
  std::vector<std::size_t> todo() {
    rows_.assign(points_.size(), Row{});
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < points_.size(); ++i) {
      Row& r = rows_[i];
      r.folder = read_point_folder(dir_ / points_[i].name);
      if (finished_status(r.folder.status)) {
        r.status = *r.folder.status;
        r.exit_code = r.status == "blew_up" ? 3 : 0;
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
    std::vector<std::string> args{"-q"};
    if (continues_from_checkpoint(dir, read_point_folder(dir), opt_.model)) {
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

  // A point ended: its row from its folder and how its process ended.
  void record(const Done& d) {
    Row& r = rows_[d.point];
    r.folder = read_point_folder(dir_ / points_[d.point].name);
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
      if (d.exit_code == 0 && r.folder.status == "event") r.status = "event";  // a physical end, exit 0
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

  void write_csv() const { write_atomically(dir_ / "sweep.csv", sweep_csv(varies_, points_, rows_)); }

  // The sweep's exit code and its summary line.
  int summary(bool interrupted) const {
    std::map<std::string, int> by_status;
    for (const auto& r : rows_) ++by_status[r.status];
    std::string counts;
    for (const auto& [s, n] : by_status) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", n, s);
    const int unfinished =
        static_cast<int>(points_.size()) - by_status["completed"] - by_status["event"] - by_status["blew_up"];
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
