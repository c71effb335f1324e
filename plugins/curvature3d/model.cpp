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
//   (strand/frame3d.hpp) supplies W, L_t, the full rates, the anchor motion and the
//   reconstruction. Stiff part: the diffusion kappa_i,ss of kappa1 and kappa2, symbol
//   -(2 pi k / L)^2 per mode (1 x 1 blocks); omega and L are explicit.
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
#include "strand/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "strand/curve.hpp"
#include "strand/frame3d.hpp"
#include "strand/plugin.hpp"

namespace {

using namespace strand;

enum class Formulation { kappa_omega, frenet, cartesian };

class Curvature3d final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    declare_curve_keys(spec, 3);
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
             "amplitude (or twice its initial value); the kernel's run.tail_limit still applies to every field");
  }

  void configure(const Config& config, const SpectralGrid& grid) override {
    grid_ = std::make_unique<SpectralGrid>(grid);
    curve_ = std::make_unique<CurveFormula>(read_curve(config, 3));
    shift_ = curve_->shift;
    if (std::abs(curve_->period - grid.period()) > 0.0) config.fail("curve.period", "must equal the grid period");
    const std::string f = config.string("model.formulation");
    formulation_ = f == "frenet"          ? Formulation::frenet
                   : f == "cartesian-rk4" ? Formulation::cartesian
                                          : Formulation::kappa_omega;
    arclength_ = config.string("model.tangential") == "arclength";
    frenet_tail_limit_ = config.real("model.frenet_tail_limit");
    if (!(frenet_tail_limit_ > 0.0)) config.fail("model.frenet_tail_limit", "must be > 0");
    const std::string scheme = config.string("time.scheme");
    if (formulation_ == Formulation::cartesian && scheme != "rk4")
      config.fail("time.scheme",
                  fmt::format("model.formulation = \"cartesian-rk4\" is the explicit Runge-Kutta method on "
                              "the points: set time.scheme = \"rk4\" (got \"{}\")",
                              scheme));
    if (formulation_ != Formulation::cartesian && scheme == "rk4")
      config.fail("time.scheme", fmt::format("model.formulation = \"{}\" is an IMEX formulation: choose an IMEX scheme "
                                             "such as \"sbdf4\" (\"rk4\" is for cartesian-rk4)",
                                             f));
    switch (formulation_) {
      case Formulation::kappa_omega:
        layout_ = std::make_shared<StateLayout>(StateLayout{space::curve_field_names(), space::curve_scalar_names()});
        break;
      case Formulation::frenet:
        layout_ = std::make_shared<StateLayout>(StateLayout{{"kappa", "tau"}, space::curve_scalar_names()});
        break;
      case Formulation::cartesian:
        layout_ = std::make_shared<StateLayout>(StateLayout{{"x", "y", "z"}, {}});
        break;
    }
  }

  std::shared_ptr<const StateLayout> layout() const override { return layout_; }

  State initial_state() override {
    const int n = grid_->size();
    const EqualArclengthCurve c = equal_arclength(*curve_, n);
    State u(layout_, n);
    if (formulation_ == Formulation::cartesian) {
      const Eigen::MatrixXd y = periodic_part(c.points, shift_);
      for (int d = 0; d < 3; ++d) u.field(d) = y.row(d).transpose().array();
      return u;
    }
    if (formulation_ == Formulation::kappa_omega) {
      const space::Intrinsic in = space::intrinsic(*grid_, c);
      u.field(0) = in.kappa1;
      u.field(1) = in.kappa2;
      u.field(2) = in.omega;
      u.scalar(0) = in.length;
      space::write_anchor(u, 1, in.anchor);
      return u;
    }
    // Frenet: kappa = |X_a x X_aa| / |X_a|^3, tau = X_a . (X_aa x X_aaa) / |X_a x X_aa|^2 from the
    // formula's exact derivatives; the anchor frame is the Frenet frame at alpha = 0.
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d d1 = c.derivatives[0].col(j), d2 = c.derivatives[1].col(j), d3 = c.derivatives[2].col(j);
      const Eigen::Vector3d b = d1.cross(d2);
      if (b.norm() < 1e-12 * std::pow(d1.norm(), 3))
        throw InputError(
            fmt::format("frenet: the initial curve has zero curvature at a = {:.6g}, where the Frenet "
                        "frame is undefined; use model.formulation = \"kappa-omega\"",
                        c.parameter[j]));
      u.field(0)[j] = b.norm() / std::pow(d1.norm(), 3);
      u.field(1)[j] = d1.dot(d2.cross(d3)) / b.squaredNorm();
    }
    space::Anchor a;
    a.x = c.points.col(0);
    const Eigen::Vector3d d10 = c.derivatives[0].col(0), d20 = c.derivatives[1].col(0);
    const Eigen::Vector3d t = d10.normalized();
    const Eigen::Vector3d bn = d10.cross(d20).normalized();
    a.frame.col(0) = t;
    a.frame.col(1) = bn.cross(t);
    a.frame.col(2) = bn;
    u.scalar(0) = c.length;
    space::write_anchor(u, 1, a);
    initial_tau_tail_ = tail_fraction(grid_->forward(u.field(1)));
    return u;
  }

  void rhs(double, const State& u, State& dudt) override {
    const int n = grid_->size();
    if (formulation_ == Formulation::cartesian) {
      cartesian_rhs(u, dudt);
      return;
    }
    const double length = u.scalar(0);
    const space::Anchor anchor = space::read_anchor(u, 1);
    if (formulation_ == Formulation::kappa_omega) {
      const Field k1 = u.field(0), k2 = u.field(1);
      const space::Rates r = space::kinematics(*grid_, k1, k2, u.field(2), length, k1, -k2, Field::Zero(n), anchor);
      space::store_rates(r, space::CurveSlots{0, 1, 2, 0, 1}, dudt);
      return;
    }
    const Field kappa = u.field(0), tau = u.field(1);
    const double s_alpha = length / grid_->period();
    const Field w = s_alpha * grid_->antiderivative(kappa * kappa);
    const Field lambda3 =
        (2.0 * tau * grid_->derivative(kappa) + kappa * grid_->derivative(tau)) / (s_alpha * kappa) + tau * w;
    const space::Rates r =
        space::kinematics(*grid_, kappa, Field::Zero(n), tau, length, kappa, Field::Zero(n), lambda3, anchor);
    dudt.field(0) = r.kappa1_t;
    dudt.field(1) = r.omega_t;
    dudt.scalar(0) = r.length_t;
    for (int d = 0; d < 3; ++d) {
      dudt.scalar(1 + d) = r.anchor_x_t[d];
      dudt.scalar(4 + d) = r.anchor_frame_t(d, 0);
      dudt.scalar(7 + d) = r.anchor_frame_t(d, 1);
    }
  }

  std::vector<StiffBlock> stiff_blocks() const override {
    if (formulation_ == Formulation::cartesian) return {};
    return {{{0}}, {{1}}};
  }

  void stiff_symbol(std::size_t, int k, const State& u, StiffMatrix& a) const override {
    const double q = grid_->wavenumber(k) * grid_->period() / u.scalar(0);  // 2 pi k / L
    a(0, 0) = -q * q;
  }

  void project(State& u) override {
    if (formulation_ != Formulation::cartesian) space::orthonormalise_anchor(u, 1);
  }

  std::optional<std::string> breakdown(const State& u) const override {
    if (formulation_ != Formulation::frenet) return std::nullopt;
    const Field kappa = u.field(0);
    Eigen::Index j = 0;
    const double kmin = kappa.minCoeff(&j);
    const double alpha = grid_->nodes()[j];
    if (!(kmin > 0.0))
      return fmt::format(
          "frenet: the curvature reached zero (kappa = {:.3g} at alpha = {:.4g}); the Frenet frame and "
          "the torsion are undefined there (paper Sec. 7.4) -- use model.formulation = \"kappa-omega\"",
          kmin, alpha);
    // Near a point where kappa -> 0 the torsion develops the 2 (tau kappa_s / kappa)_s
    // singularity and loses resolution before anything is non-finite: stop when tau's spectral
    // tail exceeds model.frenet_tail_limit (1%) of its amplitude (the kernel's generic limit is
    // 5% on every field). For the fig12 curve at N = 256 the exact torsion, computed from the
    // kappa-omega solution, passes 1% at t = 0.999: the stop is where tau stops being
    // representable on the grid, not an artefact of the Frenet scheme.
    const double tail = tail_fraction(grid_->forward(u.field(1)));
    if (tail > std::max(frenet_tail_limit_, 2.0 * initial_tau_tail_))
      return fmt::format(
          "frenet: the torsion is no longer resolved (spectral tail {:.3g}) because the curvature is "
          "nearly zero (min kappa = {:.3g} at alpha = {:.4g}): the Frenet formulation cannot pass a point "
          "of vanishing curvature (paper Sec. 7.4) -- use model.formulation = \"kappa-omega\"",
          tail, kmin, alpha);
    return std::nullopt;
  }

  std::vector<std::string> diagnostic_names() const override {
    std::vector<std::string> names{"L", "kappa_max", "kappa_min"};
    if (formulation_ != Formulation::cartesian) names.emplace_back("closure");
    if (closed()) names.emplace_back("writhe");
    return names;
  }

  std::vector<double> diagnostics(double, const State& u) override {
    Eigen::Matrix3Xd points;
    Field kappa;
    double length = 0.0, closure = 0.0;
    shape(u, points, kappa, length, closure);
    std::vector<double> d{length, kappa.maxCoeff(), kappa.minCoeff()};
    if (formulation_ != Formulation::cartesian) d.push_back(closure);
    if (closed()) d.push_back(space::writhe(*grid_, points));
    return d;
  }

  std::vector<CurveGeometry> geometry(const State& u) override {
    CurveGeometry g;
    Field kappa;
    double length = 0.0, closure = 0.0;
    Eigen::Matrix3Xd points;
    shape(u, points, kappa, length, closure);
    g.points = points;
    g.closed = closed();
    g.point_data = {{"alpha", grid_->nodes()}, {"kappa", kappa}};
    if (formulation_ == Formulation::kappa_omega) {
      g.point_data.emplace_back("kappa1", u.field(0));
      g.point_data.emplace_back("kappa2", u.field(1));
      g.point_data.emplace_back("omega", u.field(2));
    } else if (formulation_ == Formulation::frenet) {
      g.point_data.emplace_back("tau", u.field(1));
    }
    return {g};
  }

 private:
  bool closed() const { return shift_.norm() == 0.0; }

  Eigen::Matrix3Xd cartesian_points(const State& u) const {
    const int n = grid_->size();
    Eigen::Matrix3Xd x(3, n);
    const Field alpha = grid_->nodes();
    for (int d = 0; d < 3; ++d) x.row(d) = (u.field(d) + shift_[d] * alpha / grid_->period()).matrix().transpose();
    return x;
  }

  void cartesian_rhs(const State& u, State& dudt) const {
    const int n = grid_->size();
    Eigen::Matrix3Xd xa(3, n), xaa(3, n);
    for (int d = 0; d < 3; ++d) {
      Spectrum h = grid_->forward(u.field(d));
      Spectrum h1 = h;
      grid_->differentiate(h1, 1);
      grid_->differentiate(h, 2);
      xa.row(d) = (grid_->inverse(h1) + shift_[d] / grid_->period()).matrix().transpose();
      xaa.row(d) = grid_->inverse(h).matrix().transpose();
    }
    Eigen::Matrix3Xd v(3, n);
    Field k2s(n);
    for (int j = 0; j < n; ++j) {
      const double s2 = xa.col(j).squaredNorm();
      v.col(j) = (xaa.col(j) - xaa.col(j).dot(xa.col(j)) / s2 * xa.col(j)) / s2;  // kappa N = X_ss
      k2s[j] = v.col(j).squaredNorm() * std::sqrt(s2);
    }
    if (arclength_) {
      const Field w = grid_->antiderivative(k2s);
      for (int j = 0; j < n; ++j) v.col(j) += w[j] * xa.col(j).normalized();
    }
    for (int d = 0; d < 3; ++d) dudt.field(d) = v.row(d).transpose().array();
  }

  void shape(const State& u, Eigen::Matrix3Xd& points, Field& kappa, double& length, double& closure) const {
    if (formulation_ == Formulation::cartesian) {
      points = cartesian_points(u);
      const Eigen::MatrixXd d1 = curve_derivative(*grid_, points, shift_, 1);
      const Eigen::MatrixXd d2 = curve_derivative(*grid_, points, shift_, 2);
      kappa.resize(points.cols());
      for (Eigen::Index j = 0; j < points.cols(); ++j) {
        const Eigen::Vector3d a = d1.col(j), b = d2.col(j);
        kappa[j] = a.cross(b).norm() / std::pow(a.norm(), 3);
      }
      length = curve_length(*grid_, points, shift_);
      closure = 0.0;
      return;
    }
    length = u.scalar(0);
    const int n = grid_->size();
    const Field k1 = u.field(0);
    const Field k2 = formulation_ == Formulation::kappa_omega ? Field(u.field(1)) : Field::Zero(n);
    const Field w = formulation_ == Formulation::kappa_omega ? Field(u.field(2)) : Field(u.field(1));
    const space::Reconstruction rec = space::reconstruct(*grid_, k1, k2, w, length, space::read_anchor(u, 1), shift_);
    points = rec.points;
    closure = rec.closure;
    kappa = (k1.square() + k2.square()).sqrt();
  }

  std::shared_ptr<const StateLayout> layout_ =
      std::make_shared<StateLayout>(StateLayout{space::curve_field_names(), space::curve_scalar_names()});
  std::unique_ptr<SpectralGrid> grid_;
  std::unique_ptr<CurveFormula> curve_;
  Eigen::Vector3d shift_ = Eigen::Vector3d::Zero();
  Formulation formulation_ = Formulation::kappa_omega;
  double initial_tau_tail_ = 0.0, frenet_tail_limit_ = 0.01;
  bool arclength_ = false;
};

}  // namespace

STRAND_REGISTER_MODEL(Curvature3d, "space-curve shortening X_t = kappa N (kappa1-kappa2-omega-L, paper Sec. 3, 7.4)",
                      strand_curvature3d_default_toml)
