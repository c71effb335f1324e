// kirchhoff: the twisted elastic rod with damping, body force and self-contact (paper Sec. 4,
// 6.3, 7.5; equations re-derived in ../shared/paper/kirchhoff-derivation.md).
//
//   runner --model kirchhoff --config share/configs/rod.toml      # Fig. 15, the clover
//   runner --model kirchhoff --config share/configs/fig16.toml    # Fig. 16, the plectoneme
//   runner --model kirchhoff --set model.formulation=cartesian-rk4 --set time.scheme=rk4 ...
//
// Two formulations of one closed inextensible rod (intrinsic.hpp, cartesian.hpp):
//   intrinsic (default): kappa1, kappa2, omega, U, V, lambda3 fields, L, anchor, W-bar; the
//     stiff bending and twist waves implicit per Fourier mode, dispersive: schemes that
//     amplify on the imaginary axis (SBDF3/4) are refused.
//   cartesian-rk4: X, X_t, the material normal N1 and the spin evolved directly with
//     explicit RK4 (the independent reference; dt ~ h^2 by the bending waves).
// Initial state: the centreline from [curve] (or one [[filament]]), at rest, with the material
// frame whose twist density is [model] omega (a formula in a); with [model] link, omega is
// scaled so that Tw + Wr = link; without, Tw + Wr must be an integer (the frame must close).
#include "strand/plugin/model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>
#include <vector>

#include "cartesian.hpp"
#include "intrinsic.hpp"
#include "strand/forces/body_force.hpp"
#include "strand/forces/contact.hpp"
#include "strand/forces/damping.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/io/formula.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/time/scheme.hpp"

namespace strand::kirchhoff {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
}

class Kirchhoff final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    space::FilamentSet::declare(spec);
    // ars222: L-stable and imaginary-axis stable, as the rod's dispersive, undamped bending
    // waves need (refuse_scheme); the kernel's sbdf4 is refused.
    spec.set_default("time.scheme", std::string("ars222"));
    spec.add("model.formulation", ValueType::string, std::string("intrinsic"),
             "intrinsic (kappa1-kappa2-omega-L with U, V, lambda3, W-bar; implicit bending and twist waves) or "
             "cartesian-rk4 (X, X_t, N1 and the spin evolved directly with explicit RK4; needs time.scheme = \"rk4\")")
        .one_of({"intrinsic", "cartesian-rk4"});
    spec.add("model.gamma", ValueType::real, 1.0,
             "twist-to-bend ratio Gamma of M = kappa B / Gamma + omega T (bending stiffness 1/Gamma, twist 1)")
        .greater_than(0.0);
    spec.add("model.omega", ValueType::string, std::string("0"),
             "initial twist density omega(a) of the material frame, a formula in the curve's parameter a");
    spec.add("model.link", ValueType::real, std::nullopt,
             "if given, omega is scaled so that Tw + Wr equals this link number, an integer (otherwise Tw + Wr of "
             "omega must be one, or the material frame does not close)")
        .may_be_absent();
    forces_.declare(spec);
    spec.add("run.link_jump", ValueType::real, 0.5,
             "stop (the rod passed through itself) when Tw + Wr moves this far from its initial value")
        .greater_than(0.0);
  }

  void configure(const Config& config, const SpectralGrid& grid) override {
    grid_ = std::make_unique<SpectralGrid>(grid);
    p_.gamma = config.real("model.gamma");
    forces_.configure(config);
    p_.eta1 = damping_.translational();
    p_.eta2 = damping_.rotational();
    p_.body_force = body_force_.force();
    cartesian_ = config.string("model.formulation") == "cartesian-rk4";
    if (cartesian_)
      formulation_ = std::make_unique<CartesianRod>(grid, p_);
    else
      formulation_ = std::make_unique<IntrinsicRod>(grid, p_);
    set_ = std::make_unique<space::FilamentSet>(config, grid, formulation_->fields());
    formulation_->bind(*set_);
    initial_curve_ = equal_arclength((*set_)[0].formula(), grid.size());
    initial_length_ = initial_curve_->length;
    if (set_->size() != 1)
      config.fail("filament.2.x", fmt::format("kirchhoff evolves one rod; {} [[filament]] tables given", set_->size()));
    if (!(*set_)[0].closed())
      config.fail(config.count("filament") ? "filament.1.shift" : "curve.shift",
                  "the rod must be closed (an open, periodic rod has no defined link number): remove shift");
    omega_ = std::make_unique<Formula>(config, "model.omega");
    if (config.has("model.link")) {
      link_target_ = config.real("model.link");
      if (*link_target_ != std::round(*link_target_))
        config.fail("model.link",
                    "must be an integer: the material frame of a closed rod closes only when Tw + Wr is one");
    }
    config_source_ = config.where("model.omega");
    twist_source_ = config.has("model.link")
                        ? fmt::format("{}: model.link = {:g}", config.where("model.link"), *link_target_)
                        : fmt::format("{}: model.omega", config_source_);
    link_jump_ = config.real("run.link_jump");
  }

  SchemeRequirement scheme_requirement() const override {
    return cartesian_ ? SchemeRequirement::explicit_only : SchemeRequirement::imex;
  }

  std::optional<std::string> refuse_scheme(const ImexScheme& scheme, double dt,
                                           const SpectralGrid& grid) const override {
    if (scheme.explicit_rk()) return std::nullopt;
    // Bending waves: eigenvalues +- i q^2 / sqrt(Gamma), q = 2 pi k / L, L from the initial curve.
    const double q = grid.wavenumber(grid.size() / 2 - 1) * grid.period() / initial_length_;
    const double y = dt * q * q / std::sqrt(p_.gamma);
    if (!scheme.imaginary_axis_stable)
      return fmt::format(
          "{} amplifies on part of the imaginary axis and the rod's bending waves are dispersive (+- i q^2 / "
          "sqrt(Gamma)): at dt = {:g} the modes span y = dt q^2 / sqrt(Gamma) up to {:.3g}, through the band where it "
          "grows (SBDF3: y < 1.94, SBDF4: y < 4.71); use ars222, ark324 or ark436",
          scheme.name, dt, y);
    // A Crank-Nicolson implicit part leaves the stiff modes undamped, alternating in sign from
    // step to step, and the explicit remainder extrapolated from such alternating levels
    // amplifies them. The twist couplings are in the stiff block (intrinsic.hpp), so cnab2 now
    // keeps a steady twisted ring (N = 64, Tw = 1, to t = 3 at dt = 0.01 and 0.001); what is left
    // explicit, the curvature couplings (omega_t ~ kappa2 U_s + kappa1 V_s, ...), grows once the
    // rod writhes: measured on Fig. 15 at the paper's dt, cnab2 blows up at t = 1.3, cnlf at
    // t = 0.59 (share/report/kirchhoff). SBDF's and the L-stable ARK pairs' implicit parts damp
    // the stiff limit.
    if (!scheme.stiff_decay)
      return fmt::format(
          "{} has a Crank-Nicolson implicit part that leaves the rod's stiff bending and twist waves undamped "
          "(y up to {:.3g} at dt = {:g}); their coupling through the explicit curvature terms grows once the rod "
          "writhes (on Fig. 15 at the paper's dt cnab2 blows up at t = 1.3, cnlf at t = 0.59); use ars222, ark324 or "
          "ark436",
          scheme.name, y, dt);
    return std::nullopt;
  }

  std::shared_ptr<const StateLayout> layout() const override { return set_->layout(); }

  State initial_state() override {
    // The formulations write every slot; the curve is reparametrised once, here.
    State u(set_->layout(), grid_->size());
    u.data.setZero();
    const space::Filament& f = (*set_)[0];
    const EqualArclengthCurve c =
        initial_curve_ ? std::move(*initial_curve_) : equal_arclength(f.formula(), grid_->size());
    initial_curve_.reset();
    space::Intrinsic in = material_frame(c);
    formulation_->initialise(*grid_, f, in, c.points, u);
    stiff_twist_ = cartesian_ ? 0.0 : f.omega(u).mean();
    return u;
  }

  void rhs(double, const State& u, State& dudt) override {
    const space::Filament& f = (*set_)[0];
    if (!body_force_.active() && !contact_.active()) {
      formulation_->rhs(*grid_, f, u, nullptr, dudt);
      return;
    }
    const double ds = length_of(u) / grid_->size();
    const ExternalForce force = [&](const Eigen::Matrix3Xd& points) {
      Eigen::Matrix3Xd g = Eigen::Matrix3Xd::Zero(3, points.cols());
      body_force_.add(g);
      if (contact_.active()) g += contact_.force(points, ds);
      return g;
    };
    formulation_->rhs(*grid_, f, u, &force, dudt);
  }

  std::vector<StiffBlock> stiff_blocks() const override { return formulation_->stiff_blocks((*set_)[0]); }
  // The length (never changing, for the inextensible intrinsic rod) and the twist the blocks are
  // linearised about (refresh_stiff_twist).
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override {
    parameters.insert(parameters.end(), {length_of(predicted), stiff_twist_});
  }
  // Odd derivatives applied twice drop the Nyquist mode (the kernel leaves it out of the symbol).
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    formulation_->stiff_symbol(block, (*set_)[0].wavenumber(*grid_, k, p[0]), p[1], a);
  }
  void project(State& u) override {
    formulation_->project(*grid_, (*set_)[0], u);
    refresh_stiff_twist(u);
  }
  // The stiff blocks are linearised about the mean twist of a step's result (rod.hpp), so the
  // split is the same in every stage of a step. It follows the rod once the mean has moved by
  // 1e-2 (1 + |twist|): the twist coupling left explicit, 2 |mean - twist| q, stays about 1% of
  // the coupling itself, and the symbols are tabulated tens of times in a run, not every step.
  void refresh_stiff_twist(const State& u) {
    if (cartesian_) return;
    const double mean = (*set_)[0].omega(u).mean();
    if (std::abs(mean - stiff_twist_) > 1e-2 * (1.0 + std::abs(stiff_twist_))) stiff_twist_ = mean;
  }

  void save_state(CheckpointWriter& out) const override {
    out.put("stiff_twist", stiff_twist_);
    formulation_->save_state(out);
    forces_.save_state(out);
  }
  void load_state(CheckpointReader& in) override {
    stiff_twist_ = in.get_real("stiff_twist");
    formulation_->load_state(in);
    forces_.load_state(in);
  }

  void declare_diagnostics(DiagnosticTable& table) override {
    // Without damping, body force or contact the energy is conserved: an invariant.
    const bool conservative = !forces_.any_active();
    Columns& c = columns_;
    c.length = table.add(Diagnostic("L", Role::accuracy).means("length of the rod", "length"));
    c.kappa_max = table.add(Diagnostic("kappa_max", Role::accuracy, "kappa").means("largest curvature", "1/length"));
    c.kappa_min = table.add(Diagnostic("kappa_min", Role::info, "kappa").means("least curvature", "1/length"));
    c.twist = table.add(Diagnostic("twist").means("Tw, the total twist (1/2 pi) int omega ds"));
    c.writhe = table.add(Diagnostic("writhe").means("Wr, the writhe of the centre line"));
    // A self-crossing changes Tw + Wr by an integer: watched every 50 steps (0.0625 at Fig. 15's
    // dt; one measurement costs about three steps, a reconstruction and the O(N^2) writhe), so the
    // run stops at the same step whatever the output cadence.
    c.link = table.add(Diagnostic("link", Role::invariant)
                           .means("Tw + Wr, the link number (an integer, conserved until the rod crosses itself)")
                           .watched(rod_watch)
                           .must_not_jump(link_jump_,
                                          "the rod passed through itself; strengthen the contact ([contact]) or "
                                          "reduce time.dt (run.link_jump sets the limit)"));
    c.energy = table.add(Diagnostic("energy", conservative ? Role::invariant : Role::info)
                             .means("kinetic + bending + twisting + contact energy"));
    c.kinetic = table.add(Diagnostic("kinetic").means("(1/2) int |X_t|^2 + lambda3^2 ds"));
    c.bending = table.add(Diagnostic("bending").means("(1/2 Gamma) int kappa^2 ds"));
    c.twisting = table.add(Diagnostic("twisting").means("(1/2) int omega^2 ds"));
    forces_.declare_diagnostics(table);  // dissipation; contact_energy, contact_distance
    if (!cartesian_)
      c.closure = table.add(
          Diagnostic("closure", Role::closure).means("how far the frame fails to close the rod").watched(rod_watch));
  }

  void measure(double, const State& u, Measurement& m) override {
    const Columns& c = columns_;
    const Rod rod = formulation_->rod(*grid_, (*set_)[0], u);
    if (!cartesian_) m.set(c.closure, rod.closure);
    const double tw = twist(rod), wr = space::writhe(*grid_, rod.points);
    m.set(c.link, tw + wr);
    if (!m.wanted(c.length)) return;  // a watched step: closure and link only
    const Field kappa = (rod.kappa1.square() + rod.kappa2.square()).sqrt();
    const double ds = rod.length / grid_->size();
    const double kinetic = 0.5 * ds * (rod.velocity.colwise().squaredNorm().sum() + rod.lambda3.square().sum());
    const double bending = 0.5 * ds * kappa.square().sum() / p_.gamma;
    const double twisting = 0.5 * ds * rod.omega.square().sum();
    const double contact_energy = contact_.measure(rod.points, ds, m);
    m.set(c.length, rod.length);
    m.set(c.kappa_max, kappa.maxCoeff());
    m.set(c.kappa_min, kappa.minCoeff());
    m.set(c.twist, tw);
    m.set(c.writhe, wr);
    m.set(c.energy, kinetic + bending + twisting + contact_energy);
    m.set(c.kinetic, kinetic);
    m.set(c.bending, bending);
    m.set(c.twisting, twisting);
    // The rate at which the damping takes energy: dE/dt = -dissipation + int g . X_t ds.
    damping_.measure(rod.velocity, rod.lambda3, ds, m);
  }

  std::vector<CurveGeometry> geometry(const State& u) override {
    const Rod rod = formulation_->rod(*grid_, (*set_)[0], u);
    CurveGeometry g;
    g.name = "rod";
    g.points = rod.points;
    g.closed = true;
    g.point_data = {{"alpha", grid_->nodes()}, {"kappa", (rod.kappa1.square() + rod.kappa2.square()).sqrt()},
                    {"kappa1", rod.kappa1},    {"kappa2", rod.kappa2},
                    {"omega", rod.omega},      {"lambda3", rod.lambda3}};
    g.vector_data = {{"N1", rod.frame.n1}, {"N2", rod.frame.n2}, {"velocity", rod.velocity}};
    return {g};
  }

 private:
  static double twist(const Rod& rod) { return rod.omega.mean() * rod.length / two_pi; }
  // L: the frame's scalar (intrinsic) or the measured material length (Cartesian state "L").
  double length_of(const State& u) const {
    const space::Filament& f = (*set_)[0];
    return cartesian_ ? f.scalar(u, static_cast<const CartesianRod&>(*formulation_).length()) : f.length(u);
  }

  // The material frame with twist density omega(a): the constant-twist frame of the centreline
  // (twist w0, space::intrinsic) rotated about T by phi, phi_s = omega - w0, phi(0) = 0, so
  // kappa1 + i kappa2 -> e^{i phi} (kappa1 + i kappa2). phi closes (mod 2 pi) iff
  // (1/2 pi) int (omega - w0) ds is an integer, i.e. iff Tw + Wr is.
  space::Intrinsic material_frame(const EqualArclengthCurve& c) const {
    space::Intrinsic in = space::intrinsic(*grid_, c);
    const double length = in.length, s_alpha = length / grid_->period();
    Field omega = (*omega_)(c.parameter);
    const double w0 = in.omega.mean();
    const double wr = space::writhe(*grid_, c.points);
    if (link_target_) {
      const double tw = omega.mean() * length / two_pi;
      const double want = *link_target_ - wr;
      if (tw != 0.0)
        omega *= want / tw;
      else
        omega += want * two_pi / length;
    }
    // The frame turns Tw times along the rod; N points resolve that only with at least 4 a turn
    // (a link of 1e6 on 256 points was a 2.8 GB blow-up, not an answer).
    const double twist = omega.mean() * length / two_pi;
    if (!(std::abs(twist) <= grid_->size() / 4.0))
      throw InputError(
          fmt::format("{}: the material frame turns Tw = {:.6g} times along the rod, more than the "
                      "grid.N / 4 = {} turns {} points resolve: raise grid.N or lower the twist",
                      twist_source_, twist, grid_->size() / 4, grid_->size()));
    const double turns = (omega.mean() - w0) * length / two_pi;
    if (std::abs(turns - std::round(turns)) > 1e-6)
      throw InputError(
          fmt::format("{}: model.omega: Tw + Wr = {:.10g} + {:.10g} = {:.10g} is not an integer, so the material frame "
                      "of the closed "
                      "rod does not close; give model.link (omega is then scaled to it) or an omega with that total",
                      config_source_, omega.mean() * length / two_pi, wr, omega.mean() * length / two_pi + wr));
    const Field phi = s_alpha * grid_->integral(omega - w0);
    const Field cs = phi.cos(), sn = phi.sin();
    const Field k1 = in.kappa1 * cs - in.kappa2 * sn, k2 = in.kappa2 * cs + in.kappa1 * sn;
    in.kappa1 = k1;
    in.kappa2 = k2;
    in.omega = omega;
    for (Eigen::Index j = 0; j < in.frame.n1.cols(); ++j) {
      const Eigen::Vector3d n1 = in.frame.n1.col(j), n2 = in.frame.n2.col(j);
      in.frame.n1.col(j) = cs[j] * n1 + sn[j] * n2;
      in.frame.n2.col(j) = cs[j] * n2 - sn[j] * n1;
    }
    return in;
  }

  Parameters p_;
  bool cartesian_ = false;
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<Formulation> formulation_;
  std::unique_ptr<space::FilamentSet> set_;
  std::unique_ptr<Formula> omega_;
  std::optional<double> link_target_;
  std::string config_source_;
  std::string twist_source_;  // "file:line: model.link = 5" (or model.omega): what sets the twist
  // The shared terms the rod uses (strand/forces): their keys, columns and checkpoint sections.
  Forces forces_;
  Damping& damping_ = forces_.use<Damping>();
  BodyForce& body_force_ = forces_.use<BodyForce>();
  ContactTerm& contact_ = forces_.use<ContactTerm>();
  double link_jump_ = 0.5;
  static constexpr int rod_watch = 50;  // steps between measurements of the link and the closure
  double stiff_twist_ = 0.0;            // the twist the stiff blocks are linearised about (refreshed by project)
  double initial_length_ = 1.0;         // of the initial curve (refuse_scheme's estimate of the wavenumbers)
  // configure's reparametrisation of the curve, taken by the first initial_state() (a later one
  // reparametrises again: it is N points of several columns, not kept for the run).
  std::optional<EqualArclengthCurve> initial_curve_;
  struct Columns {
    DiagnosticId length, kappa_max, kappa_min, twist, writhe, link, energy, kinetic, bending, twisting;
    DiagnosticId closure;
  };
  Columns columns_;
};

}  // namespace strand::kirchhoff

STRAND_REGISTER_MODEL(strand::kirchhoff::Kirchhoff,
                      "Kirchhoff elastic rod with twist, damping and self-contact (kappa1-kappa2-omega-L with U, V, "
                      "lambda3; paper Sec. 4, 6.3, 7.5)",
                      strand_kirchhoff_default_toml)
