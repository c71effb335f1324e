// runner scan-dt: bisection for the largest fixed dt that is stable up to time.t_end.
//
//   runner scan-dt --model curvature2d --config share/configs/table_x2_k.toml --set grid.N=256
//   runner scan-dt --model curvature2d --config share/configs/fig01.toml --t0 0.02 --set time.t_end=0.03
//
// A trial dt is *stable* (share/docs/stability.md) when the run at that fixed dt
//   1. reaches time.t_end with no blow-up detected by the driver (every value finite, no
//      field's spectral tail above max(run.tail_limit, 2 x its value at the start), the closure
//      residual grown by no more than run.closure_limit), and
//   2. agrees with a well-resolved reference run (the same configuration at a much smaller dt)
//      at every one of its diagnostics rows (output.diagnostics_every, and t_end), not only at
//      t_end: a run can end near the right state (a fixed point such as the circle of
//      kappa - <kappa> flow) after a wrong transient. At each row, in every diagnostic the model
//      declares an accuracy quantity (Role::accuracy): |q - q_ref| <= tol S, S the largest
//      |reference value| among the columns of q's scale group (its own when it has none); and
//      in the curve's shape: max_i |X_i - X_ref,i| <= tol R for every curve, at equal alpha
//      (the same node i), R the largest distance of a reference node from the reference
//      curve's centroid. The reference is recorded at each of its steps and interpolated to the
//      trial's row times (cubic Lagrange through the four nearest records; its error is of
//      order dt_ref^4). --end-only restores the earlier test: the accuracy columns at t_end.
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

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/run_request.hpp"
#include "strand/run/simulation.hpp"

namespace strand::runner {

namespace {

// Ten significant digits, as scan-dt has always written them: a tool that reads a dt back
// (share/repro) gets the numbers it always got. Not finite: null.
nlohmann::ordered_json num(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::stod(fmt::format("{:.10g}", v));
}

// One diagnostics row of a run and the curves' nodes at that time.
struct Record {
  double t = 0.0;
  std::vector<double> row;
  std::vector<Eigen::Matrix3Xd> curves;
};

struct Outcome {
  double dt = 0.0;
  bool bounded = false, accurate = false;
  double t_reached = 0.0;
  long steps = 0;
  std::vector<double> row;      // the diagnostics row at t_end (empty if none)
  std::vector<Record> records;  // every row after the start (the reference: every step)
  double error = NAN;           // the largest relative difference from the reference over the rows
  double error_t = NAN;         // where it occurs
  std::string error_in;         // and in what (a diagnostic's name, or "shape of <curve>")
  // The accuracy columns' values at the end time, by name (with `groups`, also the columns
  // that share a scale group with one: kappa_min beside kappa_max), in column order.
  nlohmann::ordered_json accuracy_values(const std::vector<Diagnostic>& columns, bool groups) const {
    nlohmann::ordered_json out = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const bool in_group =
          groups && !columns[i].scale.empty() && std::any_of(columns.begin(), columns.end(), [&](const Diagnostic& d) {
            return d.role == Role::accuracy && d.scale == columns[i].scale;
          });
      if (columns[i].role == Role::accuracy || in_group) out[columns[i].name] = num(i < row.size() ? row[i] : NAN);
    }
    return out;
  }
  std::string message;
  bool stable() const { return bounded && accurate; }
};

// Weights of the Lagrange polynomial through the times ts[first .. first + count) at t.
std::vector<double> lagrange(const std::vector<double>& ts, std::size_t first, std::size_t count, double t) {
  std::vector<double> w(count, 1.0);
  for (std::size_t j = 0; j < count; ++j)
    for (std::size_t k = 0; k < count; ++k)
      if (k != j) w[j] *= (t - ts[first + k]) / (ts[first + j] - ts[first + k]);
  return w;
}

// The first of the (up to) four records around t, for cubic interpolation.
std::size_t stencil(const std::vector<double>& ts, double t, std::size_t count) {
  const auto above = static_cast<std::size_t>(std::upper_bound(ts.begin(), ts.end(), t) - ts.begin());
  const std::size_t first = above >= 2 ? above - 2 : 0;
  return std::min(first, ts.size() - count);
}

// The largest distance of a node from the centroid: the size the shape error is relative to.
double radius(const Eigen::Matrix3Xd& x) {
  const Eigen::Vector3d c = x.rowwise().mean();
  return (x.colwise() - c).colwise().norm().maxCoeff();
}

class Scanner {
 public:
  Scanner(const ScanOptions& opt) : opt_(opt), model_(loader_.create(opt.model)), info_(loader_.info(opt.model)) {
    base_ = RunRequest(info_).file(opt.config).set(opt.sets).resolve(*model_).config;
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
    const Config c = RunRequest(info_)
                         .config(base_)
                         .set(fmt::format("time.t_end={:.17g}", t0_))
                         .set(fmt::format("output.every={:.17g}", t0_))
                         .resolve(*model_)
                         .config;
    Simulation sim(*model_, c);
    const RunResult r = sim.run();
    if (r.blew_up)
      throw InputError(fmt::format("the run to --t0 {} at time.dt = {} blew up: {}", t0_, dt0_, r.message));
    start_ = r.last_good;
    t_start_ = r.t;
    say(fmt::format("start state at t = {:.6g} (reached at dt = {:g} in {} steps)", t_start_, dt0_, r.steps));
  }

  // A run at dt; with `reference`, a row (and, within a memory budget, the curves) at every step.
  Outcome trial(double dt, const std::vector<std::string>& extra = {}, bool reference = false) {
    RunRequest request(info_);
    request.config(base_).set(extra).set(fmt::format("time.dt={:.17g}", dt));
    if (reference) request.set(fmt::format("output.diagnostics_every={:.17g}", dt));
    const Config c = request.resolve(*model_).config;
    Simulation sim(*model_, c);
    columns_ = sim.diagnostic_columns();
    Outcome o;
    // The reference keeps the curves of every stride-th row; the stride doubles whenever they
    // would pass the budget, so a long fine reference needs no more than ~32 MB of nodes.
    constexpr std::size_t budget = std::size_t{1} << 22;  // doubles
    std::size_t stride = 1, kept = 0, count = 0;
    Observer obs;
    obs.diagnostics = [&](double t, const State& u, const std::vector<double>& d) {
      Record r{t, d, {}};
      if (!reference || count % stride == 0) {
        for (const auto& g : model_->geometry(u)) r.curves.push_back(g.points), kept += 3 * g.points.cols();
      }
      ++count;
      o.records.push_back(std::move(r));
      while (reference && kept > budget) {
        stride *= 2, kept = 0;
        for (std::size_t i = 0; i < o.records.size(); ++i) {
          if (i % stride != 0) o.records[i].curves.clear();
          for (const auto& x : o.records[i].curves) kept += 3 * x.cols();
        }
      }
    };
    const RunResult r = t0_ > 0.0 ? sim.run(start_, t_start_, obs) : sim.run(obs);
    o.dt = dt;
    o.t_reached = r.t;
    o.steps = r.steps;
    o.bounded = !r.blew_up;
    o.message = r.message;
    if (!o.records.empty() && std::abs(o.records.back().t - r.t) <= 1e-9 * std::max(1.0, r.t)) {
      o.row = o.records.back().row;
      // The last row is compared at t_end: keep its curves whatever the stride.
      if (o.records.back().curves.empty())
        for (const auto& g : model_->geometry(r.last_good)) o.records.back().curves.push_back(g.points);
    }
    return o;
  }

  // The reference's diagnostics row and curves at time t, interpolated between its records.
  Record reference_at(double t) const {
    const auto& recs = reference_->records;
    Record out{t, std::vector<double>(recs.front().row.size(), 0.0), {}};
    const std::size_t m = std::min<std::size_t>(4, ref_row_t_.size());
    const std::size_t first = stencil(ref_row_t_, t, m);
    const auto w = lagrange(ref_row_t_, first, m, t);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t i = 0; i < out.row.size(); ++i) out.row[i] += w[j] * recs[first + j].row[i];
    const std::size_t ms = std::min<std::size_t>(4, ref_shape_t_.size());
    const std::size_t fs = stencil(ref_shape_t_, t, ms);
    const auto ws = lagrange(ref_shape_t_, fs, ms, t);
    for (std::size_t j = 0; j < ms; ++j) {
      const auto& curves = recs[ref_shape_i_[fs + j]].curves;
      if (out.curves.empty())
        for (const auto& x : curves) out.curves.push_back(Eigen::Matrix3Xd::Zero(3, x.cols()));
      for (std::size_t k = 0; k < curves.size(); ++k) out.curves[k] += ws[j] * curves[k];
    }
    return out;
  }

  // The largest relative difference of a trial row from the reference at the same time: each
  // accuracy column against its scale, each curve's nodes against the reference's radius.
  void compare(const Record& r, Outcome& o, bool with_shape) const {
    const Record ref = reference_at(r.t);
    auto worse = [&](double e, const std::string& what) {
      if (!(e <= o.error)) o.error = e, o.error_t = r.t, o.error_in = what;  // NaN counts as worse
    };
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (columns_[i].role != Role::accuracy) continue;
      std::vector<Diagnostic> one = columns_;
      for (std::size_t j = 0; j < one.size(); ++j)
        if (j != i) one[j].role = Role::info;
      worse(accuracy_error(one, r.row, ref.row), columns_[i].name);
    }
    if (!with_shape) return;
    if (r.curves.size() != ref.curves.size())
      throw std::runtime_error(
          fmt::format("scan-dt: a trial has {} curves, the reference {}", r.curves.size(), ref.curves.size()));
    for (std::size_t k = 0; k < r.curves.size(); ++k) {
      if (r.curves[k].cols() != ref.curves[k].cols())
        throw std::runtime_error("scan-dt: a trial's curve has another number of nodes than the reference's");
      const double e = (r.curves[k] - ref.curves[k]).colwise().norm().maxCoeff() / radius(ref.curves[k]);
      worse(e, r.curves.size() == 1 ? "shape" : fmt::format("shape of curve {}", k + 1));
    }
  }

  void judge(Outcome& o) {
    if (!o.bounded) return;
    if (!reference_) {
      const double dt_ref = opt_.reference_dt.value_or(o.dt / opt_.reference_factor);
      say(fmt::format("reference run at dt = {:.6g}{} ...", dt_ref,
                      opt_.reference_sets.empty() ? "" : fmt::format(" with {}", fmt::join(opt_.reference_sets, " "))));
      Outcome ref = trial(dt_ref, opt_.reference_sets, true);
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
      reference_ = std::move(ref);
      for (std::size_t i = 0; i < reference_->records.size(); ++i) {
        ref_row_t_.push_back(reference_->records[i].t);
        if (!reference_->records[i].curves.empty())
          ref_shape_t_.push_back(reference_->records[i].t), ref_shape_i_.push_back(i);
      }
    }
    o.error = -1.0;
    if (o.row.empty()) {
      o.error = NAN;  // no row at t_end: nothing to compare, not accurate
    } else if (opt_.end_only) {
      compare(o.records.back(), o, false);
    } else {
      for (const auto& r : o.records)
        if (r.t > t_start_ + 1e-9 * std::max(1.0, t_start_)) compare(r, o, true);
    }
    o.accurate = o.error <= opt_.tolerance;
    if (!o.accurate)
      o.message = fmt::format(
          "bounded, but differs from the reference by {:.3g} in {} at t = {:.6g} (relative; "
          "tolerance {:g})",
          o.error, o.error_in, o.error_t, opt_.tolerance);
  }

  bool stable(double dt) {
    Outcome o = trial(dt);
    judge(o);
    if (o.stable())
      say(
          fmt::format("dt = {:<12.6g} stable    (largest relative difference from the reference {:.2e}, in {} at "
                      "t = {:.6g})",
                      dt, o.error, o.error_in, o.error_t));
    else
      say(fmt::format("dt = {:<12.6g} not stable: {}", dt, o.message));
    trials_.push_back(o);
    return o.stable();
  }

  int run() {
    say(fmt::format("scan-dt: model {}, config {}, t from {:g} to {:g}; tolerance {:g} ({}), resolution {:g}",
                    opt_.model, opt_.config.empty() ? "(default)" : opt_.config, t0_, t_end_, opt_.tolerance,
                    opt_.end_only ? "accuracy columns at t_end" : "accuracy columns and shape at every row",
                    opt_.resolution));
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
    nlohmann::ordered_json trials = nlohmann::ordered_json::array();
    // Each trial and the reference carry the accuracy columns (by role) under their own names.
    for (const auto& o : trials_) {
      nlohmann::ordered_json t = {{"dt", num(o.dt)},
                                  {"stable", o.stable()},
                                  {"bounded", o.bounded},
                                  {"t_reached", num(o.t_reached)},
                                  {"steps", o.steps}};
      t.update(o.accuracy_values(columns_, false));
      t.update(nlohmann::ordered_json{{"difference", num(o.error)},
                                      {"difference_at", num(o.error_t)},
                                      {"difference_in", o.error_in},
                                      {"message", o.message}});
      trials.push_back(std::move(t));
    }
    nlohmann::ordered_json ref = nullptr;
    if (reference_) {
      ref = {{"dt", num(reference_->dt)}, {"sets", opt_.reference_sets}};
      ref.update(reference_->accuracy_values(columns_, true));
    }
    const nlohmann::ordered_json scan = {
        {"model", opt_.model},
        {"config", opt_.config},
        {"sets", opt_.sets},
        {"N", base_.integer("grid.N")},
        {"scheme", base_.string("time.scheme")},
        {"formulation", base_.has("model.formulation") ? base_.string("model.formulation") : ""},
        {"t0", num(t_start_)},
        {"t_end", num(t_end_)},
        {"compare", opt_.end_only ? "end" : "every row"},
        {"tolerance", num(opt_.tolerance)},
        {"resolution", num(opt_.resolution)},
        {"dt_max", num(dt_max)},
        {"dt_unstable", dt_unstable > 0 ? num(dt_unstable) : nullptr},
        {"reference", ref},
        {"trials", trials}};
    std::ofstream f(opt_.json);
    if (!f) throw InputError(fmt::format("cannot write --json {}", opt_.json));
    f << scan.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) << "\n";
  }

  const ScanOptions& opt_;
  PluginLoader loader_;
  LoadedModel model_;
  PluginInfo info_;
  Config base_;
  double t_end_ = 0.0, dt0_ = 0.0, t0_ = 0.0, t_start_ = 0.0;
  State start_;
  std::vector<Diagnostic> columns_;
  std::optional<Outcome> reference_;
  std::vector<double> ref_row_t_, ref_shape_t_;  // the reference's record times, and those that keep curves
  std::vector<std::size_t> ref_shape_i_;         // the records that keep curves
  std::vector<Outcome> trials_;
};

}  // namespace

int scan_dt(const ScanOptions& options) {
  if (options.model.empty()) throw InputError("scan-dt: --model is required");
  Scanner s(options);
  return s.run();
}

}  // namespace strand::runner
