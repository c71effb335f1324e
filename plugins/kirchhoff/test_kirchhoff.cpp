// kirchhoff (intrinsic formulation): steady twisted rings, energy conservation at the
// scheme's order, the damping's energy balance, and agreement with the independent Cartesian
// formulation, all run through the kernel's driver exactly as the runner runs them.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "strand/error.hpp"
#include "strand/io/config.hpp"
#include "strand/run/record.hpp"
#include "strand/run/simulation.hpp"

extern "C" const strand_plugin_descriptor* strand_plugin_entry() noexcept;

namespace {

using namespace strand;
constexpr double pi = std::numbers::pi;

Record run(std::string_view toml, const std::vector<std::string>& sets = {}) {
  ModelPtr model = make_model(strand_plugin_entry());
  return record(*model, toml, sets);
}

// A unit circle with a small out-of-plane and in-plane perturbation, Tw + Wr = 1 (below the
// Michell threshold sqrt(3) for Gamma = 1), no damping, no contact.
const char* perturbed_ring = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.002
t_end = 0.5
scheme = "sbdf2"
[output]
every = 0.5
diagnostics_every = 0.01
[model]
omega = "1"
link = 1.0
[curve]
x = "cos(a) + 0.02*cos(2*a)"
y = "sin(a) - 0.03*sin(3*a)"
z = "0.04*sin(2*a)"
)toml";

// The narrow-bump variant of Fig. 15 (share/configs/variants/rod_narrow_bump.toml) at N = 128
// without contact: it writhes and passes through itself.
const char* crossing_rod = R"toml(
[grid]
N = 128
period = 6.283185307179586
[time]
dt = 0.0025
t_end = 6.0
scheme = "ars222"
[output]
every = 0.5
[model]
gamma = 1.0
eta1 = 0.5
eta2 = 0.5
omega = "1 + 0.02/cosh((a - pi)/0.3)^2"
link = 5.0
[run]
closure_limit = 0.05
[curve]
x = "cos(a)"
y = "sin(a)"
z = "0"
)toml";

double energy_drift(const Record& r) {
  const std::vector<double> e = r.column("energy");
  double worst = 0.0;
  for (double v : e) worst = std::max(worst, std::abs(v - e.front()));
  return worst / e.front();
}

}  // namespace

TEST_SUITE("kirchhoff") {
  TEST_CASE("a rod passing through itself stops at the same step whatever the output cadence") {
    // The link number is watched every step (a declared diagnostic), not read off the rows.
    const Record a = run(crossing_rod, {"output.every=0.01"});
    REQUIRE(a.result.blew_up);
    CHECK(a.result.message.find("the rod passed through itself") != std::string::npos);
    for (const char* every : {"output.every=0.5", "output.every=6"}) {
      CAPTURE(every);
      const Record b = run(crossing_rod, {every});
      CHECK(b.result.steps == a.result.steps);
      CHECK(b.result.message == a.result.message);
    }
  }

  TEST_CASE("a uniformly twisted ring below the Michell threshold is a steady state") {
    const char* ring = R"toml(
[grid]
N = 64
period = 6.283185307179586
[time]
dt = 0.01
t_end = 1.0
scheme = "sbdf2"
[output]
every = 0.5
[model]
omega = "1"
[curve]
x = "cos(a)"
y = "sin(a)"
z = "0"
)toml";
    const Record r = run(ring);
    INFO(r.result.message);
    REQUIRE(!r.result.blew_up);
    CHECK(std::abs(r.at(1.0, "twist") - 1.0) < 1e-12);
    CHECK(std::abs(r.at(1.0, "writhe")) < 1e-12);
    CHECK(r.at(1.0, "kinetic") < 1e-20);
    CHECK(std::abs(r.at(1.0, "kappa_max") - 1.0) < 1e-10);
    CHECK(std::abs(r.at(1.0, "kappa_min") - 1.0) < 1e-10);
  }

  TEST_CASE("the stiff block's symbol is the rod's linearisation at orders q^2 and q about its mean twist") {
    // A unit ring at rest with a strong uniform twist w0 = 20 (an equilibrium, Michell-unstable,
    // which does not matter for a derivative): the full right-hand side's response to one Fourier
    // mode k of one field, by central differences, against the symbol (intrinsic.hpp). Entry by
    // entry the difference is of order 1 + kappa q + w0^2 (terms the symbol leaves explicit),
    // small beside the q^2 bending entries and the 2 w0 q twist couplings that it carries (a
    // symbol without them, as before, misses those entries by 100%).
    for (double gamma : {1.0, 0.7}) {
      CAPTURE(gamma);
      ModelPtr model = make_model(strand_plugin_entry());
      Config config = Config::from_string(strand_plugin_entry()->default_toml, "default.toml");
      for (const std::string s : {"grid.N=256", "contact.kind=\"none\"", "model.omega=\"20\"", "model.link=20.0",
                                  "model.eta1=0.3", "curve.x=\"cos(a)\"", "curve.y=\"sin(a)\"", "curve.z=\"0\""})
        config.set(s);
      config.set("model.gamma=" + std::to_string(gamma));
      validated_spec(*model, config);
      Simulation sim(*model, config);
      const SpectralGrid& grid = sim.grid();
      const State u = model->initial_state();
      const auto symbols = stiff_symbols(*model, grid, u);
      const auto blocks = model->stiff_blocks();
      REQUIRE(blocks.size() == 2);
      const std::vector<FieldId>& fields = blocks[0].fields;  // kappa1, kappa2, U, V
      REQUIRE(fields.size() == 4);
      const double w0 = 20.0, eps = 1e-7;
      for (int k : {40, 80}) {
        CAPTURE(k);
        const double q = k;  // 2 pi k / L with L = 2 pi
        const StiffMatrix& a = symbols[0][static_cast<std::size_t>(k)];
        for (int j = 0; j < 4; ++j) {
          State plus = u, minus = u, fp = u, fm = u;
          const Field wave = eps * (k * grid.nodes()).cos();
          plus[fields[j]] += wave;
          minus[fields[j]] -= wave;
          model->rhs(0.0, plus, fp);
          model->rhs(0.0, minus, fm);
          const std::complex<double> input = grid.forward(wave)[k];
          for (int i = 0; i < 4; ++i) {
            const Field response = (fp[fields[i]] - fm[fields[i]]) / 2.0;
            const std::complex<double> j_ij = grid.forward(response)[k] / input;
            CAPTURE(i);
            CAPTURE(j);
            CAPTURE(j_ij);
            CAPTURE(a(i, j));
            // Of order 1 + kappa q + w0^2 with kappa = 1 (measured: w0^2 in kappa1_t ~ -w0^2 U).
            CHECK(std::abs(j_ij - a(i, j)) < 1.25 * (1.0 + q + w0 * w0));
            if (std::abs(a(i, j)) > 0.0) CHECK(std::abs(j_ij - a(i, j)) < 0.3 * std::abs(a(i, j)));
          }
        }
      }
    }
  }

  TEST_CASE(
      "without damping the energy and Tw + Wr are conserved to the scheme's order (sbdf2, ars222: 2, ark324: 3)") {
    struct Case {
      const char* scheme;
      double dt, min_order, max_fine_drift;  // the drift bounds: twice the measured value
    };
    for (const Case c :
         {Case{"sbdf2", 0.002, 1.7, 3e-6}, Case{"ars222", 0.002, 1.7, 4e-7}, Case{"ark324", 0.004, 2.6, 2e-6}}) {
      const std::string name = c.scheme;
      CAPTURE(name);
      const std::string scheme = std::string("time.scheme=") + c.scheme;
      const Record a = run(perturbed_ring, {scheme, "time.dt=" + std::to_string(c.dt)});
      const Record b = run(perturbed_ring, {scheme, "time.dt=" + std::to_string(c.dt / 2)});
      REQUIRE(!a.result.blew_up);
      REQUIRE(!b.result.blew_up);
      const double da = energy_drift(a), db = energy_drift(b);
      const double order = std::log2(da / db);
      MESSAGE(name << ": relative energy drift over t in [0, 0.5]: " << da << " (dt = " << c.dt << "), " << db
                   << " (dt / 2); order " << order);
      CHECK(order > c.min_order);
      CHECK(db < c.max_fine_drift);
      CHECK(a.at(0.5, "kinetic") > 1e-6);  // the ring did move
      // Tw + Wr is conserved by the exact flow; the discrete one to the scheme's order too.
      const double la = std::abs(a.at(0.5, "link") - 1.0), lb = std::abs(b.at(0.5, "link") - 1.0);
      MESSAGE(name << ": link drift at t = 0.5: " << la << ", " << lb << "; order " << std::log2(la / lb));
      CHECK(std::log2(la / lb) > c.min_order);
    }
  }

  TEST_CASE("with damping the energy falls at the rate eta1 int |X_t|^2 + eta2 int lambda3^2") {
    const Record r =
        run(perturbed_ring, {"model.eta1=0.3", "model.eta2=0.5", "time.dt=0.0005", "output.diagnostics_every=0.005"});
    REQUIRE(!r.result.blew_up);
    const std::vector<double> e = r.column("energy"), d = r.column("dissipation");
    // E(t) - E(0) against -int_0^t dissipation (trapezoid over the rows, 0.005 apart).
    double integral = 0.0, worst = 0.0;
    for (std::size_t i = 1; i < e.size(); ++i) {
      integral += 0.5 * (d[i] + d[i - 1]) * (r.t[i] - r.t[i - 1]);
      worst = std::max(worst, std::abs(e[i] - e[0] + integral));
    }
    MESSAGE("energy lost " << e.front() - e.back() << ", dissipated " << integral << ", worst mismatch " << worst);
    CHECK(integral > 1e-5);
    CHECK(worst < 1e-3 * integral);
  }

  TEST_CASE("the intrinsic and the Cartesian formulations agree on a perturbed twisted ring at t = 1") {
    // Two codes that share only spectral derivatives and the tension solver. The intrinsic run
    // is SBDF2, Richardson-extrapolated from dt = 2e-4 and 1e-4 (error O(dt^3)); the Cartesian
    // one RK4 at dt = 2e-4, below its h^2 limit at N = 64 (3e-3). (At N = 32 the
    // velocities' first step already has 7% of its amplitude in the top quarter of the modes.)
    const std::vector<std::string> small = {"grid.N=64", "time.t_end=1.0", "output.every=1.0",
                                            "output.diagnostics_every=1.0", "model.eta1=0.2"};
    auto with = [&](std::vector<std::string> extra) {
      extra.insert(extra.begin(), small.begin(), small.end());
      return extra;
    };
    const Record a = run(perturbed_ring, with({"time.dt=0.0002"}));
    const Record b = run(perturbed_ring, with({"time.dt=0.0001"}));
    const Record c =
        run(perturbed_ring, with({"model.formulation=cartesian-rk4", "time.scheme=rk4", "time.dt=0.0002"}));
    INFO(a.result.message, " / ", c.result.message);
    REQUIRE(!a.result.blew_up);
    REQUIRE(!b.result.blew_up);
    REQUIRE(!c.result.blew_up);
    for (const std::string name : {"bending", "twisting", "kinetic", "writhe", "energy"}) {
      CAPTURE(name);
      const double extrapolated = (4.0 * b.at(1.0, name) - a.at(1.0, name)) / 3.0;
      const double cartesian = c.at(1.0, name);
      MESSAGE(name << ": intrinsic " << extrapolated << " (dt-difference " << b.at(1.0, name) - a.at(1.0, name)
                   << "), cartesian " << cartesian << ", difference " << extrapolated - cartesian);
      CHECK(std::abs(extrapolated - cartesian) < 1e-8 * std::max(1.0, std::abs(cartesian)));
    }
    // kappa_max (a nodal maximum) has a 100x larger time error (dt-difference 6.5e-5): 1e-5.
    CHECK(std::abs((4.0 * b.at(1.0, "kappa_max") - a.at(1.0, "kappa_max")) / 3.0 - c.at(1.0, "kappa_max")) < 1e-5);
    CHECK(c.at(1.0, "kinetic") > 1e-5);  // it moved
  }

  TEST_CASE("a twisted ring stays round below the Michell threshold Tw = sqrt(3)/Gamma and writhes above it") {
    // At two Gamma, a ring with a small perturbation and an integer twist (the frame of a closed
    // rod closes only then): Gamma = 1, threshold 1.73: Tw = 1 and 2; Gamma = 0.5, threshold
    // 3.46: Tw = 3 and 4. Below the threshold the bending energy's departure from the ring's
    // (pi / Gamma) stays small; above it grows exponentially, and the growth rate the intrinsic
    // code measures is the one the independent Cartesian code measures.
    for (const double gamma : {1.0, 0.5}) {
      const double threshold = std::sqrt(3.0) / gamma;
      CAPTURE(gamma);
      auto departure = [&](double tw, bool cartesian, double t1, double t2) {
        std::vector<std::string> sets = {"grid.N=32",
                                         "time.t_end=" + std::to_string(t2),
                                         "output.every=" + std::to_string(t2),
                                         "output.diagnostics_every=0.1",
                                         "model.gamma=" + std::to_string(gamma),
                                         "model.link=" + std::to_string(tw),
                                         "curve.x=\"cos(a) + 1e-4*cos(2*a)\"",
                                         "curve.y=\"sin(a)\"",
                                         "curve.z=\"1e-4*sin(2*a)\""};
        if (cartesian)
          sets.insert(sets.end(), {"model.formulation=cartesian-rk4", "time.scheme=rk4", "time.dt=0.0005"});
        else
          sets.push_back("time.dt=0.0005");
        const Record r = run(perturbed_ring, sets);
        REQUIRE(!r.result.blew_up);
        const double ring = pi / gamma;
        return std::pair{std::abs(r.at(t1, "bending") - ring), std::abs(r.at(t2, "bending") - ring)};
      };
      const double tw_below = std::floor(threshold), tw_above = std::ceil(threshold);
      const auto below = departure(tw_below, false, 1.0, 3.0);
      CHECK(below.second < 10.0 * below.first + 1e-12);  // no exponential growth
      const auto above_i = departure(tw_above, false, 1.0, 3.0);
      const auto above_c = departure(tw_above, true, 1.0, 3.0);
      const double rate_i = std::log(above_i.second / above_i.first) / 2.0;
      const double rate_c = std::log(above_c.second / above_c.first) / 2.0;
      MESSAGE("Gamma = " << gamma << ": bending departure below threshold " << below.first << " -> " << below.second
                         << "; growth rate above (energy): intrinsic " << rate_i << ", cartesian " << rate_c);
      CHECK(rate_i > 0.5);
      CHECK(std::abs(rate_i - rate_c) < 0.02 * rate_c);
    }
  }

  TEST_CASE("a config without [time] runs with kirchhoff's own default scheme, ars222, not the kernel's sbdf4") {
    // perturbed_ring without its [time] section: time.scheme comes from the model's declaration.
    const char* no_time = R"toml(
[grid]
N = 64
period = 6.283185307179586
[output]
every = 0.02
diagnostics_every = 0.005
[model]
omega = "1"
link = 1.0
[curve]
x = "cos(a) + 0.02*cos(2*a)"
y = "sin(a) - 0.03*sin(3*a)"
z = "0.04*sin(2*a)"
)toml";
    const Record own = run(no_time, {"time.t_end=0.02"});
    INFO(own.result.message);
    REQUIRE(!own.result.blew_up);
    CHECK(own.rows == run(no_time, {"time.t_end=0.02", "time.scheme=ars222"}).rows);
    CHECK(own.rows != run(no_time, {"time.t_end=0.02", "time.scheme=sbdf2"}).rows);
    // The kernel's default would be refused (the rod's bending waves are dispersive).
    CHECK_THROWS_AS(run(no_time, {"time.t_end=0.02", "time.scheme=sbdf4"}), InputError);
  }
}
