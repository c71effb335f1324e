// runner: runs one strand model from a TOML config and writes an output folder.
//
//   runner --model curvature2d                         # the model's embedded default experiment
//   runner --model curvature2d --config fig06.toml --output runs/fig06 --set time.dt=0.0005
//   runner --model curvature2d --config fig06.toml --output runs/fig06 --overwrite   # replace the run there
//   runner --list-models
//   runner --model curvature2d --print-config          # the default config, every key documented
//   runner scan-dt --model curvature2d --config share/configs/table_x2_k.toml [--json FILE]
//                                                      # the largest stable fixed dt (scan_dt.cpp)
//   runner sweep --model kirchhoff --config F --vary model.link=0:6:7 --output runs/s [-j N]
//                                                      # one run per point of a grid (sweep.cpp)
//
// Exit codes: 0 success (t_end reached, or a physical stop event of the model), 2 bad input
// (command line or config, an output folder another run holds, a configuration that needs more
// memory than the machine has), 3 the run blew up (a numerical failure, non-finite values
// anywhere), 4 a plugin could not be loaded, 5 the run failed for a reason that is not numerical
// (an error in a model, a solver that did not converge), 130 interrupted, 1 any other failure (an
// output file that could not be written).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <optional>

#include "progress.hpp"
#include "scan_dt.hpp"
#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/output.hpp"
#include "strand/run/run_request.hpp"
#include "strand/run/simulation.hpp"
#include "sweep.hpp"

namespace {

enum Exit { ok = 0, bad_input = 2, blew_up = 3, plugin_failure = 4, failed = 5, interrupted = 130 };

// SIGINT/SIGTERM (and SIGHUP: a closed terminal) ask the run to stop after the current step; the
// checkpoint then holds the state reached. A second signal ends the process at once (exit 130):
// every output file is written to a temporary name and renamed, so the folder keeps the last
// complete checkpoint and outputs. SIGPIPE is ignored: a closed stdout (`runner | head`) must not
// end a run; the progress written there is lost, nothing else.
// Until the first checkpoint is written (the set-up: reading the curve, the reparametrisation,
// the FFT plans, the first diagnostics and snapshot) there is no state to save, and some of its
// stages (an O(N^2) diagnostic, a snapshot of 2^20 points) poll no flag: a signal then ends the
// process at once, leaving a folder without a checkpoint, which holds no run (a rerun on it needs
// neither --overwrite nor --restart); files being written are temporaries the next run removes,
// and an old run set aside by --overwrite is put back by the next run on the folder. The first
// step after it (the stiff symbols, a multistep scheme's start-up substeps) polls the flag.
volatile std::sig_atomic_t stop_signal = 0, in_set_up = 1;
extern "C" void request_stop(int sig) {
  if (in_set_up != 0) {
    static const char message[] = "error: interrupted during the set-up (before the first checkpoint)\n";
    [[maybe_unused]] const ssize_t written = ::write(STDERR_FILENO, message, sizeof message - 1);
    ::_exit(interrupted);
  }
  if (stop_signal != 0) ::_exit(interrupted);
  stop_signal = sig;
}

std::string timestamp() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

struct Options {
  std::string model, config, output, restart;
  std::vector<std::string> sets;
  bool list = false, print_config = false, quiet = false, overwrite = false;
};

int list_models(const strand::PluginLoader& loader) {
  const auto names = loader.available();
  if (names.empty()) {
    std::string dirs;
    for (const auto& d : loader.search_path()) dirs += (dirs.empty() ? "" : ", ") + d.string();
    std::cerr << fmt::format("error: no models found (searched {})\n", dirs);
    return plugin_failure;
  }
  for (const auto& n : names) {
    try {
      const auto info = loader.info(n);
      std::cout << fmt::format("{:<20} {}\n", n, info.summary);
    } catch (const strand::PluginError& e) {
      std::cout << fmt::format("{:<20} (cannot be loaded: {})\n", n, e.what());
    }
  }
  return ok;
}

bool stop_requested() { return stop_signal != 0; }

void install_signal_handlers() {
  strand::set_interrupt_check(stop_requested);  // the first step (at N = 2^20, seconds) polls it
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  std::signal(SIGHUP, request_stop);
  std::signal(SIGPIPE, SIG_IGN);
}

int run(Options opt) {
  const strand::PluginLoader loader;
  if (opt.list) return list_models(loader);
  std::optional<strand::Checkpoint> checkpoint;
  std::optional<strand::FolderLock> lock;  // taken before the folder is read for a restart or written
  if (!opt.restart.empty()) {
    // A restart continues the folder's run with its own resolved config; only the end time
    // may change (anything else would not continue the same computation).
    if (!opt.config.empty()) throw strand::InputError("--restart uses the run's own config.toml; drop --config");
    if (opt.overwrite) throw strand::InputError("--restart continues the run in its folder; drop --overwrite");
    std::string saved_model;
    if (std::error_code ec; std::filesystem::is_directory(opt.restart, ec)) lock.emplace(opt.restart);
    checkpoint = strand::read_checkpoint(std::filesystem::path(opt.restart) / "checkpoint.bin", saved_model);
    if (!opt.model.empty() && opt.model != saved_model)
      throw strand::InputError(
          fmt::format("--restart {}: the run is of model '{}', not '{}'", opt.restart, saved_model, opt.model));
    // --set may extend time.t_end; anything else that changes the computation is refused by
    // Simulation::resume (the checkpoint records N, dt, the scheme and the config's hash).
    opt.model = saved_model;
    opt.config = (std::filesystem::path(opt.restart) / "config.toml").string();
    opt.output = opt.restart;
  }
  if (opt.model.empty())
    throw strand::InputError(fmt::format("--model is required (available: {})", fmt::join(loader.available(), ", ")));

  const strand::PluginInfo info = loader.info(opt.model);
  strand::LoadedModel model = loader.create(opt.model);

  strand::RunRequest request(info);
  if (opt.print_config) {
    // The experiment as written, before validation fills in the defaults.
    const strand::Config experiment = strand::Config::from_string(info.default_toml, opt.model + " default.toml");
    const strand::ResolvedConfig defaults = request.resolve(*model);
    std::cout << fmt::format(
                     "# {}: {}\n"
                     "# The default experiment (the model's default.toml: what `runner -m {}` runs without --config),\n"
                     "# every key with its meaning. A key the experiment does not set shows its default, what a\n"
                     "# config that omits it gets; where the experiment sets another value, a comment line\n"
                     "# \"# default experiment's value; the key's default: ...\" above the key gives the default.\n\n",
                     opt.model, info.summary, opt.model)
              << defaults.config.to_toml(&defaults.spec, &experiment);
    return ok;
  }

  const auto [config, spec] = request.file(opt.config).set(opt.sets).resolve(*model);
  strand::Simulation sim(*model, config);
  const strand::RunSettings& rs = sim.settings();
  if (checkpoint) sim.check_restart(*checkpoint);  // before the folder is touched

  const std::filesystem::path out_dir =
      opt.output.empty() ? fmt::format("runs/{}-{}", opt.model, timestamp()) : opt.output;
  if (!lock) lock.emplace(out_dir);
  // A fresh run sets the folder's old run aside; it is gone once the first checkpoint is written,
  // and comes back if the run fails before that.
  strand::PreviousRun previous =
      checkpoint ? strand::PreviousRun()
                 : strand::prepare_run_folder(out_dir, opt.model, strand::config_hash(config), opt.overwrite);
  strand::OutputFolder folder(out_dir, rs.output_format, rs.output_csv);
  folder.set_run_info({opt.model, rs.n, rs.scheme, rs.dt, rs.adaptive});
  // The first line names the file the run started from; a restart keeps it (its source is the
  // folder's own config.toml).
  std::string header = strand::config_header(opt.model, request.source());
  if (checkpoint) {
    std::ifstream old(out_dir / "config.toml");
    if (std::string line; std::getline(old, line) && line.starts_with("# resolved configuration")) header = line + "\n";
  }
  folder.write_config(header + config.to_toml(&spec));
  folder.set_diagnostic_columns(sim.diagnostic_columns());
  if (checkpoint) folder.resume(checkpoint->t);
  if (!opt.quiet)
    spdlog::info(
        "{}: N = {}, dt = {:g}{}, t_end = {:g}, scheme {}; writing {}", opt.model, rs.n, rs.dt,
        rs.adaptive ? fmt::format(" (adaptive, rtol = {:g}, atol = {:g})", rs.limits.rtol, rs.limits.atol) : "",
        rs.t_end, rs.scheme, out_dir.string());

  Progress progress(rs.t_end, opt.quiet);
  strand::Observer obs;
  obs.diagnostics = [&](double t, const strand::State&, const std::vector<double>& d) { folder.add_diagnostics(t, d); };
  obs.snapshot = [&](double t, const strand::State& u) { folder.write_snapshot(t, model->geometry(u)); };
  obs.progress = [&](double t, long step, long total, double dt) { progress.update(t, step, total, dt); };
  obs.stop_requested = stop_requested;
  bool checkpointed = false;
  obs.checkpoint = [&](const strand::Checkpoint& c) {
    folder.write_checkpoint(opt.model, c);
    if (!checkpointed) {
      folder.flush();  // the old run's files go once the new run's first checkpoint is on disk
      previous.discard();
      checkpointed = true;
      in_set_up = 0;  // from now on a signal stops the run, whose checkpoint holds the state reached
    }
  };
  const strand::RunResult result = checkpoint ? sim.resume(*checkpoint, obs) : sim.run(obs);
  progress.finish();

  folder.write_run_json(request.source(), result);
  if (result.interrupted) {
    std::cerr << "error: " << result.message << "; the output holds the state reached\n";
    return interrupted;
  }
  if (result.blew_up) {
    std::cerr << "error: " << result.message << "\n";
    return blew_up;
  }
  if (result.failed) {
    std::cerr << "error: " << result.message << "\n";
    return failed;
  }
  if (result.event) {
    // A physical end, not a failure: said even with --quiet, as the run's answer.
    std::cout << "done: " << result.message << "\n";
    return ok;
  }
  if (!opt.quiet)
    spdlog::info("done: t = {:g} in {} steps ({} rejected, {} right-hand sides), {:.3f} s; output in {}", result.t,
                 result.steps, result.rejected_steps, result.rhs_evaluations, result.wall_seconds, out_dir.string());
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "strand: curvature-driven curves and filaments without the stiffness of curvature\n"
      "(Hou, Klapper & Si 1998). Runs one model plugin and writes an output folder.",
      "runner"};
  Options opt;
  app.add_option("--model,-m", opt.model, "model plugin to run (see --list-models)");
  app.add_option("--config,-c", opt.config, "TOML configuration (default: the model's embedded experiment)");
  app.add_option("--output,-o", opt.output, "output folder (default: runs/<model>-<time>)");
  app.add_option("--set,-s", opt.sets, "override a config value, section.key=value in TOML syntax (repeatable)");
  app.add_option("--restart", opt.restart,
                 "continue the run in this output folder from its checkpoint (bit for bit; --set time.t_end=... "
                 "may extend it)");
  app.add_flag("--overwrite", opt.overwrite,
               "replace the run that the output folder holds (without it a folder holding another run is refused)");
  app.add_flag("--list-models", opt.list, "list the models that can be loaded");
  app.add_flag("--print-config", opt.print_config,
               "print the model's default experiment, every key with its meaning and default");
  app.add_flag("--quiet,-q", opt.quiet, "no progress or log lines");
  strand::runner::ScanOptions scan;
  CLI::App* scan_cmd =
      app.add_subcommand("scan-dt",
                         "bisect for the largest fixed time step that is stable up to time.t_end (definition: "
                         "share/docs/stability.md); prints every trial");
  scan_cmd->add_option("--model,-m", scan.model, "model plugin")->required();
  scan_cmd->add_option("--config,-c", scan.config, "TOML configuration (default: the model's embedded experiment)");
  scan_cmd->add_option("--set,-s", scan.sets, "override a config value, section.key=value (repeatable)");
  scan_cmd->add_option("--reference-set", scan.reference_sets,
                       "an override for the reference run only, section.key=value (repeatable)");
  scan_cmd->add_option("--json", scan.json, "write the result (dt_max, the reference, every trial) as JSON");
  scan_cmd
      ->add_option("--tolerance", scan.tolerance,
                   "relative agreement of the accuracy diagnostics and the shape with the reference run")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  scan_cmd->add_option("--resolution", scan.resolution, "stop when unstable/stable dt < 1 + this")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  scan_cmd
      ->add_option("--reference-factor", scan.reference_factor, "reference dt = first stable dt found / this factor")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e6));
  scan_cmd->add_option("--reference-dt", scan.reference_dt, "the reference run's dt (overrides the factor)")
      ->check(CLI::PositiveNumber);
  scan_cmd
      ->add_option("--t0", scan.t0,
                   "reach t0 at the config's time.dt, then scan the dt of the continuation to time.t_end")
      ->check(CLI::NonNegativeNumber);
  scan_cmd->add_flag("--end-only", scan.end_only,
                     "compare the accuracy diagnostics at t_end only (default: them and the curves' shape at every "
                     "diagnostics row)");
  scan_cmd->add_flag("--quiet,-q", scan.quiet, "print only the result");
  strand::runner::SweepOptions sweep;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep",
      "run the model at every point of a parameter grid: each point an output folder DIR/pNNNN, one row per point "
      "in DIR/sweep.csv; a rerun skips finished points" +
          std::string(strand::runner::sweep_has_mpi() ? "; under mpirun or srun the points are spread over the ranks"
                                                      : ""));
  sweep_cmd->add_option("--model,-m", sweep.model, "model plugin")->required();
  sweep_cmd->add_option("--config,-c", sweep.config, "TOML configuration (default: the model's embedded experiment)");
  sweep_cmd->add_option("--set,-s", sweep.sets,
                        "override a config value at every point, section.key=value (repeatable)");
  sweep_cmd
      ->add_option("--vary", sweep.varies,
                   "KEY=LIST, LIST v1,v2,... (TOML values), start:stop:count or log:start:stop:count; several --vary "
                   "form the Cartesian product (the last varying fastest)")
      ->required();
  sweep_cmd->add_flag("--zip", sweep.zip, "pair the --vary lists (equally long) instead of their product");
  sweep_cmd->add_option("--output,-o", sweep.output, "the sweep's folder");
  sweep_cmd->add_option("-j,--jobs", sweep.jobs, "points run at once (default: the cores; 1 per rank under MPI)")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--threads", sweep.threads, "OMP_NUM_THREADS of each point")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_option("--timeout", sweep.timeout, "stop a point after this many seconds (it can be continued)")
      ->check(CLI::PositiveNumber);
  sweep_cmd->add_flag("--list", sweep.list, "print the points (one line each) and run nothing");
  sweep_cmd->add_option("--point", sweep.point,
                        "run point K only (1-based; a job array's task) and write no sweep.csv");
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "no progress lines");
  app.set_version_flag("--version",
                       fmt::format("strand runner {} (plugin ABI {})", strand::version, STRAND_ABI_VERSION));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << " (see runner --help)\n";
    return bad_input;
  }
  try {
    if (scan_cmd->parsed()) {
      try {
        return strand::runner::scan_dt(scan);
      } catch (const std::runtime_error& e) {
        if (dynamic_cast<const strand::InputError*>(&e) || dynamic_cast<const strand::PluginError*>(&e)) throw;
        std::cerr << "error: " << e.what() << "\n";
        return blew_up;
      }
    }
    if (sweep_cmd->parsed()) return strand::runner::sweep(sweep);
    install_signal_handlers();
    return run(opt);
  } catch (const strand::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return bad_input;
  } catch (const strand::PluginError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return plugin_failure;
  } catch (const std::logic_error& e) {
    std::cerr << "error: internal error (a bug in a model or the kernel): " << e.what() << "\n";
    return failed;
  } catch (const strand::SolverError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return failed;
  } catch (const strand::Interrupted& e) {
    std::cerr << "error: " << e.what() << "\n";
    return interrupted;
  } catch (const strand::NonFiniteError& e) {
    std::cerr << "error: blew up: " << e.what() << "\n";
    return blew_up;
  } catch (const std::bad_alloc&) {
    // The size comes from the input (grid.N, a model parameter): bad input, with the reason.
    std::cerr << "error: out of memory: this configuration needs more memory than the machine has (grid.N, or a "
                 "model parameter that sets a size)\n";
    return bad_input;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
