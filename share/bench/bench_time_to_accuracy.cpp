// bench_time_to_accuracy: the wall time each method needs to reach one accuracy, against N.
//
// Cases: fig12 (curvature3d), the twisted ring and Fig. 15 to t = 4 (kirchhoff), the pair of
// Fig. 17 (klein_majda). For each case and N: a reference run (the intrinsic formulation,
// adaptive ark436 at rtol = atol = 1e-12); the intrinsic method at the cheapest setting of a
// short ladder (adaptive pairs at rtol 1e-5 .. 1e-8, the case's fixed-step scheme at 200 .. 3200
// steps) whose error is within the target;
// and the explicit Cartesian reference (rk4 on the points) at its largest stable step, found by
// `runner scan-dt` (share/docs/stability.md), or at the first of 0.9, 0.8, .. 0.1 of it whose
// error is within the target (near its stability edge an explicit run's error grows). The error
// is strand::accuracy_error at t_end (the model's accuracy columns, as scan-dt and
// bench_work_precision measure it) against the one reference for both methods: equal accuracy
// on the same answer. Wall times are RunResult::wall_seconds (the stepping and diagnostics, not
// the set-up), the least of --repeat runs (one for runs above 5 s). The ratio per N is
// Cartesian / intrinsic; its slope in N is the least-squares fit of log ratio on log N.
//   cmake --build build --target bench_time_to_accuracy runner
//   build/bin/bench_time_to_accuracy [--repeat R] [--target E] [--max-n N] [case...]
// Prints a table per case and, with --csv FILE, one CSV row per (case, N); exits 1 when a
// reference run or a scan failed (a row that reaches no setting within the target is a result).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_case.hpp"

namespace {

using strand::bench::Outcome;

struct Setting {
  std::string label;
  std::vector<std::string> sets;
};

std::vector<std::string> adaptive(const std::string& scheme, double rtol) {
  return {fmt::format("time.scheme=\"{}\"", scheme), "time.adaptive=true", fmt::format("time.rtol={:g}", rtol),
          fmt::format("time.atol={:g}", rtol)};
}

struct Case {
  std::string name, model, config;
  std::vector<std::string> sets;       // common to every run
  std::vector<std::string> cartesian;  // the explicit reference's formulation keys (rk4 added)
  std::vector<std::string> intrinsic;  // the intrinsic formulation's keys (for scan-dt's reference run)
  std::vector<int> sizes;
  double dt0_at_first_size;  // scan-dt's starting step for the Cartesian run at sizes.front()
  std::string fixed_scheme;  // the intrinsic ladder: this scheme at fixed steps, and
  std::vector<std::string> pairs = {"ark436", "ark324"};           // these pairs adaptive
  double target = 0.0;                                             // the case's target error (0: --target)
  std::vector<std::string> reference = adaptive("ark436", 1e-12);  // the reference run's time keys
  std::string reference_label = "adaptive ark436 at rtol 1e-12";
};

std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<std::string> fixed(const std::string& scheme, double dt) {
  return {fmt::format("time.scheme=\"{}\"", scheme), fmt::format("time.dt={:.17g}", dt)};
}

// A run timed as the least of `repeat` (once when the first run takes more than 5 s).
Outcome timed(const strand::PluginLoader& loader, const Case& c, const std::vector<std::string>& sets, int repeat) {
  Outcome o = strand::bench::run(loader, c.model, c.config, sets);
  for (int i = 1; i < repeat && o.result.wall_seconds < 5.0; ++i)
    o.result.wall_seconds =
        std::min(o.result.wall_seconds, strand::bench::run(loader, c.model, c.config, sets).result.wall_seconds);
  return o;
}

// runner scan-dt's dt_max for the Cartesian formulation (the reference run of the scan is the
// intrinsic formulation at its reference step), or NaN.
double cartesian_dt_max(const std::string& runner, const Case& c, const std::vector<std::string>& sets, double dt0) {
  const std::filesystem::path json =
      std::filesystem::temp_directory_path() / fmt::format("strand-tta-{}-{}.json", getpid(), c.name);
  std::string cmd = fmt::format("'{}' scan-dt -q --model {} --config '{}' --resolution 0.05 --json '{}'", runner,
                                c.model, c.config, json.string());
  for (const auto& s : joined(sets, joined(c.cartesian, {"time.scheme=\"rk4\"", fmt::format("time.dt={:g}", dt0)})))
    cmd += fmt::format(" --set '{}'", s);
  for (const auto& s : c.intrinsic) cmd += fmt::format(" --reference-set '{}'", s);
  cmd += fmt::format(" --reference-set 'time.scheme=\"{}\"' > /dev/null", c.fixed_scheme);
  if (std::system(cmd.c_str()) != 0) return NAN;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::filesystem::remove(json);
  return j.at("dt_max").get<double>();
}

struct Row {
  int n = 0;
  std::string intrinsic_setting;
  double intrinsic_error = NAN, intrinsic_wall = NAN;
  long intrinsic_rhs = 0;
  double dt_max = NAN, cartesian_dt = NAN, cartesian_error = NAN, cartesian_wall = NAN;
  long cartesian_rhs = 0;
  std::string problem;  // why the row is incomplete (a run or the scan failed)
  double ratio() const { return cartesian_wall / intrinsic_wall; }
};

Row measure(const strand::PluginLoader& loader, const std::string& runner, const Case& c, int n, double target,
            int repeat, double dt0) {
  Row row;
  row.n = n;
  const std::vector<std::string> at_n = joined(c.sets, {fmt::format("grid.N={}", n)});
  const Outcome ref = strand::bench::run(loader, c.model, c.config, joined(at_n, c.reference));
  if (!ref.finished()) {
    row.problem = "the reference run stopped: " + ref.result.message;
    return row;
  }
  // The intrinsic ladder: within each family the settings go from cheap to accurate, and the
  // first one within the target is that family's cheapest.
  const double t_end = ref.result.t;
  std::vector<std::vector<Setting>> families;
  for (const std::string& pair : c.pairs) {
    families.emplace_back();
    for (double rtol : {1e-5, 1e-6, 1e-7, 1e-8})
      families.back().push_back({fmt::format("{} rtol {:g}", pair, rtol), adaptive(pair, rtol)});
  }
  families.emplace_back();
  for (int steps : {200, 400, 800, 1600, 3200})
    families.back().push_back(
        {fmt::format("{} {} steps", c.fixed_scheme, steps), fixed(c.fixed_scheme, t_end / steps)});
  for (const auto& family : families)
    for (const Setting& s : family) {
      const Outcome o = timed(loader, c, joined(at_n, s.sets), repeat);
      const double error = strand::bench::error_against(o, ref);
      if (!(error <= target)) continue;
      if (row.intrinsic_setting.empty() || o.result.wall_seconds < row.intrinsic_wall) {
        row.intrinsic_setting = s.label;
        row.intrinsic_error = error;
        row.intrinsic_wall = o.result.wall_seconds;
        row.intrinsic_rhs = o.result.rhs_evaluations;
      }
      break;
    }
  row.dt_max = cartesian_dt_max(runner, c, at_n, dt0);
  if (!std::isfinite(row.dt_max)) {
    row.problem = "runner scan-dt found no stable step for the Cartesian formulation";
    return row;
  }
  const std::vector<std::string> cartesian = joined(at_n, joined(c.cartesian, {"time.scheme=\"rk4\""}));
  // Near its stability edge an explicit run's error grows quickly: the first of these fractions of
  // dt_max whose error is within the target (steps 10 % apart, so the explicit run's cost is
  // overstated by at most about 10 %).
  for (double fraction : {1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1}) {
    const double steps = std::ceil(t_end / (fraction * row.dt_max) - 1e-9);
    const double dt = t_end / steps;
    const Outcome o = timed(loader, c, joined(cartesian, {fmt::format("time.dt={:.17g}", dt)}), repeat);
    row.cartesian_dt = dt;
    row.cartesian_error = strand::bench::error_against(o, ref);
    row.cartesian_wall = o.result.wall_seconds;
    row.cartesian_rhs = o.result.rhs_evaluations;
    if (row.cartesian_error <= target) break;
  }
  return row;
}

// Least-squares slope of log y on log x.
double log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const auto k = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double a = std::log(x[i]), b = std::log(y[i]);
    sx += a, sy += b, sxx += a * a, sxy += a * b;
  }
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3, max_n = std::numeric_limits<int>::max();
  double target = 1e-6;
  std::string csv;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc)
      repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--target" && i + 1 < argc)
      target = std::atof(argv[++i]);
    else if (a == "--max-n" && i + 1 < argc)
      max_n = std::atoi(argv[++i]);
    else if (a == "--csv" && i + 1 < argc)
      csv = argv[++i];
    else
      names.push_back(a);
  }
  const std::string runner = (std::filesystem::path(argv[0]).parent_path() / "runner").string();
  const strand::PluginLoader loader;
  // fig12 to t = 1 with the filter applied per unit time (filter.dt), so that every run, whatever
  // its steps, approximates one problem; the Cartesian points with the equal-arclength
  // tangential velocity (without it they cluster and grow a grid-scale instability).
  const std::vector<Case> cases = {
      {"fig12",
       "curvature3d",
       STRAND_SOURCE_DIR "/share/configs/fig12.toml",
       {"time.t_end=1.0", "filter.dt=5e-4"},
       {"model.formulation=\"cartesian-rk4\"", "model.tangential=\"arclength\""},
       {"model.formulation=\"kappa-omega\"", "model.tangential=\"none\""},
       {128, 256, 512, 1024},
       1e-3,
       "sbdf4"},
      // The twisted ring below Michell's threshold (Tw + Wr = 1, perturbed, no damping, no
      // contact) to t = 0.5: the rod's bending and twist waves without the writhing instability.
      {"twisted_ring",
       "kirchhoff",
       STRAND_SOURCE_DIR "/share/configs/rod_stability.toml",
       {},
       {"model.formulation=\"cartesian-rk4\""},
       {"model.formulation=\"intrinsic\""},
       {64, 128, 256},
       1e-3,
       "ars222"},
      // Fig. 15 (the rod at the paper's conditions, with contact) to t = 4, past its first contacts.
      // Its contacts switch forces on across the step mollifier's band edges, which the adaptive
      // pairs resolve with very small steps: the reference is ars222 at 1/8 of the config's step,
      // and the target 1e-4 (the runs at the config's step differ from it by about 1e-2).
      {"fig15",
       "kirchhoff",
       STRAND_SOURCE_DIR "/share/configs/rod.toml",
       {"time.t_end=4.0"},
       {"model.formulation=\"cartesian-rk4\""},
       {"model.formulation=\"intrinsic\""},
       {256, 512},
       1e-4,
       "ars222",
       {"ark436", "ark324"},
       1e-4,
       fixed("ars222", 0.00125 / 8),
       "ars222 at dt = 0.00125 / 8"},
      // The antiparallel pair of Fig. 17 to t = 0.5, before the filaments meet.
      {"pair",
       "klein_majda",
       STRAND_SOURCE_DIR "/share/configs/fig17.toml",
       {"time.t_end=0.5"},
       {"model.formulation=\"cartesian-rk4\""},
       {"model.formulation=\"intrinsic\""},
       {128, 256, 512, 1024},
       1e-3,
       "cnlf"},
  };
  std::ofstream csv_out;
  if (!csv.empty()) {
    csv_out.open(csv);
    csv_out << "case,N,intrinsic,intrinsic_error,intrinsic_wall,intrinsic_rhs,dt_max,cartesian_dt,cartesian_error,"
               "cartesian_wall,cartesian_rhs,ratio\n";
  }
  fmt::print("wall: least of {} runs (one for runs above 5 s)\n", repeat);
  bool failures = false;
  for (const Case& c : cases) {
    if (!names.empty() && std::find(names.begin(), names.end(), c.name) == names.end()) continue;
    const double case_target = c.target > 0.0 ? c.target : target;
    fmt::print(
        "{} ({}): target error {:g} at t_end against the intrinsic formulation, {}\n{:>6} {:>18} {:>9} {:>9} {:>8} "
        "{:>10} {:>10} {:>9} {:>9} {:>8} {:>8}\n",
        c.name, c.model, case_target, c.reference_label, "N", "intrinsic", "error", "wall [s]", "rhs", "dt_max", "dt",
        "error", "wall [s]", "rhs", "ratio");
    std::vector<double> sizes, ratios;
    double dt0 = c.dt0_at_first_size;
    for (int n : c.sizes) {
      if (n > max_n) break;
      const Row r = measure(loader, runner, c, n, case_target, repeat, dt0);
      fmt::print("{:>6} {:>18} {:>9.2e} {:>9.3f} {:>8} {:>10.4g} {:>10.4g} {:>9.2e} {:>9.3f} {:>8} {:>8.1f}\n", n,
                 r.intrinsic_setting.empty() ? "none" : r.intrinsic_setting, r.intrinsic_error, r.intrinsic_wall,
                 r.intrinsic_rhs, r.dt_max, r.cartesian_dt, r.cartesian_error, r.cartesian_wall, r.cartesian_rhs,
                 r.ratio());
      if (!r.problem.empty()) {
        fmt::print(stderr, "{} N = {}: {}\n", c.name, n, r.problem);
        failures = true;
      }
      std::fflush(stdout);
      if (csv_out)
        csv_out << fmt::format("{},{},{},{:.6e},{:.6g},{},{:.6g},{:.6g},{:.6e},{:.6g},{},{:.6g}\n", c.name, n,
                               r.intrinsic_setting, r.intrinsic_error, r.intrinsic_wall, r.intrinsic_rhs, r.dt_max,
                               r.cartesian_dt, r.cartesian_error, r.cartesian_wall, r.cartesian_rhs, r.ratio());
      if (std::isfinite(r.ratio()) && r.cartesian_error <= case_target) sizes.push_back(n), ratios.push_back(r.ratio());
      if (std::isfinite(r.dt_max)) dt0 = r.dt_max / 4.0;  // the explicit step scales like h^2
    }
    if (sizes.size() >= 2)
      fmt::print("{}: the ratio grows like N^{:.2f} (least squares over N = {} .. {})\n", c.name,
                 log_slope(sizes, ratios), sizes.front(), sizes.back());
  }
  return failures ? 1 : 0;
}
