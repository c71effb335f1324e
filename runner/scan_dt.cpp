// runner scan-dt: bisection for the largest fixed dt that is stable up to time.t_end.
//
//   runner scan-dt --model curvature2d --config share/configs/table_x2_k.toml --set grid.N=256
//   runner scan-dt --model curvature2d --config share/configs/fig01.toml --t0 0.02 --set time.t_end=0.03
//
// A trial dt is *stable* (share/docs/stability.md) when the run at that fixed dt
//   1. reaches time.t_end with no blow-up detected by the driver (every value finite, no
//      field's spectral tail above max(run.tail_limit, 2 x its value at the start), the closure
//      residual grown by no more than run.closure_limit), and
//   2. agrees at t_end with a well-resolved reference run (the same configuration at a much
//      smaller dt) in every diagnostic the model declares an accuracy quantity (Role::accuracy):
//      |q - q_ref| <= tol S, S the largest |reference value| among the columns of q's scale
//      group (its own when it has none). For the curvature flows: L relative to L_ref, and
//      kappa_max relative to max(|kappa_max_ref|, |kappa_min_ref|).
// Search over dt = (t_end - t0) / n for whole step counts n (every trial ends exactly at
// t_end): start at the config's time.dt; double while stable (or halve while not) to bracket
// the limit, then bisect n geometrically until unstable/stable dt < 1 + resolution. The reference
// run is made once, at (the first stable dt found) / reference_factor unless given, with the
// scan's overrides plus any --reference-set (e.g. the kappa-L formulation as the reference of
// the Cartesian one: cheaper, and independent of the formulation under test).
// With --t0, the state at t0 is first computed at the config's dt and every trial (and the
// reference) continues from it to time.t_end: the stable dt "at time t0" (paper Figs. 2, 5).
#include "scan_dt.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>

#include "strand/config.hpp"
#include "strand/error.hpp"
#include "strand/plugin.hpp"
#include "strand/simulation.hpp"

namespace strand::runner {

namespace {

struct Outcome {
  double dt = 0.0;
  bool bounded = false, accurate = false;
  double t_reached = 0.0;
  long steps = 0;
  std::vector<double> row;  // the diagnostics row at t_end (empty if none)
  double error = NAN;
  double value(const std::vector<Diagnostic>& columns, std::string_view name) const {
    for (std::size_t i = 0; i < columns.size() && i < row.size(); ++i)
      if (columns[i].name == name) return row[i];
    return NAN;
  }
  std::string message;
  bool stable() const { return bounded && accurate; }
};

std::string json_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (static_cast<unsigned char>(c) >= 0x20)
      out += c;
  }
  return out;
}

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : "null"; }

class Scanner {
 public:
  Scanner(const ScanOptions& opt) : opt_(opt), model_(loader_.create(opt.model)) {
    const PluginInfo info = loader_.info(opt.model);
    base_ = opt.config.empty() ? Config::from_string(info.default_toml, opt.model + " default.toml")
                               : Config::from_file(opt.config);
    for (const auto& s : opt.sets) base_.set(s);
    validated_spec(*model_, base_);
    t_end_ = base_.real("time.t_end");
    dt0_ = base_.real("time.dt");
    if (opt.t0) {
      if (!(*opt.t0 >= 0.0 && *opt.t0 < t_end_))
        throw InputError(fmt::format("--t0 {} must lie in [0, time.t_end = {})", *opt.t0, t_end_));
      t0_ = *opt.t0;
    }
  }

  void prepare_start() {
    if (t0_ <= 0.0) return;
    Config c = base_;
    c.set(fmt::format("time.t_end={:.17g}", t0_));
    c.set(fmt::format("output.every={:.17g}", t0_));
    validated_spec(*model_, c);
    Simulation sim(*model_, c);
    const RunResult r = sim.run();
    if (r.blew_up)
      throw InputError(fmt::format("the run to --t0 {} at time.dt = {} blew up: {}", t0_, dt0_, r.message));
    start_ = r.last_good;
    t_start_ = r.t;
    say(fmt::format("start state at t = {:.6g} (reached at dt = {:g} in {} steps)", t_start_, dt0_, r.steps));
  }

  Outcome trial(double dt, const std::vector<std::string>& extra = {}) {
    Config c = base_;
    for (const auto& e : extra) c.set(e);
    c.set(fmt::format("time.dt={:.17g}", dt));
    validated_spec(*model_, c);
    Simulation sim(*model_, c);
    columns_ = sim.diagnostic_columns();
    std::vector<double> last;
    double t_last = 0.0;
    Observer obs;
    obs.diagnostics = [&](double t, const State&, const std::vector<double>& d) { last = d, t_last = t; };
    const RunResult r = t0_ > 0.0 ? sim.run(start_, t_start_, obs) : sim.run(obs);
    Outcome o;
    o.dt = dt;
    o.t_reached = r.t;
    o.steps = r.steps;
    o.bounded = !r.blew_up;
    o.message = r.message;
    if (!last.empty() && std::abs(t_last - r.t) <= 1e-9 * std::max(1.0, r.t)) o.row = last;
    return o;
  }

  void judge(Outcome& o) {
    if (!o.bounded) return;
    if (!reference_) {
      const double dt_ref = opt_.reference_dt.value_or(o.dt / opt_.reference_factor);
      say(fmt::format("reference run at dt = {:.6g}{} ...", dt_ref,
                      opt_.reference_sets.empty() ? "" : fmt::format(" with {}", fmt::join(opt_.reference_sets, " "))));
      Outcome ref = trial(dt_ref, opt_.reference_sets);
      if (!ref.bounded)
        throw std::runtime_error(fmt::format("the reference run at dt = {:g} blew up: {}", dt_ref, ref.message));
      ref.accurate = true, ref.error = 0.0;
      if (ref.row.empty()) throw std::runtime_error("the reference run wrote no diagnostics row at t_end");
      std::string values;
      for (std::size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i].role == Role::accuracy)
          values += fmt::format("{}{} = {:.12g}", values.empty() ? "" : ", ", columns_[i].name, ref.row[i]);
      if (values.empty())
        throw InputError(fmt::format("scan-dt: model {} declares no accuracy diagnostic to compare", opt_.model));
      say(fmt::format("  reference: {} at t = {:.6g} ({} steps)", values, ref.t_reached, ref.steps));
      reference_ = ref;
    }
    const Outcome& ref = *reference_;
    o.error = accuracy_error(columns_, o.row, ref.row);
    o.accurate = o.error <= opt_.tolerance;
    if (!o.accurate)
      o.message = fmt::format("bounded, but differs from the reference by {:.3g} (relative; tolerance {:g})", o.error,
                              opt_.tolerance);
  }

  bool stable(double dt) {
    Outcome o = trial(dt);
    judge(o);
    if (o.stable())
      say(fmt::format("dt = {:<12.6g} stable    (relative difference from reference {:.2e})", dt, o.error));
    else
      say(fmt::format("dt = {:<12.6g} not stable: {}", dt, o.message));
    trials_.push_back(o);
    return o.stable();
  }

  int run() {
    say(fmt::format("scan-dt: model {}, config {}, t from {:g} to {:g}; tolerance {:g}, resolution {:g}", opt_.model,
                    opt_.config.empty() ? "(default)" : opt_.config, t0_, t_end_, opt_.tolerance, opt_.resolution));
    prepare_start();
    // Candidates dt = span / n for whole step counts n, so that every trial ends exactly at
    // t_end, where it is compared with the reference.
    const double span = t_end_ - t_start_;
    auto dt_of = [&](long n) { return span / static_cast<double>(n); };
    long n_stable = 0, n_unstable = 0;  // step counts: stable at n_stable, not at n_unstable
    const long n0 = std::max(1L, static_cast<long>(std::ceil(span / dt0_ - 1e-9)));
    if (stable(dt_of(n0))) {
      n_stable = n0;
      while (n_unstable == 0 && n_stable > 1) {
        const long n = (n_stable + 1) / 2;
        if (stable(dt_of(n)))
          n_stable = n;
        else
          n_unstable = n;
      }
    } else {
      n_unstable = n0;
      while (n_stable == 0) {
        if (n_unstable > n0 * 1024) {
          std::cerr << fmt::format("error: no stable dt found down to {:g}\n", dt_of(n_unstable));
          write_json(NAN, dt_of(n_unstable));
          return 3;
        }
        const long n = n_unstable * 2;
        if (stable(dt_of(n)))
          n_stable = n;
        else
          n_unstable = n;
      }
    }
    while (n_unstable > 0 && n_stable - n_unstable > 1 &&
           static_cast<double>(n_stable) / static_cast<double>(n_unstable) > 1.0 + opt_.resolution) {
      const long mid =
          std::clamp(std::lround(std::sqrt(static_cast<double>(n_stable) * static_cast<double>(n_unstable))),
                     n_unstable + 1, n_stable - 1);
      if (stable(dt_of(mid)))
        n_stable = mid;
      else
        n_unstable = mid;
    }
    const double lo = dt_of(n_stable), hi = n_unstable > 0 ? dt_of(n_unstable) : 0.0;
    if (hi == 0.0)
      say(fmt::format("dt_max >= {:.6g} (a single step to t_end is stable)", lo));
    else
      say(fmt::format("dt_max = {:.6g} ({} steps; unstable at {:.6g}, {} steps)", lo, n_stable, hi, n_unstable));
    write_json(lo, hi);
    std::cout << fmt::format("dt_max = {:.6g}\n", lo);
    return 0;
  }

 private:
  void say(const std::string& line) const {
    if (!opt_.quiet) std::cout << line << std::endl;
  }
  void write_json(double dt_max, double dt_unstable) const {
    if (opt_.json.empty()) return;
    std::string trials;
    for (const auto& o : trials_)
      trials += fmt::format(
          "{}    {{\"dt\": {}, \"stable\": {}, \"bounded\": {}, \"t_reached\": {}, \"steps\": {}, \"L\": {}, "
          "\"kappa_max\": {}, \"difference\": {}, \"message\": \"{}\"}}",
          trials.empty() ? "" : ",\n", num(o.dt), o.stable(), o.bounded, num(o.t_reached), o.steps,
          num(o.value(columns_, "L")), num(o.value(columns_, "kappa_max")), num(o.error), json_escape(o.message));
    const std::string ref =
        reference_
            ? fmt::format("{{\"dt\": {}, \"sets\": [{}], \"L\": {}, \"kappa_max\": {}, \"kappa_min\": {}}}",
                          num(reference_->dt), quoted(opt_.reference_sets), num(reference_->value(columns_, "L")),
                          num(reference_->value(columns_, "kappa_max")), num(reference_->value(columns_, "kappa_min")))
            : "null";
    std::ofstream f(opt_.json);
    if (!f) throw InputError(fmt::format("cannot write --json {}", opt_.json));
    f << fmt::format(
        "{{\n  \"model\": \"{}\",\n  \"config\": \"{}\",\n  \"sets\": [{}],\n  \"N\": {},\n  \"scheme\": \"{}\",\n"
        "  \"formulation\": \"{}\",\n  \"t0\": {},\n  \"t_end\": {},\n  \"tolerance\": {},\n  \"resolution\": {},\n"
        "  \"dt_max\": {},\n  \"dt_unstable\": {},\n  \"reference\": {},\n  \"trials\": [\n{}\n  ]\n}}\n",
        json_escape(opt_.model), json_escape(opt_.config), quoted(opt_.sets), base_.integer("grid.N"),
        json_escape(base_.string("time.scheme")),
        base_.has("model.formulation") ? json_escape(base_.string("model.formulation")) : "", num(t_start_),
        num(t_end_), num(opt_.tolerance), num(opt_.resolution), num(dt_max),
        dt_unstable > 0 ? num(dt_unstable) : "null", ref, trials);
  }
  static std::string quoted(const std::vector<std::string>& sets) {
    std::string out;
    for (const auto& s : sets) out += (out.empty() ? "\"" : ", \"") + json_escape(s) + "\"";
    return out;
  }

  const ScanOptions& opt_;
  PluginLoader loader_;
  LoadedModel model_;
  Config base_;
  double t_end_ = 0.0, dt0_ = 0.0, t0_ = 0.0, t_start_ = 0.0;
  State start_;
  std::vector<Diagnostic> columns_;
  std::optional<Outcome> reference_;
  std::vector<Outcome> trials_;
};

}  // namespace

int scan_dt(const ScanOptions& options) {
  if (options.model.empty()) throw InputError("scan-dt: --model is required");
  Scanner s(options);
  return s.run();
}

}  // namespace strand::runner
