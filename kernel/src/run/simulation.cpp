#include "strand/run/simulation.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "strand/error.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/run/output.hpp"
#include "strand/time/stepper.hpp"

namespace strand {

namespace {
// |I0| at or below this is round-off of an O(1) invariant that starts at zero.
constexpr double absolute_drift_below = 1e-12;
}  // namespace

RunSettings RunSettings::from(const Config& config) {
  RunSettings s;
  s.n = static_cast<int>(config.integer("grid.N"));
  s.dt = config.real("time.dt");
  s.t_end = config.real("time.t_end");
  s.output_every = config.real("output.every");
  s.diagnostics_every =
      config.has("output.diagnostics_every") ? config.real("output.diagnostics_every") : s.output_every;
  s.scheme = config.string("time.scheme");
  const std::string format = config.string("output.format");
  s.output_format = format == "hdf5" ? OutputFormat::hdf5 : format == "both" ? OutputFormat::both : OutputFormat::vtp;
  s.output_csv = config.boolean("output.csv");
  if (s.output_format != OutputFormat::vtp && !has_hdf5())
    config.fail("output.format", "this build has no HDF5 output (install Debian's libhdf5-dev and rebuild)");
  s.adaptive = config.boolean("time.adaptive");
  s.limits.rtol = config.real("time.rtol");
  s.limits.atol = config.real("time.atol");
  s.limits.dt_min = config.real("time.dt_min");
  s.limits.dt_max = config.has("time.dt_max") ? config.real("time.dt_max") : s.t_end;
  s.tail_limit = config.real("run.tail_limit");
  s.closure_limit = config.real("run.closure_limit");
  if (config.has("run.invariant_limit")) s.invariant_limit = config.real("run.invariant_limit");
  const std::string kind = config.string("filter.kind");
  s.filter.kind = kind == "krasny"        ? FilterKind::krasny
                  : kind == "exponential" ? FilterKind::exponential
                                          : FilterKind::none;
  s.filter.threshold = config.real("filter.threshold");
  s.filter.strength = config.real("filter.strength");
  s.filter.order = static_cast<int>(config.integer("filter.order"));
  s.filter.step = config.has("filter.dt") ? config.real("filter.dt") : s.dt;
  s.filter.in_stiff_part = config.boolean("filter.in_stiff_part");
  return s;
}

ConfigSpec validated_spec(const Model& model, Config& config) {
  ConfigSpec spec;
  declare_kernel_keys(spec);
  model.declare(spec);
  config.validate(spec);
  return spec;
}

namespace {
// The model's scheme requirement against the scheme's kind (never its name). A refusal names
// the formulation by model.formulation when the model has that key, and suggests a scheme: an
// explicit one, or the model's default scheme.
void require_suitable_scheme(const Model& model, const ImexScheme& scheme, const Config& config) {
  const SchemeRequirement need = model.scheme_requirement();
  const std::string formulation = config.has("model.formulation")
                                      ? fmt::format("model.formulation = \"{}\"", config.string("model.formulation"))
                                      : std::string("this model");
  if (need == SchemeRequirement::explicit_only && !scheme.explicit_rk()) {
    std::vector<std::string> explicit_schemes;
    for (const ImexScheme& s : schemes())
      if (s.explicit_rk()) explicit_schemes.push_back(fmt::format("\"{}\"", s.name));
    config.fail("time.scheme", fmt::format("{} is explicit, with no stiff part for an IMEX scheme to treat implicitly: "
                                           "set time.scheme = {}",
                                           formulation, fmt::join(explicit_schemes, " or ")));
  }
  if (need == SchemeRequirement::imex && scheme.explicit_rk()) {
    ConfigSpec spec;
    declare_kernel_keys(spec);
    model.declare(spec);
    const std::string usual = std::get<std::string>(*spec.find("time.scheme")->fallback);
    config.fail("time.scheme", fmt::format("{} treats its stiff part implicitly: choose an IMEX scheme such as \"{}\" "
                                           "(\"{}\" is explicit and would step the stiff part explicitly)",
                                           formulation, usual, scheme.name));
  }
}
}  // namespace

namespace {
// The memory a run may use, in bytes, and where the figure comes from: the cgroup's limit
// (memory.max, v2; memory.limit_in_bytes, v1) when one is set, else MemAvailable of
// /proc/meminfo, the smaller of the two; STRAND_MEMORY_AVAILABLE (bytes) stands in for both
// (tests). Nothing known: no limit.
std::optional<std::pair<double, std::string>> available_memory() {
  if (const char* pretend = std::getenv("STRAND_MEMORY_AVAILABLE"))
    return std::pair(std::strtod(pretend, nullptr), std::string("STRAND_MEMORY_AVAILABLE"));
  std::optional<std::pair<double, std::string>> best;
  auto consider = [&](double bytes, std::string source) {
    if (bytes > 0 && (!best || bytes < best->first)) best = std::pair(bytes, std::move(source));
  };
  std::ifstream groups("/proc/self/cgroup");
  for (std::string line; std::getline(groups, line);) {
    // "0::/path" (v2) or "N:memory:/path" (v1); a namespaced cgroup shows "/" at its root.
    const auto first = line.find(':'), second = line.find(':', first + 1);
    if (first == std::string::npos || second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1), path = line.substr(second + 1);
    const bool v2 = controllers.empty();
    if (!v2 && controllers != "memory") continue;
    for (const std::string& dir : {std::string(v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory") + path,
                                   std::string(v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory")}) {
      const std::string file = dir + (v2 ? "/memory.max" : "/memory.limit_in_bytes");
      std::ifstream in(file);
      std::string value;
      if (!(in >> value)) continue;
      if (value != "max") consider(std::strtod(value.c_str(), nullptr), file);
      break;
    }
  }
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double kib = 0.0;
    meminfo >> kib;
    if (key == "MemAvailable:") consider(kib * 1024.0, "MemAvailable in /proc/meminfo");
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return best;
}

// Refuses (InputError at grid.N) a run whose estimated memory exceeds what is available.
void require_memory(const Config& config, double needed, const std::string& what) {
  const auto available = available_memory();
  if (!available || needed <= available->first) return;
  const double gib = 1024.0 * 1024.0 * 1024.0;
  config.fail("grid.N",
              fmt::format("N = {} needs about {:.3g} GiB ({}), more than the {:.3g} GiB available ({})",
                          config.integer("grid.N"), needed / gib, what, available->first / gib, available->second));
}
}  // namespace

std::uint64_t config_hash(const Config& config) {
  Config c = config;
  c.set("time.t_end=0.0");
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char ch : c.to_toml()) h = (h ^ ch) * 1099511628211ull;
  return h;
}

Simulation::Simulation(Model& model, const Config& config) : model_(model), settings_(RunSettings::from(config)) {
  if (settings_.n % 2 != 0) config.fail("grid.N", "must be even");
  // The step count bounds every loop of the run; it must be a count a long holds exactly.
  if (!(settings_.t_end / settings_.dt <= 1e15))
    config.fail("time.dt",
                fmt::format("time.t_end / time.dt = {:.3g} steps, more than 1e15", settings_.t_end / settings_.dt));
  const ImexScheme& scheme = scheme_by_name(settings_.scheme);
  if (settings_.adaptive && !scheme.embedded())
    config.fail("time.scheme",
                fmt::format("time.adaptive needs a scheme with an error estimate (ark213, ars222, ark324, "
                            "ark436); {} has no variable-step form",
                            settings_.scheme));
  if (settings_.adaptive && settings_.limits.dt_min > settings_.limits.dt_max)
    config.fail("time.dt_min", fmt::format("exceeds time.dt_max = {:g}", settings_.limits.dt_max));
  settings_.period = model.period(config);
  // Checked before anything of size N is allocated: the set-up's reparametrisation (of a curve
  // in up to 3 dimensions; the model's is not known before configure) ...
  const double n = settings_.n;
  require_memory(config, static_cast<double>(equal_arclength_bytes(3, settings_.n)),
                 "the equal-arclength reparametrisation of the initial curve");
  grid_ = std::make_unique<SpectralGrid>(settings_.n, settings_.period);
  model_.configure(config, *grid_);
  // ... and, once the model's layout is known, the run: the stepper's arrays and the run's own
  // states (the state, the last good one, an adaptive step's trial, the result), and as many
  // again for the model's right-hand side and its temporaries.
  const double state_bytes =
      sizeof(double) * (static_cast<double>(model_.layout()->fields.size()) * n + model_.layout()->scalars.size());
  const int states = Stepper::state_arrays(scheme) + 4 + 4;
  require_memory(config, states * state_bytes,
                 fmt::format("{} state-sized arrays of {} fields: the {} stepper's, the run's, the model's", states,
                             model_.layout()->fields.size(), scheme.name));
  require_suitable_scheme(model_, scheme, config);
  if (auto why = model.refuse_scheme(scheme, settings_.dt, *grid_)) {
    if (!config.boolean("time.override_refusal"))
      config.fail("time.scheme", *why + " (time.override_refusal = true runs it anyway)");
    spdlog::warn("time.scheme = \"{}\" runs although the model refuses it: {}", settings_.scheme, *why);
  }
  check_stiff_blocks(model_.stiff_blocks(), *model_.layout());
  DiagnosticTable table;
  model_.declare_diagnostics(table);
  columns_ = table.columns();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].role == Role::closure) closures_.push_back(i);
    if (columns_[i].role == Role::invariant) invariants_.push_back(i);
    if (columns_[i].jump_limit && columns_[i].role != Role::invariant)
      throw std::logic_error(fmt::format("diagnostic '{}' must not jump but is not an invariant", columns_[i].name));
  }
  measurement_ = Measurement(columns_.size());
  columns_.emplace_back("dt");  // the step that reached the row's time (0 at the start)
  config_hash_ = config_hash(config);
}

Simulation::~Simulation() = default;

void Simulation::set_baselines(const State& u, const std::vector<double>& diagnostics) {
  closure_baseline_.clear();
  invariant_baseline_.clear();
  for (std::size_t i : closures_) closure_baseline_.push_back(diagnostics.at(i));
  for (std::size_t i : invariants_) invariant_baseline_.push_back(diagnostics.at(i));
  initial_tail_ = largest_tail_fraction(*grid_, u);
}

const std::vector<double>& Simulation::measure(double t, const State& u, long step, bool row) {
  Measurement& m = measurement_;
  for (std::size_t c = 0; c + 1 < columns_.size(); ++c) {
    const int every = columns_[c].watch_every;
    m.want(c, row || (every > 0 && step % every == 0));
  }
  if (!m.anything_wanted()) return m.values();
  model_.measure(t, u, m);
  if (auto c = m.first_unset())
    throw std::logic_error(fmt::format("the model did not measure its diagnostic '{}'", columns_[*c].name));
  return m.values();
}

bool Simulation::checked(std::size_t column, long step) const {
  const int every = columns_[column].watch_every;
  return measurement_.wanted({static_cast<int>(column)}) && (every == 0 || step % every == 0);
}

std::optional<std::string> Simulation::check(const State& u, double t, long step, double tail) {
  if (!u.all_finite()) {
    for (int f = 0; f < u.field_count(); ++f)
      if (!u.field(f).allFinite()) return fmt::format("field '{}' is no longer finite", u.layout().fields[f]);
    for (int s = 0; s < u.scalar_count(); ++s)
      if (!std::isfinite(u.scalar(s))) return fmt::format("scalar '{}' is no longer finite", u.layout().scalars[s]);
  }
  // Growth counts: an initial curve that is under-resolved at this N starts with a large tail.
  const double tail_limit = std::max(settings_.tail_limit, 2.0 * initial_tail_);
  if (tail > tail_limit)
    return fmt::format(
        "spectral tail grew to {:.3g} of a field's amplitude (limit {:.3g}, from run.tail_limit and "
        "twice the initial tail); the time step is probably above the stability limit",
        tail, tail_limit);
  const Measurement& m = measurement_;
  const std::vector<double>& values = m.values();
  // Growth counts, not the initial value: an under-resolved initial curve (fig01 at N = 128)
  // starts with a residual that is the sampling's, not the integration's.
  for (std::size_t c = 0; c < closures_.size(); ++c) {
    if (!checked(closures_[c], step)) continue;
    const double closure = values[closures_[c]];
    if (!(closure <= closure_baseline_[c] + settings_.closure_limit))
      return fmt::format("{} grew from {:.3g} to {:.3g}, more than run.closure_limit = {:g}",
                         columns_[closures_[c]].name, closure_baseline_[c], closure, settings_.closure_limit);
  }
  invariant_drift_.resize(invariants_.size(), 0.0);
  for (std::size_t c = 0; c < invariants_.size(); ++c) {
    if (!m.wanted({static_cast<int>(invariants_[c])})) continue;
    const Diagnostic& column = columns_[invariants_[c]];
    const double x0 = invariant_baseline_[c], x = values[invariants_[c]];
    if (column.jump_limit && checked(invariants_[c], step) && !(std::abs(x - x0) <= *column.jump_limit))
      return fmt::format("{} jumped from {:.6g} to {:.6g} by t = {:.6g} (more than {:g}): {}", column.name, x0, x, t,
                         *column.jump_limit, column.violation);
    // Relative to the largest initial magnitude in the column's scale group (an invariant
    // that starts at zero, such as a centre of vorticity at the origin, shares its group's).
    double reference = std::abs(x0);
    for (std::size_t o = 0; o < invariants_.size() && !column.scale.empty(); ++o)
      if (columns_[invariants_[o]].scale == column.scale)
        reference = std::max(reference, std::abs(invariant_baseline_[o]));
    // An invariant that starts at round-off of zero (a link of 0 computed as -6.9e-16) has no
    // magnitude to be relative to: its drift is absolute.
    const double drift = reference > absolute_drift_below ? std::abs(x - x0) / reference : std::abs(x - x0);
    invariant_drift_[c] = std::max(invariant_drift_[c], drift);
    if (settings_.invariant_limit && checked(invariants_[c], step) && !(drift <= *settings_.invariant_limit))
      return fmt::format("invariant {} drifted by {:.3g} from {:.10g}, more than run.invariant_limit = {:g}",
                         column.name, drift, x0, *settings_.invariant_limit);
  }
  return model_.breakdown(u);
}

namespace {
std::vector<double> with_step(std::vector<double> diagnostics, double dt) {
  diagnostics.push_back(dt);
  return diagnostics;
}
}  // namespace

RunResult Simulation::run(const Observer& observer) { return run(model_.initial_state(), 0.0, observer); }

RunResult Simulation::run(const State& initial, double t0, const Observer& observer) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  State u = initial;
  const std::vector<double> diag = measure(t0, u, 0, true);
  set_baselines(u, diag);
  invariant_drift_.assign(invariants_.size(), 0.0);
  if (auto why = check(u, t0, 0, 0.0)) {
    result.blew_up = true;
    result.message = fmt::format("the initial state is not valid: {}", *why);
    result.last_good = u;
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  if (observer.diagnostics) observer.diagnostics(t0, u, with_step(diag, 0.0));
  if (observer.snapshot) observer.snapshot(t0, u);
  Stepper stepper(model_, *grid_, scheme_by_name(settings_.scheme), settings_.dt, settings_.filter);
  return advance(std::move(u), t0, nullptr, stepper, observer, start);
}

void Simulation::check_restart(const Checkpoint& checkpoint) const {
  auto refuse = [](const std::string& what) {
    throw InputError(
        fmt::format("--restart: {}; a restart continues the same computation (only time.t_end may "
                    "change), start a new run instead",
                    what));
  };
  if (checkpoint.n != settings_.n)
    refuse(fmt::format("the checkpoint was written with grid.N = {}, this configuration has {}", checkpoint.n,
                       settings_.n));
  if (checkpoint.scheme != settings_.scheme)
    refuse(fmt::format("the checkpoint was written with time.scheme = \"{}\", this configuration has \"{}\"",
                       checkpoint.scheme, settings_.scheme));
  if (checkpoint.dt != settings_.dt)
    refuse(fmt::format("the checkpoint was written with time.dt = {:.17g}, this configuration has {:.17g}",
                       checkpoint.dt, settings_.dt));
  if (checkpoint.config_hash != config_hash_)
    refuse("the configuration differs from the one the checkpoint was written with");
  if (settings_.t_end < checkpoint.t)
    throw InputError(
        fmt::format("--restart: time.t_end = {:g} is before the time the run reached, t = {:.17g}; "
                    "time.t_end can only be extended",
                    settings_.t_end, checkpoint.t));
  const auto size = static_cast<Eigen::Index>(model_.layout()->fields.size()) * grid_->size() +
                    static_cast<Eigen::Index>(model_.layout()->scalars.size());
  if (checkpoint.state.size() != size)
    throw InputError(
        fmt::format("checkpoint holds {} values, but this model and grid need {}", checkpoint.state.size(), size));
  if (checkpoint.closure_baseline.size() != closures_.size() ||
      checkpoint.invariant_baseline.size() != invariants_.size() ||
      checkpoint.invariant_drift.size() != invariants_.size())
    throw InputError("--restart: the checkpoint's diagnostics do not match this model's");
}

RunResult Simulation::resume(const Checkpoint& checkpoint, const Observer& observer) {
  const auto start = std::chrono::steady_clock::now();
  check_restart(checkpoint);
  State u(model_.layout(), grid_->size());
  u.data = checkpoint.state;
  CheckpointReader model_state(checkpoint.model_state, checkpoint.origin, "model");
  model_.load_state(model_state);
  model_state.finish();
  closure_baseline_ = checkpoint.closure_baseline;
  invariant_baseline_ = checkpoint.invariant_baseline;
  invariant_drift_ = checkpoint.invariant_drift;  // drift since the run's first state, not this segment's
  initial_tail_ = checkpoint.initial_tail;
  Stepper stepper(model_, *grid_, scheme_by_name(settings_.scheme), settings_.dt, settings_.filter);
  CheckpointReader history(checkpoint.history, checkpoint.origin, "history");
  stepper.load_history(history);
  history.finish();
  return advance(std::move(u), 0.0, &checkpoint, stepper, observer, start);
}

namespace {
// The times t0 + k every, k = 1, 2, ..., as the uninterrupted run meets them (so a resumed run
// meets the very same times). The next k is found by division, never by stepping through the
// times in between: a step far longer than `every` costs nothing (no loop, so no hang).
struct Cadence {
  double t0, every, tol, k = 1.0;
  Cadence(double t0_, double every_, double t_first, double dt) : t0(t0_), every(every_), tol(1e-9 * dt) {
    passed(t_first);
  }
  double next() const { return t0 + k * every; }
  bool due(double t) const { return t >= next() - tol; }
  // k becomes the least k >= 1 with t0 + k every > t + tol (the division's rounding corrected).
  void passed(double t) {
    k = std::max(1.0, std::floor((t + tol - t0) / every) + 1.0);
    if (k > 1.0 && t0 + (k - 1.0) * every > t + tol) k -= 1.0;
    if (t0 + k * every <= t + tol) k += 1.0;
  }
};
}  // namespace

// Fixed step: steps first_step + 1 .. up to t_end, t_n = t0 + n dt (so a resumed run computes
// the very same times as the run it continues). Adaptive: steps of the controller's size, each
// clipped to land on the next row or snapshot time (or halved when two steps reach it, so no
// sliver is left), until t_end.
RunResult Simulation::advance(State u, double t0, const Checkpoint* resumed, Stepper& stepper, const Observer& observer,
                              std::chrono::steady_clock::time_point start) {
  RunResult result;
  const double dt = settings_.dt;
  const bool adaptive = settings_.adaptive;
  const long first_step = resumed ? resumed->step : 0;
  const long total = adaptive ? 0 : std::max(1L, static_cast<long>(std::ceil((settings_.t_end - t0) / dt - 1e-9)));
  std::optional<StepController> control;
  if (adaptive) {
    control.emplace(settings_.limits, stepper.scheme().ark->embedded_order, dt);
    if (resumed) {
      CheckpointReader state(resumed->controller, resumed->origin, "controller");
      control->load(state);
      state.finish();
    } else
      control->start([&](double t, const State& s) { return stepper.rate(t, s); }, t0, u, stepper.scheme().order);
  }
  long rejected = resumed ? resumed->rejected_steps : 0;
  const long rhs_before = resumed ? resumed->rhs_evaluations : 0;
  auto save = [&](long n, double t, const State& s) {
    if (!observer.checkpoint) return;
    Checkpoint c;
    c.step = n, c.t = t, c.n = settings_.n, c.dt = dt, c.scheme = settings_.scheme, c.config_hash = config_hash_;
    c.rejected_steps = rejected, c.rhs_evaluations = rhs_before + stepper.rhs_evaluations();
    c.initial_tail = initial_tail_;
    c.closure_baseline = closure_baseline_;
    c.invariant_baseline = invariant_baseline_;
    c.invariant_drift = invariant_drift_;
    c.state = s.data;
    CheckpointWriter history, controller, model_state;
    stepper.save_history(history);
    if (control) control->save(controller);
    model_.save_state(model_state);
    c.history = history.records();
    c.controller = controller.records();
    c.model_state = model_state.records();
    observer.checkpoint(c);
  };
  auto finish = [&](RunResult& r) {
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.rejected_steps = rejected;
    r.rhs_evaluations = rhs_before + stepper.rhs_evaluations();
    for (std::size_t c = 0; c < invariants_.size(); ++c)
      r.invariant_drift.emplace_back(columns_[invariants_[c]].name, invariant_drift_[c]);
    return r;
  };
  const double t_first = adaptive && resumed ? resumed->t : t0 + first_step * dt;
  Cadence snapshots(t0, settings_.output_every, t_first, dt), rows(t0, settings_.diagnostics_every, t_first, dt);
  if (first_step == 0) save(0, t0, u);
  std::vector<double> diag;
  double t_row = t_first, t_snapshot = t_first;  // times of the last row and snapshot emitted
  State good = u;
  double t_good = t_first, h_good = 0.0;  // the last good state, its time and the step that reached it
  // Emits what the last good state, at t, still lacks (a row and a snapshot) when a run fails;
  // no checkpoint, as the stepper's history has moved past it.
  auto emit_final = [&](long n, double t, const State& s) {
    if (t_row != t) {
      if (observer.diagnostics) observer.diagnostics(t, s, with_step(measure(t, s, n, true), h_good));
      t_row = t;
    }
    if (t_snapshot != t) {
      if (observer.snapshot) observer.snapshot(t, s);
      t_snapshot = t;
    }
  };
  auto of_total = [&](long n) { return adaptive ? fmt::format("step {}", n) : fmt::format("step {} of {}", n, total); };
  for (long n = first_step + 1; adaptive ? t_good < settings_.t_end : n <= total; ++n) {
    const double t_prev = adaptive ? t_good : t0 + (n - 1) * dt;
    double t = t0 + n * dt, h = dt;
    bool last = !adaptive && n == total;
    std::optional<std::string> numerical, failure;
    try {
      if (!adaptive) {
        stepper.step(u, t_prev);
      } else {
        const double target = std::min({rows.next(), snapshots.next(), settings_.t_end});
        for (;;) {
          const double wanted = control->proposed();
          h = wanted;
          const bool lands = t_prev + h >= target;
          if (lands)
            h = target - t_prev;
          else if (t_prev + 2.0 * h > target)
            h = 0.5 * (target - t_prev);
          State trial = u;
          stepper.step(trial, t_prev, h);
          if (control->judge(h, control->norm(stepper.last_error(), u, trial))) {
            u = std::move(trial);
            t = lands ? target : t_prev + h;
            // A step shortened to land on an output time says nothing against the longer one
            // (the proposal of this attempt, not of a rejected one before it).
            if (h < wanted) control->at_least(wanted);
            break;
          }
          ++rejected;
          if (control->proposed() < settings_.limits.dt_min) {
            numerical = fmt::format(
                "the step fell to {:.3g}, below time.dt_min = {:g}, at t = {:.6g} (time.rtol = "
                "{:g}, time.atol = {:g} cannot be met)",
                control->proposed(), settings_.limits.dt_min, t_prev, settings_.limits.rtol, settings_.limits.atol);
            t = t_prev;
            break;
          }
        }
        last = t >= settings_.t_end;
      }
    } catch (const InputError&) {
      throw;
    } catch (const Interrupted&) {
      // A stop request in the first step from the start (Stepper::extrapolated_start): the
      // start's checkpoint holds the state, which is where the run stopped.
      result.interrupted = true;
      result.message = fmt::format("interrupted at t = {:.6g} ({})", t_good, of_total(n - 1));
      result.t = t_good;
      result.steps = n - 1;
      result.last_good = std::move(good);
      return finish(result);
    } catch (const SolverError& e) {
      failure = fmt::format("a solver failed: {}", e.what());
    } catch (const NonFiniteError& e) {
      numerical = e.what();
    } catch (const std::exception& e) {
      failure = fmt::format("the model failed (an error in the model, not a numerical blow-up): {}", e.what());
    }
    const bool row_now = rows.due(t) || last;
    const bool snapshot_now = snapshots.due(t) || last;
    if (!failure && !numerical) {
      try {
        const std::vector<double>& values = measure(t, u, n, row_now);
        if (row_now) diag = values;
        numerical = check(u, t, n, stepper.last_tail_fraction());
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {
        // Non-finite values can make a diagnostic throw (a solver in the reconstruction, say):
        // that is the blow-up, if the state is no longer finite.
        if (u.all_finite())
          failure = fmt::format("the model's diagnostics failed: {}", e.what());
        else
          numerical = "the state is no longer finite";
      }
    }
    if (failure || numerical) {
      (failure ? result.failed : result.blew_up) = true;
      result.message =
          fmt::format("{} at t = {:.6g} ({}): {}; keeping the last good state, t = {:.6g}",
                      failure ? "failed" : "blew up", t, of_total(n), failure ? *failure : *numerical, t_good);
      emit_final(n - 1, t_good, good);
      result.t = t_good;
      result.steps = n - 1;
      result.last_good = std::move(good);
      return finish(result);
    }
    if (std::optional<StopEvent> event = model_.event(t, u)) {
      result.message = event->message;
      result.event = std::move(event);
      h_good = h;
      emit_final(n, t, u);
      save(n, t, u);  // the folder holds the end: a restart would start (and stop) there
      result.t = t;
      result.steps = n;
      result.last_good = std::move(u);
      return finish(result);
    }
    if (row_now) {
      if (observer.diagnostics) observer.diagnostics(t, u, with_step(diag, h));
      t_row = t;
      rows.passed(t);
    }
    if (snapshot_now) {
      if (observer.snapshot) observer.snapshot(t, u);
      save(n, t, u);
      t_snapshot = t;
      snapshots.passed(t);
    }
    good = u;
    t_good = t;
    h_good = h;
    result.steps = n;
    if (observer.progress) observer.progress(t, n, total, h);
    if (observer.stop_requested && observer.stop_requested()) {
      result.interrupted = true;
      result.message = fmt::format("interrupted at t = {:.6g} ({})", t, of_total(n));
      // A checkpoint only: a row or snapshot off the cadence would make the restarted run's
      // files differ from those of a run never stopped.
      if (t_snapshot != t) save(n, t, u);
      result.t = t;
      result.last_good = std::move(good);
      return finish(result);
    }
  }
  result.t = t_good;
  if (!adaptive) result.steps = total;
  result.last_good = std::move(good);
  return finish(result);
}

}  // namespace strand
