#include "strand/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>

#include "strand/output.hpp"
#include "strand/stepper.hpp"

namespace strand {

RunSettings RunSettings::from(const Config& config) {
  RunSettings s;
  s.n = static_cast<int>(config.integer("grid.N"));
  s.dt = config.real("time.dt");
  s.t_end = config.real("time.t_end");
  s.output_every = config.real("output.every");
  s.scheme = config.string("time.scheme");
  s.tail_limit = config.real("run.tail_limit");
  s.closure_limit = config.real("run.closure_limit");
  const std::string kind = config.string("filter.kind");
  s.filter.kind = kind == "krasny"        ? FilterKind::krasny
                  : kind == "exponential" ? FilterKind::exponential
                                          : FilterKind::none;
  s.filter.threshold = config.real("filter.threshold");
  s.filter.strength = config.real("filter.strength");
  s.filter.order = static_cast<int>(config.integer("filter.order"));
  return s;
}

ConfigSpec validated_spec(const Model& model, Config& config) {
  ConfigSpec spec;
  declare_kernel_keys(spec);
  model.declare(spec);
  config.validate(spec);
  return spec;
}

Simulation::Simulation(Model& model, const Config& config) : model_(model), settings_(RunSettings::from(config)) {
  if (settings_.n % 2 != 0) config.fail("grid.N", "must be even");
  const ImexScheme& scheme = scheme_by_name(settings_.scheme);
  if (auto why = model.refuse_scheme(scheme)) config.fail("time.scheme", *why);
  const double period = config.has("curve.period") ? config.real("curve.period") : 1.0;
  grid_ = std::make_unique<SpectralGrid>(settings_.n, period);
  model_.configure(config, *grid_);
}

Simulation::~Simulation() = default;

std::vector<std::string> Simulation::diagnostic_names() const { return model_.diagnostic_names(); }

std::optional<std::string> Simulation::check(const State& u, const std::vector<double>& diagnostics,
                                             double tail) const {
  if (!u.all_finite()) {
    for (int f = 0; f < u.field_count(); ++f)
      if (!u.field(f).allFinite()) return fmt::format("field '{}' is no longer finite", u.layout().fields[f]);
    return std::string("a scalar is no longer finite");
  }
  // Growth counts: an initial curve that is under-resolved at this N starts with a large tail.
  const double tail_limit = std::max(settings_.tail_limit, 2.0 * initial_tail_);
  if (tail > tail_limit)
    return fmt::format(
        "spectral tail grew to {:.3g} of a field's amplitude (limit {:.3g}, from run.tail_limit and "
        "twice the initial tail); the time step is probably above the stability limit",
        tail, tail_limit);
  const auto names = model_.diagnostic_names();
  const auto it = std::find(names.begin(), names.end(), "closure");
  if (it != names.end() && !diagnostics.empty()) {
    const double closure = diagnostics[static_cast<std::size_t>(it - names.begin())];
    // Growth counts, not the initial value: an under-resolved initial curve (fig01 at N = 128)
    // starts with a residual that is the sampling's, not the integration's.
    if (!(closure <= initial_closure_ + settings_.closure_limit))
      return fmt::format("closure residual grew from {:.3g} to {:.3g}, more than run.closure_limit = {:g}",
                         initial_closure_, closure, settings_.closure_limit);
  }
  return model_.breakdown(u);
}

RunResult Simulation::run(const Observer& observer) { return run(model_.initial_state(), 0.0, observer); }

RunResult Simulation::run(const State& initial, double t0, const Observer& observer) {
  const auto start = std::chrono::steady_clock::now();
  RunResult result;
  State u = initial;

  std::vector<double> diag = model_.diagnostics(t0, u);
  initial_closure_ = 0.0;
  const auto names = model_.diagnostic_names();
  if (const auto it = std::find(names.begin(), names.end(), "closure"); it != names.end())
    initial_closure_ = diag[static_cast<std::size_t>(it - names.begin())];
  {
    const SpectralGrid& g = *grid_;
    initial_tail_ = 0.0;
    for (int f = 0; f < u.field_count(); ++f)
      initial_tail_ = std::max(initial_tail_, tail_fraction(g.forward(u.field(f))));
  }
  if (auto why = check(u, diag, 0.0)) {
    result.blew_up = true;
    result.message = fmt::format("the initial state is not valid: {}", *why);
    result.last_good = u;
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  if (observer.diagnostics) observer.diagnostics(t0, u, diag);
  if (observer.snapshot) observer.snapshot(t0, u);
  Stepper stepper(model_, *grid_, scheme_by_name(settings_.scheme), settings_.dt, settings_.filter);
  return advance(std::move(u), t0, 0, stepper, observer, start);
}

RunResult Simulation::resume(const Checkpoint& checkpoint, const Observer& observer) {
  const auto start = std::chrono::steady_clock::now();
  State u(model_.layout(), grid_->size());
  if (checkpoint.state.size() != u.data.size())
    throw InputError(fmt::format("checkpoint holds {} values, but this model and grid need {}", checkpoint.state.size(),
                                 u.data.size()));
  u.data = checkpoint.state;
  initial_closure_ = checkpoint.initial_closure;
  initial_tail_ = checkpoint.initial_tail;
  Stepper stepper(model_, *grid_, scheme_by_name(settings_.scheme), settings_.dt, settings_.filter);
  stepper.load_history(checkpoint.history);
  return advance(std::move(u), 0.0, checkpoint.step, stepper, observer, start);
}

// Steps first_step + 1 .. up to t_end, t_n = t0 + n dt (so a resumed run computes the very
// same times as the run it continues).
RunResult Simulation::advance(State u, double t0, long first_step, Stepper& stepper, const Observer& observer,
                              std::chrono::steady_clock::time_point start) {
  RunResult result;
  const double dt = settings_.dt;
  const long total = std::max(1L, static_cast<long>(std::ceil((settings_.t_end - t0) / dt - 1e-9)));
  auto emit = [&](double t, const State& s, const std::vector<double>& d) {
    if (observer.diagnostics) observer.diagnostics(t, s, d);
    if (observer.snapshot) observer.snapshot(t, s);
  };
  auto save = [&](long n, double t, const State& s) {
    if (observer.checkpoint)
      observer.checkpoint(Checkpoint{n, t, initial_closure_, initial_tail_, s.data, stepper.save_history()});
  };
  auto finish = [&](RunResult& r) {
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  // The output times are t0 + every, + every, ... accumulated as the uninterrupted run does.
  double next_output = t0 + settings_.output_every;
  const double t_first = t0 + first_step * dt;
  while (next_output <= t_first + 1e-9 * dt) next_output += settings_.output_every;
  if (first_step == 0) save(0, t0, u);
  std::vector<double> diag;
  double t_emitted = t_first;
  State good = u;
  double t_good = t_first;
  for (long n = first_step + 1; n <= total; ++n) {
    const double t_prev = t0 + (n - 1) * dt;
    const double t = t0 + n * dt;
    bool failed = false;
    std::string why;
    try {
      stepper.step(u, t_prev);
    } catch (const std::exception& e) {
      failed = true;
      why = e.what();
    }
    const bool output_now = t >= next_output - 1e-9 * dt || n == total;
    if (!failed) {
      if (output_now) diag = model_.diagnostics(t, u);
      if (auto w = check(u, output_now ? diag : std::vector<double>{}, stepper.last_tail_fraction())) {
        failed = true;
        why = *w;
      }
    }
    if (failed) {
      result.blew_up = true;
      result.message = fmt::format("blew up at t = {:.6g} (step {} of {}): {}; keeping the last good state, t = {:.6g}",
                                   t, n, total, why, t_good);
      if (t_emitted != t_good) emit(t_good, good, model_.diagnostics(t_good, good));
      result.t = t_good;
      result.steps = n - 1;
      result.last_good = std::move(good);
      return finish(result);
    }
    if (output_now) {
      emit(t, u, diag);
      save(n, t, u);
      t_emitted = t;
      while (next_output <= t + 1e-9 * dt) next_output += settings_.output_every;
    }
    good = u;
    t_good = t;
    if (observer.progress) observer.progress(t, n, total);
    if (observer.stop_requested && observer.stop_requested()) {
      result.interrupted = true;
      result.message = fmt::format("interrupted at t = {:.6g} (step {} of {})", t, n, total);
      if (t_emitted != t) {
        emit(t, u, model_.diagnostics(t, u));
        save(n, t, u);
      }
      result.t = t;
      result.steps = n;
      result.last_good = std::move(good);
      return finish(result);
    }
  }
  result.t = t_good;
  result.steps = total;
  result.last_good = std::move(good);
  return finish(result);
}

namespace {
constexpr char checkpoint_magic[8] = {'S', 'T', 'R', 'A', 'N', 'D', 'C', '1'};
template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}
void put_bytes(std::string& out, const std::string& bytes) {
  put(out, static_cast<std::uint64_t>(bytes.size()));
  out += bytes;
}
}  // namespace

void write_checkpoint(const std::filesystem::path& path, const std::string& model, const Checkpoint& c) {
  std::string out(checkpoint_magic, sizeof checkpoint_magic);
  put_bytes(out, model);
  put(out, static_cast<std::int64_t>(c.step));
  put(out, c.t);
  put(out, c.initial_closure);
  put(out, c.initial_tail);
  put_bytes(out, std::string(reinterpret_cast<const char*>(c.state.data()), sizeof(double) * c.state.size()));
  put_bytes(out, c.history);
  write_atomically(path, out);
}

Checkpoint read_checkpoint(const std::filesystem::path& path, std::string& model) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: no checkpoint to restart from", path.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  auto need = [&](std::size_t n) {
    if (pos + n > bytes.size()) throw InputError(fmt::format("{}: truncated checkpoint", path.string()));
  };
  auto get = [&](auto& v) {
    need(sizeof v);
    std::memcpy(&v, bytes.data() + pos, sizeof v);
    pos += sizeof v;
  };
  auto get_bytes = [&] {
    std::uint64_t n = 0;
    get(n);
    need(n);
    std::string s = bytes.substr(pos, n);
    pos += n;
    return s;
  };
  need(sizeof checkpoint_magic);
  if (bytes.compare(0, sizeof checkpoint_magic, checkpoint_magic, sizeof checkpoint_magic) != 0)
    throw InputError(fmt::format("{}: not a strand checkpoint (or one of another version)", path.string()));
  pos = sizeof checkpoint_magic;
  Checkpoint c;
  model = get_bytes();
  std::int64_t step = 0;
  get(step);
  c.step = step;
  get(c.t);
  get(c.initial_closure);
  get(c.initial_tail);
  const std::string state = get_bytes();
  c.state.resize(static_cast<Eigen::Index>(state.size() / sizeof(double)));
  std::memcpy(static_cast<void*>(c.state.data()), state.data(), state.size());
  c.history = get_bytes();
  return c;
}

}  // namespace strand
