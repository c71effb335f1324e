// The filament-model skeleton of share/docs/plugins.md, built and run: X_t = kappa N + c kappa B per filament
// on the kernel's FilamentSet. For a circle of radius r0 the flow has the exact solution
//   r(t)^2 = r0^2 - 2t (curve shortening),  centre moving along the binormal with speed c / r,
//   so it travels c (r0 - r(t)),
// which checks the filament slots, the stiff blocks per filament and the absolute motion of
// every anchor (the translation is invisible to the intrinsic variables alone).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "strand/geometry/filament.hpp"
#include "strand/run/simulation.hpp"

namespace {

// --- share/docs/plugins.md's code, unchanged -------------------------------------------------
class MyFilaments final : public strand::Model {
 public:
  void declare(strand::ConfigSpec& spec) const override {
    strand::space::FilamentSet::declare(spec);  // [curve] or [[filament]] x, y, z, shift
    strand::space::FilamentSet::declare_key(spec, "c", strand::ValueType::real, 0.0, "binormal coefficient c");
  }
  void configure(const strand::Config& config, const strand::SpectralGrid& grid) override {
    grid_ = std::make_unique<strand::SpectralGrid>(grid);
    set_ = std::make_unique<strand::space::FilamentSet>(config, grid, strand::space::FilamentFields{});
    for (const auto& f : *set_) c_.push_back(config.real(f.key("c")));  // curve.c or filament.<i>.c
  }
  std::shared_ptr<const strand::StateLayout> layout() const override { return set_->layout(); }
  strand::State initial_state() override { return set_->initial_state(*grid_); }
  void rhs(double, const strand::State& u, strand::State& dudt) override {
    for (const auto& f : *set_) {
      const strand::Field k1 = f.kappa1(u), k2 = f.kappa2(u);
      // kappa N = k1 N1 - k2 N2 and kappa B = k2 N1 + k1 N2 (frame of eq. (45)); no spin.
      f.store(strand::space::kinematics(*grid_, k1, k2, f.omega(u), f.length(u), k1 + c_[f.index()] * k2,
                                        c_[f.index()] * k1 - k2, strand::Field::Zero(grid_->size()), f.anchor(u)),
              dudt);
    }
  }
  std::vector<strand::StiffBlock> stiff_blocks() const override {
    std::vector<strand::StiffBlock> b;
    for (const auto& f : *set_) b.push_back({{f.kappa1_id()}}), b.push_back({{f.kappa2_id()}});
    return b;
  }
  // The symbols depend on each filament's length; the kernel re-tabulates them when one changes.
  void stiff_parameters(const strand::State& u, std::vector<double>& lengths) const override {
    for (const auto& f : *set_) lengths.push_back(f.length(u));
  }
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& lengths,
                    strand::StiffMatrix& a) const override {
    const double q = (*set_)[block / 2].wavenumber(*grid_, k, lengths[block / 2]);  // 2 pi k / L_i
    a(0, 0) = -q * q;
  }
  void project(strand::State& u) override { set_->project(u); }        // re-orthonormalise the anchors
  void declare_diagnostics(strand::DiagnosticTable& table) override {  // L_1, closure_1, L_2, ...
    for (const auto& f : *set_)
      columns_.push_back({table.add(f.column({"L", strand::Role::accuracy})),
                          table.add(f.column({"closure", strand::Role::closure}))});
  }
  void measure(double, const strand::State& u, strand::Measurement& m) override {
    for (const auto& f : *set_) {
      const auto& [length, closure] = columns_[static_cast<std::size_t>(f.index())];
      m.set(length, f.length(u));
      m.set(closure, f.reconstruct(*grid_, u).closure);
    }
  }
  std::vector<strand::CurveGeometry> geometry(const strand::State& u) override {
    std::vector<strand::CurveGeometry> g;
    for (const auto& f : *set_) g.push_back({f.name(), f.points(*grid_, u), f.closed(), {}, {}});
    return g;
  }

 private:
  std::unique_ptr<strand::SpectralGrid> grid_;
  std::unique_ptr<strand::space::FilamentSet> set_;
  std::vector<double> c_;
  std::vector<std::pair<strand::DiagnosticId, strand::DiagnosticId>> columns_;  // L and closure per filament
};
// --- end of share/docs/plugins.md's code -----------------------------------------------------

// Unit circle in the xy-plane (binormal +z) with c = 0.5; radius-0.5 circle in the plane
// x = 4 traversed so that its binormal is +x, with c = -0.25 (moves towards -x). The small
// circle's centre error is SBDF4's: 1.1e-9 at dt = 1e-4, 6.6e-11 at 5e-5 (measured, ratio 16).
const char* config = R"toml(
[grid]
N = 32
period = 6.283185307179586
[time]
dt = 0.00005
t_end = 0.1
scheme = "sbdf4"
[output]
every = 0.05
[[filament]]
x = "cos(a)"
y = "sin(a)"
z = "0"
c = 0.5
[[filament]]
x = "4"
y = "0.5*cos(a)"
z = "0.5*sin(a)"
c = -0.25
)toml";

}  // namespace

TEST_SUITE("filament") {
  TEST_CASE("the README's filament skeleton: each circle shrinks and travels along its binormal exactly") {
    MyFilaments model;
    strand::Config c = strand::Config::from_string(config, "skeleton.toml");
    strand::validated_spec(model, c);
    strand::Simulation sim(model, c);
    CHECK(sim.diagnostic_names() == std::vector<std::string>{"L_1", "closure_1", "L_2", "closure_2", "dt"});
    const strand::RunResult r = sim.run();
    REQUIRE(!r.blew_up);
    const double t = r.t;
    const std::vector<strand::CurveGeometry> g = model.geometry(r.last_good);
    REQUIRE(g.size() == 2);
    struct Expected {
      double r0, c;
      Eigen::Vector3d centre0, binormal;
    };
    const Expected expected[2] = {{1.0, 0.5, {0, 0, 0}, {0, 0, 1}}, {0.5, -0.25, {4, 0, 0}, {1, 0, 0}}};
    for (int i = 0; i < 2; ++i) {
      CAPTURE(i);
      const Expected& e = expected[i];
      const double radius = std::sqrt(e.r0 * e.r0 - 2 * t);
      const Eigen::Vector3d centre = g[static_cast<std::size_t>(i)].points.rowwise().mean();
      const Eigen::Vector3d centre_exact = e.centre0 + e.c * (e.r0 - radius) * e.binormal;
      CHECK((centre - centre_exact).norm() < 1e-9);
      CHECK((centre - e.centre0).norm() > 0.01);  // it did travel
      const double r_max = (g[static_cast<std::size_t>(i)].points.colwise() - centre).colwise().norm().maxCoeff();
      CHECK(std::abs(r_max - radius) < 1e-9);
    }
  }
}
