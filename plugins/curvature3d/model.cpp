// curvature3d: space-curve shortening X_t = kappa N (paper Sec. 3, 7.4), three formulations
// chosen by [model] formulation:
//
//   runner --model curvature3d                                     # fig12, kappa-omega
//   runner --model curvature3d --config share/configs/fig14.toml   # kappa1, kappa2 at t = 1.02
//   runner --model curvature3d --set model.formulation=frenet      # breaks down near t = 1.015
//   runner --model curvature3d --set model.formulation=cartesian-rk4 --set time.scheme=rk4
//          --set time.dt=2e-5 --set time.t_end=1.0    (one command line)
//
// kappa-omega (default): the kappa1-kappa2-omega-L formulation, eqs. (56)-(61) as corrected in
//   NOTES.md, with U = kappa1, V = -kappa2, lambda3 = 0. The kernel's 3-D frame
//   (strand/geometry/frame3d.hpp) supplies W, L_t, the full rates, the anchor motion and the
//   reconstruction. Stiff part: the diffusion kappa_i,ss of kappa1 and kappa2, symbol
//   -(2 pi k / L)^2 per mode below Nyquist (1 x 1 blocks); omega and L are explicit.
// frenet: the kappa-tau-L formulation, eqs. (41)-(43) re-derived from the same kernel
//   kinematics (kappa1 = kappa, kappa2 = 0, omega = tau, U = kappa, V = 0 and the spin
//   lambda3 = (2 tau kappa_s + kappa tau_s) / kappa + tau W that keeps N1 the principal normal):
//     kappa_t = kappa_ss + W kappa_s + kappa (kappa^2 - tau^2)       (the printed (42) has the
//     tau_t   = tau_ss + 2 (tau kappa_s / kappa)_s + W tau_s + 2 kappa^2 tau   sign of the last
//   term wrong). Stiff: kappa_ss, tau_ss. It breaks down where kappa -> 0: the breakdown hook
//   stops the run when kappa reaches zero or the torsion loses resolution (its spectral tail
//   passes 1%), with a message naming the cause (runner exit code 3).
// cartesian-rk4: explicit classical RK4 on the points, X_t = (X_aa - (X_aa . T) T) / |X_a|^2
//   with spectral derivatives and no tangential velocity (the paper's comparison method; the
//   points cluster); requires time.scheme = "rk4".
//
// Every formulation evolves one or more curves: [curve] or one [[filament]] table per curve
// (they do not interact; a test case for the kernel's filament sets). Each formulation is its
// own class below; the kernel's space::FilamentSet owns the slots of every curve.
#include "strand/plugin/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "strand/geometry/curve.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/geometry/frame3d.hpp"
#include "strand/plugin/plugin.hpp"

namespace {

using namespace strand;
using space::Filament;
using space::FilamentSet;

// A curve as the diagnostics and snapshots see it.
struct Shape {
  Eigen::Matrix3Xd points;
  Field kappa;
  double length = 0.0, closure = 0.0;
  space::Frame frame;  // empty for the Cartesian formulation
};

// One way of representing the curves in the state. The model owns the filament set and the
// grid; a formulation states its fields, initial values, rates, stiff part and shape.
class Formulation {
 public:
  virtual ~Formulation() = default;
  virtual space::FilamentFields fields() const { return {}; }
  // Overwrites a filament's variables in the set's initial state (default: keep the set's).
  virtual void initialise(const SpectralGrid&, const Filament&, State&) {}
  virtual void rhs(const SpectralGrid& grid, const Filament& f, const State& u, State& dudt) const = 0;
  // The stiff fields, each a 1 x 1 diffusion block with symbol -(2 pi k / L)^2.
  virtual std::vector<FieldId> diffusive_fields(const Filament&) const { return {}; }
  virtual bool has_closure() const { return true; }
  virtual Shape shape(const SpectralGrid& grid, const Filament& f, const State& u) const {
    const space::Reconstruction rec = f.reconstruct(grid, u);
    const Field k1 = f.kappa1(u), k2 = f.kappa2(u);
    return {rec.points, (k1.square() + k2.square()).sqrt(), f.length(u), rec.closure, rec.frame};
  }
  virtual void point_data(const Filament&, const State&, CurveGeometry&) const {}
  virtual std::optional<std::string> breakdown(const SpectralGrid&, const Filament&, const State&) const {
    return std::nullopt;
  }
  virtual void save_state(CheckpointWriter&) const {}
  virtual void load_state(CheckpointReader&) {}
};

// kappa1-kappa2-omega-L with U = kappa1, V = -kappa2, lambda3 = 0 (X_t = kappa N).
class KappaOmega final : public Formulation {
 public:
  void rhs(const SpectralGrid& grid, const Filament& f, const State& u, State& dudt) const override {
    const Field k1 = f.kappa1(u), k2 = f.kappa2(u);
    const Field zero = Field::Zero(grid.size());
    f.store(space::kinematics(grid, k1, k2, f.omega(u), f.length(u), k1, -k2, zero, f.anchor(u)), dudt);
  }
  std::vector<FieldId> diffusive_fields(const Filament& f) const override { return {f.kappa1_id(), f.kappa2_id()}; }
  void point_data(const Filament& f, const State& u, CurveGeometry& g) const override {
    g.point_data.emplace_back("kappa1", f.kappa1(u));
    g.point_data.emplace_back("kappa2", f.kappa2(u));
    g.point_data.emplace_back("omega", f.omega(u));
  }
};

// kappa-tau-L (eqs. (41)-(43) re-derived): kappa1 = kappa, kappa2 = 0, omega = tau, U = kappa,
// V = 0 and the spin lambda3 that keeps N1 the principal normal.
class Frenet final : public Formulation {
 public:
  explicit Frenet(double tail_limit) : tail_limit_(tail_limit) {}
  space::FilamentFields fields() const override {
    space::FilamentFields f;
    f.kappa1 = "kappa", f.kappa2 = "", f.omega = "tau";
    return f;
  }

  void initialise(const SpectralGrid& grid, const Filament& f, State& u) override {
    // kappa = |X_a x X_aa| / |X_a|^3, tau = X_a . (X_aa x X_aaa) / |X_a x X_aa|^2 from the
    // formula's exact derivatives; the anchor frame is the Frenet frame at alpha = 0.
    const EqualArclengthCurve c = equal_arclength(f.formula(), grid.size());
    auto kappa = u[f.kappa1_id()];
    auto tau = u[f.omega_id()];
    for (int j = 0; j < grid.size(); ++j) {
      const Eigen::Vector3d d1 = c.derivatives[0].col(j), d2 = c.derivatives[1].col(j), d3 = c.derivatives[2].col(j);
      const Eigen::Vector3d b = d1.cross(d2);
      if (b.norm() < 1e-12 * std::pow(d1.norm(), 3))
        throw InputError(
            fmt::format("frenet: the initial curve {} has zero curvature at a = {:.6g}, where the Frenet frame is "
                        "undefined; use model.formulation = \"kappa-omega\"",
                        f.key("x"), c.parameter[j]));
      kappa[j] = b.norm() / std::pow(d1.norm(), 3);
      tau[j] = d1.dot(d2.cross(d3)) / b.squaredNorm();
    }
    space::Anchor a;
    a.x = c.points.col(0);
    const Eigen::Vector3d d10 = c.derivatives[0].col(0), d20 = c.derivatives[1].col(0);
    const Eigen::Vector3d t = d10.normalized();
    const Eigen::Vector3d bn = d10.cross(d20).normalized();
    a.frame.col(0) = t;
    a.frame.col(1) = bn.cross(t);
    a.frame.col(2) = bn;
    f.write_anchor(a, u);
    u[f.length_id()] = c.length;
    initial_tau_tail_.resize(static_cast<std::size_t>(f.index()) + 1, 0.0);
    initial_tau_tail_[static_cast<std::size_t>(f.index())] = tail_fraction(grid.forward(f.omega(u)));
  }

  void rhs(const SpectralGrid& grid, const Filament& f, const State& u, State& dudt) const override {
    const Field kappa = f.kappa1(u), tau = f.omega(u), zero = Field::Zero(grid.size());
    const double length = f.length(u), s_alpha = length / grid.period();
    const Field w = s_alpha * grid.antiderivative(kappa * kappa);
    const Field lambda3 =
        (2.0 * tau * grid.derivative(kappa) + kappa * grid.derivative(tau)) / (s_alpha * kappa) + tau * w;
    f.store(space::kinematics(grid, kappa, zero, tau, length, kappa, zero, lambda3, f.anchor(u)), dudt);
  }
  std::vector<FieldId> diffusive_fields(const Filament& f) const override { return {f.kappa1_id(), f.omega_id()}; }
  void point_data(const Filament& f, const State& u, CurveGeometry& g) const override {
    g.point_data.emplace_back("tau", f.omega(u));
  }

  std::optional<std::string> breakdown(const SpectralGrid& grid, const Filament& f, const State& u) const override {
    const Field kappa = f.kappa1(u);
    Eigen::Index j = 0;
    const double kmin = kappa.minCoeff(&j);
    const double alpha = grid.nodes()[j];
    const std::string which = f.suffix().empty() ? "" : " of " + f.name();
    if (!(kmin > 0.0))
      return fmt::format(
          "frenet: the curvature{} reached zero (kappa = {:.3g} at alpha = {:.4g}); the Frenet frame and "
          "the torsion are undefined there (paper Sec. 7.4) -- use model.formulation = \"kappa-omega\"",
          which, kmin, alpha);
    // Near a point where kappa -> 0 the torsion develops the 2 (tau kappa_s / kappa)_s
    // singularity and loses resolution before anything is non-finite: stop when tau's spectral
    // tail exceeds model.frenet_tail_limit (1%) of its amplitude (the kernel's generic limit is
    // 5% on every field). For the fig12 curve at N = 256 the exact torsion, computed from the
    // kappa-omega solution, passes 1% at t = 0.999: the stop is where tau stops being
    // representable on the grid, not an artefact of the Frenet scheme.
    const double tail = tail_fraction(grid.forward(f.omega(u)));
    if (tail > std::max(tail_limit_, 2.0 * initial_tau_tail_.at(static_cast<std::size_t>(f.index()))))
      return fmt::format(
          "frenet: the torsion{} is no longer resolved (spectral tail {:.3g}) because the curvature is "
          "nearly zero (min kappa = {:.3g} at alpha = {:.4g}): the Frenet formulation cannot pass a point "
          "of vanishing curvature (paper Sec. 7.4) -- use model.formulation = \"kappa-omega\"",
          which, tail, kmin, alpha);
    return std::nullopt;
  }

  // The torsion's initial tail is the breakdown test's baseline: a restart must keep it.
  void save_state(CheckpointWriter& out) const override { out.put("initial_tau_tail", initial_tau_tail_); }
  void load_state(CheckpointReader& in) override {
    const Eigen::ArrayXd tail = in.get_reals("initial_tau_tail");
    initial_tau_tail_.assign(tail.begin(), tail.end());
  }

 private:
  double tail_limit_;
  std::vector<double> initial_tau_tail_;  // per filament
};

// Explicit RK4 on the points: X_t = kappa N (+ W T with the arclength tangential velocity).
class Cartesian final : public Formulation {
 public:
  explicit Cartesian(bool arclength) : arclength_(arclength) {}
  space::FilamentFields fields() const override {
    space::FilamentFields f;
    f.kind = space::FilamentFields::Kind::cartesian;
    return f;
  }
  bool has_closure() const override { return false; }

  void rhs(const SpectralGrid& grid, const Filament& f, const State& u, State& dudt) const override {
    const int n = grid.size();
    const Eigen::Matrix3Xd x = f.points(grid, u);
    const Eigen::MatrixXd xa = curve_derivative(grid, x, f.shift(), 1), xaa = curve_derivative(grid, x, f.shift(), 2);
    Eigen::Matrix3Xd v(3, n);
    Field k2s(n);
    for (int j = 0; j < n; ++j) {
      const double s2 = xa.col(j).squaredNorm();
      v.col(j) = (xaa.col(j) - xaa.col(j).dot(xa.col(j)) / s2 * xa.col(j)) / s2;  // kappa N = X_ss
      k2s[j] = v.col(j).squaredNorm() * std::sqrt(s2);
    }
    if (arclength_) {
      const Field w = grid.antiderivative(k2s);
      for (int j = 0; j < n; ++j) v.col(j) += w[j] * xa.col(j).normalized();
    }
    for (int d = 0; d < 3; ++d) dudt[f.point_id(d)] = v.row(d).transpose().array();
  }

  Shape shape(const SpectralGrid& grid, const Filament& f, const State& u) const override {
    Shape s;
    s.points = f.points(grid, u);
    const Eigen::MatrixXd d1 = curve_derivative(grid, s.points, f.shift(), 1);
    const Eigen::MatrixXd d2 = curve_derivative(grid, s.points, f.shift(), 2);
    s.kappa.resize(grid.size());
    for (int j = 0; j < grid.size(); ++j) {
      const Eigen::Vector3d a = d1.col(j), b = d2.col(j);
      s.kappa[j] = a.cross(b).norm() / std::pow(a.norm(), 3);
    }
    s.length = curve_length(grid, s.points, f.shift());
    return s;
  }

 private:
  bool arclength_;
};

class Curvature3d final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    FilamentSet::declare(spec);
    spec.set_default("time.scheme", std::string("sbdf4"));  // the paper's (Sec. 3)
    spec.add("model.formulation", ValueType::string, std::string("kappa-omega"),
             "kappa-omega (kappa1-kappa2-omega-L, implicit diffusion), frenet (kappa-tau-L, eqs. (41)-(43)), or "
             "cartesian-rk4 (explicit RK4 on the points; needs time.scheme = \"rk4\")")
        .one_of({"kappa-omega", "frenet", "cartesian-rk4"});
    spec.add("model.tangential", ValueType::string, std::string("none"),
             "cartesian-rk4 only: none (X_t = kappa N, the paper's method; the points cluster) or arclength (adds "
             "W T with W_alpha = kappa^2 |X_alpha| - <kappa^2 |X_alpha|>, which keeps equal arclength; same shape)")
        .one_of({"none", "arclength"});
    spec.add("model.frenet_tail_limit", ValueType::real, 0.01,
             "frenet only: stop when the torsion's spectral tail (modes above 3N/8) exceeds this fraction of its "
             "amplitude (or twice its initial value); the kernel's run.tail_limit still applies to every field")
        .greater_than(0.0);
  }

  void configure(const Config& config, const SpectralGrid& grid) override {
    grid_ = std::make_unique<SpectralGrid>(grid);
    const std::string name = config.string("model.formulation");
    cartesian_ = name == "cartesian-rk4";
    if (cartesian_)
      formulation_ = std::make_unique<Cartesian>(config.string("model.tangential") == "arclength");
    else if (name == "frenet")
      formulation_ = std::make_unique<Frenet>(config.real("model.frenet_tail_limit"));
    else
      formulation_ = std::make_unique<KappaOmega>();
    set_ = std::make_unique<FilamentSet>(config, grid, formulation_->fields());
    blocks_per_filament_ = formulation_->diffusive_fields((*set_)[0]).size();
  }

  SchemeRequirement scheme_requirement() const override {
    return cartesian_ ? SchemeRequirement::explicit_only : SchemeRequirement::imex;
  }

  std::shared_ptr<const StateLayout> layout() const override { return set_->layout(); }

  State initial_state() override {
    State u = set_->initial_state(*grid_);
    for (const Filament& f : *set_) formulation_->initialise(*grid_, f, u);
    return u;
  }

  void rhs(double, const State& u, State& dudt) override {
    for (const Filament& f : *set_) formulation_->rhs(*grid_, f, u, dudt);
  }

  // Blocks filament-major: filament i's stiff fields are blocks i m .. i m + m - 1.
  std::vector<StiffBlock> stiff_blocks() const override {
    std::vector<StiffBlock> blocks;
    for (const Filament& f : *set_)
      for (const FieldId field : formulation_->diffusive_fields(f)) blocks.push_back({{field}});
    return blocks;
  }
  // Each filament's L (its blocks' wavenumbers 2 pi k / L_i).
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override {
    for (const Filament& f : *set_) parameters.push_back(f.length(predicted));
  }
  // kinematics forms kappa_ss as d_s of d_s, which drops the Nyquist mode (the kernel leaves it
  // out: StiffBlock::keeps_nyquist).
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& lengths, StiffMatrix& a) const override {
    const std::size_t i = block / blocks_per_filament_;
    const double q = (*set_)[i].wavenumber(*grid_, k, lengths[i]);  // 2 pi k / L_i
    a(0, 0) = -q * q;
  }

  void project(State& u) override { set_->project(u); }

  std::optional<std::string> breakdown(const State& u) const override {
    for (const Filament& f : *set_)
      if (auto why = formulation_->breakdown(*grid_, f, u)) return why;
    return std::nullopt;
  }

  void save_state(CheckpointWriter& out) const override { formulation_->save_state(out); }
  void load_state(CheckpointReader& in) override { formulation_->load_state(in); }

  void declare_diagnostics(DiagnosticTable& table) override {
    columns_.clear();
    for (const Filament& f : *set_) {
      Columns c;
      c.length = table.add(f.column(Diagnostic("L", Role::accuracy).means("length of the curve", "length")));
      c.kappa_max =
          table.add(f.column(Diagnostic("kappa_max", Role::accuracy, "kappa").means("largest curvature", "1/length")));
      c.kappa_min =
          table.add(f.column(Diagnostic("kappa_min", Role::info, "kappa").means("least curvature", "1/length")));
      if (formulation_->has_closure())
        // Watched every 10 steps: the reconstruction (Magnus sub-cells) costs more than a
        // right-hand side; every step made table74's runs 40 % slower.
        c.closure = table.add(f.column(Diagnostic("closure", Role::closure)
                                           .means("how far the intrinsic variables fail to close the curve")
                                           .watched(10)));
      if (f.closed()) c.writhe = table.add(f.column(Diagnostic("writhe").means("writhe of the closed curve")));
      columns_.push_back(c);
    }
  }

  void measure(double, const State& u, Measurement& m) override {
    for (const Filament& f : *set_) {
      const Columns& c = columns_[static_cast<std::size_t>(f.index())];
      const Shape s = formulation_->shape(*grid_, f, u);
      if (formulation_->has_closure()) m.set(c.closure, s.closure);
      if (!m.wanted(c.length)) continue;  // a watched step: only the closure
      m.set(c.length, s.length);
      m.set(c.kappa_max, s.kappa.maxCoeff());
      m.set(c.kappa_min, s.kappa.minCoeff());
      if (f.closed()) m.set(c.writhe, space::writhe(*grid_, s.points));
    }
  }

  std::vector<CurveGeometry> geometry(const State& u) override {
    std::vector<CurveGeometry> curves;
    for (const Filament& f : *set_) {
      Shape s = formulation_->shape(*grid_, f, u);
      CurveGeometry g;
      g.name = f.name();
      g.points = std::move(s.points);
      g.closed = f.closed();
      g.point_data = {{"alpha", grid_->nodes()}, {"kappa", s.kappa}};
      formulation_->point_data(f, u, g);
      if (s.frame.n1.cols() > 0) g.vector_data = {{"N1", s.frame.n1}, {"N2", s.frame.n2}};
      curves.push_back(std::move(g));
    }
    return curves;
  }

 private:
  std::unique_ptr<SpectralGrid> grid_;
  bool cartesian_ = false;
  std::unique_ptr<Formulation> formulation_;
  std::unique_ptr<FilamentSet> set_;
  std::size_t blocks_per_filament_ = 0;
  struct Columns {
    DiagnosticId length, kappa_max, kappa_min, closure, writhe;
  };
  std::vector<Columns> columns_;  // per filament
};

}  // namespace

STRAND_REGISTER_MODEL(Curvature3d, "space-curve shortening X_t = kappa N (kappa1-kappa2-omega-L, paper Sec. 3, 7.4)",
                      strand_curvature3d_default_toml)
