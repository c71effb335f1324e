// klein_majda: exact solutions (ring, helix, straight pair), the linear instability of the
// antiparallel pair, the invariants, and the intrinsic formulation against the Cartesian
// reference, run through the kernel's simulation driver as the runner runs them.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "strand/forces/interaction.hpp"
#include "strand/run/record.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
constexpr double pi = std::numbers::pi;

struct Run {
  Record record;
  std::vector<CurveGeometry> curves;  // at the last state
};

Run run(std::string_view toml, const std::vector<std::string>& sets = {}) {
  ModelPtr model = make_model(strand_plugin_entry());
  Run r{record(*model, toml, sets), {}};
  r.curves = model->geometry(r.record.result.last_good);
  return r;
}

// A ring of radius 1 about the z axis, counter-clockwise seen from +z (B = +z).
const char* ring = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.01
t_end = 1.0
[output]
every = 0.5
[curve]
x = "cos(a)"
y = "sin(a)"
z = "0"
circulation = 0.7
)toml";

// The helix (r cos a, r sin a, b a), r = 0.3, b = 1, one turn per period 2 pi.
const char* helix = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.002
t_end = 1.0
[output]
every = 0.5
[curve]
x = "0.3*cos(a)"
y = "0.3*sin(a)"
z = "a"
shift = [0.0, 0.0, 6.283185307179586]
circulation = 1.0
)toml";

// Two z-periodic filaments with circulations (1, -1), x, y formulas in a (z = a).
std::string two_filaments(const std::string& x1, const std::string& y1, const std::string& x2, const std::string& y2,
                          int n, double dt, double t_end, double every) {
  return fmt::format(R"toml(
[grid]
N = {}
period = 6.283185307179586
[time]
dt = {}
t_end = {}
[output]
every = {}
[[filament]]
x = "{}"
y = "{}"
z = "a"
shift = [0.0, 0.0, 6.283185307179586]
circulation = 1.0
[[filament]]
x = "{}"
y = "{}"
z = "a"
shift = [0.0, 0.0, 6.283185307179586]
circulation = -1.0
)toml",
                     n, dt, t_end, every, x1, y1, x2, y2);
}

// The pair at x = -0.5, 0.5 perturbed by (eps_x1 cos z, eps_y cos z) and (eps_x2 cos z, eps_y cos z).
std::string pair(double eps_x1, double eps_y, double eps_x2, double t_end, double dt) {
  return two_filaments(fmt::format("-0.5 + {:.17g}*cos(a)", eps_x1), fmt::format("{:.17g}*cos(a)", eps_y),
                       fmt::format("0.5 + {:.17g}*cos(a)", eps_x2), fmt::format("{:.17g}*cos(a)", eps_y), 64, dt, t_end,
                       t_end / 2);
}

// The paper's pair (eqs. (107), (108)) at a coarse grid.
std::string paper_pair(int n, double dt, double t_end) {
  return two_filaments("-0.5 + 0.3*cos(a)", "0.3*sin(a)", "0.5 + 0.3*cos(a)", "0.3*sin(a)", n, dt, t_end, t_end / 4);
}

const std::vector<std::vector<std::string>> variants = {
    {"model.self=kappaB", "model.partner=z", "model.distance=planar"},
    {"model.self=kappaB", "model.partner=alpha", "model.distance=planar"},
    {"model.self=kappaB", "model.partner=alpha", "model.distance=3d"},
    {"model.self=asymptotic", "model.partner=z", "model.distance=planar"},
    {"model.self=asymptotic", "model.partner=alpha", "model.distance=planar"},
    {"model.self=asymptotic", "model.partner=alpha", "model.distance=3d"},
};

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + " ";
  return s;
}

// Mode-1 cosine amplitude of the x separation x2 - x1 at equal height: (1/pi) int (x2 - x1) cos z dz.
double separation_mode(const Run& r) {
  const Eigen::Matrix3Xd& a = r.curves[0].points;
  const Eigen::Matrix3Xd p = interaction::partner_at_height(a, r.curves[1].points, Eigen::Vector3d(0, 0, 2 * pi));
  const int n = static_cast<int>(a.cols());
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    // dz = z_alpha dalpha: z_alpha from the neighbours (second order is plenty: z_alpha = 1 + O(eps^2)).
    const double zp = a(2, (j + 1) % n) + (j + 1 == n ? 2 * pi : 0.0),
                 zm = a(2, (j + n - 1) % n) - (j == 0 ? 2 * pi : 0.0);
    sum += (p(0, j) - a(0, j)) * std::cos(a(2, j)) * (zp - zm) / 2.0;
  }
  return sum / pi;
}

}  // namespace

TEST_SUITE("klein_majda") {
  TEST_CASE("a ring translates along its axis at Gamma / R keeping its radius (local induction)") {
    for (const char* formulation : {"intrinsic", "cartesian-rk4"}) {
      CAPTURE(std::string(formulation));
      const bool cartesian = std::string(formulation) == "cartesian-rk4";
      std::vector<std::string> sets{std::string("model.formulation=") + formulation};
      if (cartesian) sets.insert(sets.end(), {"time.scheme=rk4", "time.dt=0.0005"});
      const Run r = run(ring, sets);
      REQUIRE(!r.record.result.blew_up);
      const Eigen::Matrix3Xd& x = r.curves[0].points;
      const Eigen::Vector3d centre = x.rowwise().mean();
      CHECK(std::abs(centre.z() - 0.7 * 1.0) / 0.7 < 1e-8);  // z = Gamma t / R, t = 1
      CHECK(std::abs(centre.x()) < 1e-8);
      CHECK(std::abs(centre.y()) < 1e-8);
      double radius_error = 0.0;
      for (int j = 0; j < x.cols(); ++j)
        radius_error = std::max(radius_error, std::abs((x.col(j) - centre).norm() - 1.0));
      CHECK(radius_error < 1e-8);
    }
  }

  TEST_CASE("a helix moves rigidly: its radius kept and its phase atan2(y x) - z / b falling at Gamma / (b c)") {
    // Local induction on X = (r cos th, r sin th, b th): kappa B = (r / c^3)(b sin th, -b cos th, r),
    // a rotation about z at -Gamma b / c^3 plus a rise Gamma r^2 / c^3; the curve's phase at fixed
    // height therefore moves at -Gamma b / c^3 - Gamma r^2 / (b c^3) = -Gamma / (b c).
    const double r0 = 0.3, b = 1.0, c = std::sqrt(r0 * r0 + b * b);
    for (const char* formulation : {"intrinsic", "cartesian-rk4"}) {
      CAPTURE(std::string(formulation));
      const bool cartesian = std::string(formulation) == "cartesian-rk4";
      // CNLF's phase error is 1.8e-6 at dt = 0.002 and falls 4x per halving (measured): dt = 1e-4
      // puts it near 5e-9.
      std::vector<std::string> sets{std::string("model.formulation=") + formulation, "time.dt=0.0001"};
      if (cartesian) sets.insert(sets.end(), {"time.scheme=rk4", "time.dt=0.0005"});
      const Run r = run(helix, sets);
      REQUIRE(!r.record.result.blew_up);
      const Eigen::Matrix3Xd& x = r.curves[0].points;
      const double expected = -1.0 / (b * c);  // phase at t = 1
      double phase_error = 0.0, radius_error = 0.0;
      for (int j = 0; j < x.cols(); ++j) {
        const double phase = std::remainder(std::atan2(x(1, j), x(0, j)) - x(2, j) / b - expected, 2 * pi);
        phase_error = std::max(phase_error, std::abs(phase));
        radius_error = std::max(radius_error, std::abs(std::hypot(x(0, j), x(1, j)) - r0));
      }
      CHECK(phase_error < 1e-8);
      CHECK(radius_error < 1e-8);
    }
  }

  TEST_CASE("a straight antiparallel pair translates at 2 Gamma / d in every variant") {
    // X1,t = 2 Gamma2 t0 x (X1 - X2) / d^2 = 2 (-1) (0, -d, 0) / d^2 = (0, 2 / d, 0), and X2 the same.
    for (const auto& v : variants) {
      CAPTURE(joined(v));
      const Run r = run(pair(0, 0, 0, 0.5, 0.01), v);
      REQUIRE(!r.record.result.blew_up);
      for (const auto& g : r.curves) {
        CHECK(std::abs(g.points.row(1).mean() - 2.0 * 0.5) < 1e-12);
        CHECK(std::abs(g.points.row(0).mean() - (g.name == "filament_1" ? -0.5 : 0.5)) < 1e-12);
      }
      CHECK(std::abs(r.record.at(0.5, "min_distance") - 1.0) < 1e-12);
    }
  }

  TEST_CASE("a perturbed antiparallel pair grows at sigma = Gamma k sqrt(4 / d^2 - k^2) (linear stability)") {
    // Linearised (README.md): the mode p1 = (a + i b) cos kz, p2 = (-a + i b) cos kz of psi = x + i y
    // obeys a_t = Gamma k^2 b, b_t = Gamma (4 / d^2 - k^2) a; d = 1, k = 1: sigma = sqrt(3), and
    // (a, b) = (1, sqrt 3) is the growing eigenvector. Every variant agrees at linear order.
    const double sigma = std::sqrt(3.0), eps = 1e-6, t_end = 2.0;
    for (const auto& v : variants) {
      CAPTURE(joined(v));
      const Run r = run(pair(eps, std::sqrt(3.0) * eps, -eps, t_end, 0.002), v);
      REQUIRE(!r.record.result.blew_up);
      // The x separation 1 - 2 a(t) cos z: a(t) = eps e^{sigma t}.
      const double a = -separation_mode(r) / 2.0;
      const double measured = std::log(a / eps) / t_end;
      CAPTURE(measured);
      CHECK(std::abs(measured - sigma) / sigma < 0.02);
      CHECK(std::abs(measured - sigma) / sigma < 1e-3);  // what it achieves (nonlinear and dt^2 terms)
    }
  }

  TEST_CASE("the intrinsic formulation agrees with the Cartesian reference on the paper's pair in every variant") {
    // N = 64 to t = 0.1: both resolve the pair; the difference is the time error, CNLF's
    // O(dt^2) at dt = 1e-4 (RK4's is far smaller).
    for (const auto& v : variants) {
      CAPTURE(joined(v));
      const Run a = run(paper_pair(64, 1e-4, 0.1), v);
      const Run b = run(paper_pair(64, 1e-4, 0.1), with(v, {"model.formulation=cartesian-rk4", "time.scheme=rk4"}));
      REQUIRE(!a.record.result.blew_up);
      REQUIRE(!b.record.result.blew_up);
      double diff = 0.0;
      for (std::size_t i = 0; i < 2; ++i)
        diff = std::max(diff, (a.curves[i].points - b.curves[i].points).cwiseAbs().maxCoeff());
      CAPTURE(diff);
      CHECK(diff < 1e-7);
      CHECK(std::abs(a.record.at(0.1, "min_distance") - b.record.at(0.1, "min_distance")) < 1e-7);
    }
  }

  TEST_CASE("impulse and angular impulse and the Hamiltonian are conserved to CNLF's O(dt^2) (partner z)") {
    // The invariants of README.md hold exactly for partner = "z"; on the paper's pair (N = 128,
    // to t = 0.4) their drift must be CNLF's: ~4x smaller when dt halves. Absolute drifts: the
    // pair's y impulse and angular impulse are 0 by symmetry.
    for (const char* self : {"kappaB", "asymptotic"}) {
      CAPTURE(std::string(self));
      std::vector<double> drift[2];
      for (int level = 0; level < 2; ++level) {
        const double dt = level == 0 ? 0.002 : 0.001;
        const Record r = run(paper_pair(128, dt, 0.4), {std::string("model.self=") + self, "model.partner=z"}).record;
        REQUIRE(!r.result.blew_up);
        for (const char* name : {"impulse_x", "impulse_y", "angular_impulse", "hamiltonian"}) {
          const std::vector<double> v = r.column(name);
          double d = 0.0;
          for (double x : v) d = std::max(d, std::abs(x - v.front()));
          drift[level].push_back(d);
        }
      }
      for (std::size_t c = 0; c < 4; ++c) {
        CAPTURE(c);
        CAPTURE(drift[0][c]);
        CAPTURE(drift[1][c]);
        CHECK(drift[1][c] < 1e-5);
        CHECK(drift[0][c] / drift[1][c] > 3.5);
        CHECK(drift[0][c] / drift[1][c] < 4.5);
      }
    }
  }

  TEST_CASE("the paper's pair stops at the same step whatever the output cadence") {
    // Closures and the filaments' meeting are checked every step, not on the rows only.
    ModelPtr model = make_model(strand_plugin_entry());
    const std::string pair = paper_pair(256, 0.0025, 0.85);
    const Record a = record(*model, pair, {"output.every=0.0025"});
    REQUIRE(a.result.blew_up);
    for (const char* every : {"output.every=0.05", "output.every=0.85"}) {
      CAPTURE(every);
      const Record b = record(*model, pair, {every});
      CHECK(b.result.steps == a.result.steps);
      CHECK(b.result.message == a.result.message);
    }
  }

  TEST_CASE("the invariants' roles: invariant for partner z and info for partner alpha") {
    ModelPtr model = make_model(strand_plugin_entry());
    for (const auto& [partner, role] : {std::pair{"z", Role::invariant}, std::pair{"alpha", Role::info}}) {
      const Record r = record(*model, paper_pair(32, 0.01, 0.01), {std::string("model.partner=") + partner});
      CAPTURE(std::string(partner));
      const auto columns = declared_diagnostics(*model);
      for (const char* name : {"impulse_x", "angular_impulse", "hamiltonian"}) {
        const auto it =
            std::find_if(columns.begin(), columns.end(), [&](const Diagnostic& d) { return d.name == name; });
        REQUIRE(it != columns.end());
        CHECK(it->role == role);
      }
    }
  }

  TEST_CASE("filaments that meet end the run as an event naming the filaments and t and z") {
    // The paper's pair collapses: the default variant (kappaB, alpha, 3d) meets at t = 0.78875 at
    // N = 256, 512 and 1024 alike (share/report/klein_majda/README.md), near the paper's 0.79.
    // The closures, checked every step, grow past run.closure_limit = 1e-3 a few steps before
    // (t = 0.78375 at N = 256): the default experiment's limit of 0.1 leaves the meeting to end it.
    const Run r = run(paper_pair(256, 0.00125, 1.0), {"run.closure_limit=0.1"});
    CAPTURE(r.record.result.message);
    REQUIRE(r.record.result.event);
    CHECK_FALSE(r.record.result.blew_up);
    CHECK(r.record.result.event->name == "filaments_met");
    CHECK(r.record.result.message.find("filaments 1 and 2 met at t = 0.78875 (z = ") != std::string::npos);
    CHECK(r.record.result.t == doctest::Approx(0.78875));
  }
}
