// binormal_flow: space curves moving by X_t = c kappa B, the local induction approximation of a
// thin vortex filament; closed or periodic with a shift, one or several ([[filament]]), each
// moving on its own. The 3-D example plugin of share/docs/plugins.md, built out
// of tree.
#include <string>

#include "strand/geometry/filament.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/time/scheme.hpp"

namespace {

using namespace strand;

class BinormalFlow final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    space::FilamentSet::declare(spec);  // [curve] or [[filament]]: x, y, z, shift
    spec.add("model.c", ValueType::real, 1.0, "the coefficient c of X_t = c kappa B (the filament's circulation)");
    spec.set_default("time.scheme", std::string("cnlf")).doc += " (binormal_flow: cnlf)";
  }
  void configure(const Config& config, const SpectralGrid& grid) override {
    c_ = config.real("model.c");
    grid_ = std::make_unique<SpectralGrid>(grid);
    set_ = std::make_unique<space::FilamentSet>(config, grid, space::FilamentFields{});
  }
  std::shared_ptr<const StateLayout> layout() const override { return set_->layout(); }
  State initial_state() override { return set_->initial_state(*grid_); }

  // In the frame of strand/geometry/frame3d.hpp, T_s = kappa1 N1 - kappa2 N2 = kappa N, so
  // kappa B = T x kappa N = kappa2 N1 + kappa1 N2: U = c kappa2, V = c kappa1, no spin. Then
  // g = U kappa1 - V kappa2 = 0: no tangential velocity, and L is constant.
  void rhs(double, const State& u, State& dudt) override {
    const Field spin = Field::Zero(grid_->size());
    for (const space::Filament& f : *set_) {
      const Field k1 = f.kappa1(u), k2 = f.kappa2(u);
      f.store(space::kinematics(*grid_, k1, k2, f.omega(u), f.length(u), c_ * k2, c_ * k1, spin, f.anchor(u)), dudt);
    }
  }

  // kappa1_t = lambda2_s + ... = c kappa2_ss + ..., kappa2_t = lambda1_s + ... = -c kappa1_ss + ...:
  //   d/dt (kappa1, kappa2)^_k = c q^2 [[0, -1], [1, 0]] (kappa1, kappa2)^_k,  q = 2 pi k / L,
  // eigenvalues +- i c q^2, one block per filament. Two first derivatives: no Nyquist mode.
  std::vector<StiffBlock> stiff_blocks() const override {
    std::vector<StiffBlock> blocks;
    for (const space::Filament& f : *set_) blocks.push_back({{f.kappa1_id(), f.kappa2_id()}});
    return blocks;
  }
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override {
    parameters.push_back(c_);
    for (const space::Filament& f : *set_) parameters.push_back(f.length(predicted));
  }
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    const double q = (*set_)[block].wavenumber(*grid_, k, p[1 + block]);
    a(0, 1) = -p[0] * q * q;
    a(1, 0) = p[0] * q * q;
  }
  // SBDF3/4 amplify on part of the imaginary axis, where the block's eigenvalues lie.
  std::optional<std::string> refuse_scheme(const ImexScheme& scheme, double, const SpectralGrid&) const override {
    if (scheme.imaginary_axis_stable) return std::nullopt;
    return std::string(scheme.name) +
           " amplifies on part of the imaginary axis, where the (kappa1, kappa2) block's eigenvalues +- i c q^2 "
           "lie: use cnlf (the default) or sbdf2";
  }
  void project(State& u) override { set_->project(u); }  // re-orthonormalise the anchors

  void declare_diagnostics(DiagnosticTable& table) override {
    columns_.clear();
    for (const space::Filament& f : *set_) {
      Columns c;
      c.length = table.add(f.column(Diagnostic("L", Role::accuracy).means("length (conserved)", "length")));
      c.kappa_max = table.add(f.column(Diagnostic("kappa_max", Role::accuracy).means("largest curvature", "1/length")));
      c.closure = table.add(f.column(Diagnostic("closure", Role::closure).means("the reconstruction's residual")));
      // d/dt (1/2) oint X x X_s ds = oint X_t x X_s ds = c oint X_ss ds = 0 on a closed curve.
      if (f.closed())
        for (const char* axis : {"x", "y", "z"})
          c.impulse.push_back(
              table.add(f.column(Diagnostic(std::string("impulse_") + axis, Role::invariant, "impulse")
                                     .means("component of the impulse (1/2) oint X x dX", "length^2"))));
      columns_.push_back(c);
    }
  }
  void measure(double, const State& u, Measurement& m) override {
    for (const space::Filament& f : *set_) {
      const Columns& c = columns_[static_cast<std::size_t>(f.index())];
      const space::Reconstruction r = f.reconstruct(*grid_, u);
      m.set(c.closure, r.closure);
      if (!m.wanted(c.length)) continue;  // a step between rows: only the closure is watched
      m.set(c.length, f.length(u));
      m.set(c.kappa_max, (f.kappa1(u).square() + f.kappa2(u).square()).sqrt().maxCoeff());
      Eigen::Vector3d impulse = Eigen::Vector3d::Zero();  // (1/2) sum X x T ds, ds = L / N
      for (int j = 0; j < grid_->size(); ++j) impulse += r.points.col(j).cross(r.frame.t.col(j));
      impulse *= 0.5 * f.length(u) / grid_->size();
      for (std::size_t d = 0; d < c.impulse.size(); ++d) m.set(c.impulse[d], impulse[static_cast<Eigen::Index>(d)]);
    }
  }
  std::vector<CurveGeometry> geometry(const State& u) override {
    std::vector<CurveGeometry> curves;
    for (const space::Filament& f : *set_) {
      space::Reconstruction r = f.reconstruct(*grid_, u);
      curves.push_back({f.name(),
                        std::move(r.points),
                        f.closed(),
                        {{"kappa1", f.kappa1(u)}, {"kappa2", f.kappa2(u)}},
                        {{"N1", r.frame.n1}, {"N2", r.frame.n2}}});
    }
    return curves;
  }

 private:
  struct Columns {
    DiagnosticId length, kappa_max, closure;
    std::vector<DiagnosticId> impulse;  // closed filaments: x, y, z
  };
  double c_ = 1.0;
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<space::FilamentSet> set_;
  std::vector<Columns> columns_;
};

}  // namespace

STRAND_REGISTER_MODEL(BinormalFlow, "X_t = c kappa B, local induction (the README's 3-D example plugin)",
                      strand_binormal_flow_default_toml)
