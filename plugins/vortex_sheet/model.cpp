// vortex_sheet: the 2-D inertial vortex sheet with surface tension, Atwood ratio 0, periodic
// in x with period 1 (Hou, Klapper & Si 1998, Sec. 2.2-2.4 and 7.3; the theta-L reference
// formulation of Hou, Lowengrub & Shelley, J. Comput. Phys. 114 (1994) 312).
//
//   runner --model vortex_sheet                                      # fig09, the default
//   runner --model vortex_sheet --config share/configs/fig09.toml --output runs/fig09
//   runner --model vortex_sheet --set model.formulation=theta-L
//
// Equations, alpha in [0, P), s_alpha = L / P, z = x + i y, unit tangent s = (cos theta, sin theta),
// normal n = (-sin theta, cos theta), kappa = theta_s:
//   u - i v = (1 / 2i) PV int gamma(alpha') cot pi (z - z') d alpha'       (Birkhoff-Rott, eq. (19))
//   U = W.n,  X_t = U n + T s,  T = s_alpha int_0^alpha (U kappa - <U kappa>)   (eqs. (20), (30))
//   gamma_t = d_alpha ((T - W.s) gamma / s_alpha) + S kappa_alpha             (eq. (21), A = 0)
// kappa-L (default): kappa_t, L_t and the anchor from the kernel's frame (eqs. (31), (32));
//   stiff block (kappa, gamma) per mode k, q = 2 pi k / P (eqs. (33)-(36), (35) corrected):
//     kappa_t ~ (1 / 2 s_alpha^3) H[gamma_aa]  ->  + i q|q| / (2 s_alpha^3) gammahat
//     gamma_t ~ S kappa_a                      ->  + i S q kappahat
// theta-L (HLS 1994, eqs. (95)-(98)): theta_t = (U_a + T theta_a) / s_alpha, L_t = -int theta_a U,
//   gamma_t = S theta_aa / s_alpha + ...;  stiff block (theta, gamma):
//     theta_t ~ (1 / 2 s_alpha^2) H[gamma_a]  ->  |q| / (2 s_alpha^2) gammahat
//     gamma_t ~ S theta_aa / s_alpha          ->  -S q^2 / s_alpha thetahat
// Both blocks have eigenvalues +- i sqrt(S/2) |q|^{3/2} / s_alpha^{3/2}: dispersive. README.md
// derives them, the gamma equation and the linear dispersion relation.
#include "model.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "strand/geometry/frame2d.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/time/scheme.hpp"

namespace strand::vortex_sheet {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;
}

void VortexSheet::declare(ConfigSpec& spec) const {
  declare_curve_keys(spec, 2);
  // sbdf2 (fig09's): A-stable, so it does not amplify the dispersive block's imaginary
  // eigenvalues, as the kernel's sbdf4 does (refuse_scheme).
  spec.set_default("time.scheme", std::string("sbdf2"));
  spec.add("model.S", ValueType::real, 0.005, "surface tension S (rescaled, as in eq. (21))").at_least(0.0);
  spec.add("model.atwood", ValueType::real, 0.0,
           "Atwood ratio A = (rho1 - rho2) / (rho1 + rho2); only 0 is implemented")
      .at_least(-1.0)
      .at_most(1.0);
  spec.add("model.gamma", ValueType::string, std::string("1"),
           "initial unnormalised sheet strength gamma (circulation per unit of the curve's parameter a), "
           "a formula in a; it is transformed to the equal-arclength parameter");
  spec.add("model.formulation", ValueType::string, std::string("kappa-L"),
           "kappa-L (HKS 1998, eqs. (27)-(36)) or theta-L (HLS 1994, eqs. (95)-(98))")
      .one_of({"kappa-L", "theta-L"});
}

void VortexSheet::configure(const Config& config, const SpectralGrid& grid) {
  if (config.real("model.atwood") != 0.0)
    config.fail("model.atwood",
                "only Atwood ratio 0 (equal densities) is implemented: A != 0 needs the W_t term of eq. (21), "
                "an integral equation for gamma_t, which this model does not solve");
  s_ = config.real("model.S");
  formulation_ = config.string("model.formulation") == "theta-L" ? Formulation::theta_l : Formulation::kappa_l;
  grid_ = std::make_unique<SpectralGrid>(grid);
  curve_ = std::make_unique<CurveFormula>(read_one_curve(config, 2));
  if (curve_->shift.size() != 2 || curve_->shift[0] != 1.0 || curve_->shift[1] != 0.0)
    config.fail("curve.shift",
                "the vortex sheet is periodic in x with period 1: set shift = [1.0, 0.0] (its Birkhoff-Rott "
                "kernel cot pi (z - z') assumes that period)");
  gamma0_ = std::make_unique<Formula>(config, "model.gamma");
  initial_curve_ = equal_arclength(*curve_, grid.size());
  initial_length_ = initial_curve_->length;
  br_ = std::make_unique<BirkhoffRott>(grid.size());
  if (formulation_ == Formulation::kappa_l) {
    StateLayout layout{plane::frame_field_names(), plane::frame_scalar_names()};
    gamma_field_ = layout.add_field("gamma");
    frame_ = plane::frame_slots(layout);
    shape_field_ = frame_.kappa;
    layout_ = std::make_shared<StateLayout>(std::move(layout));
  } else {
    StateLayout layout;
    shape_field_ = layout.add_field("theta");
    gamma_field_ = layout.add_field("gamma");
    frame_.length = layout.add_scalar("L");
    frame_.x0 = layout.add_scalar("x0");
    frame_.y0 = layout.add_scalar("y0");
    layout_ = std::make_shared<StateLayout>(std::move(layout));
  }
}

State VortexSheet::initial_state() {
  const EqualArclengthCurve c = initial_curve_ ? std::move(*initial_curve_) : equal_arclength(*curve_, grid_->size());
  initial_curve_.reset();
  const plane::Intrinsic in = plane::intrinsic(c);
  State u(layout_, grid_->size());
  // gamma is a density per d alpha: gamma_new(alpha) = gamma_old(a(alpha)) da/dalpha keeps the
  // circulation of every piece of the sheet.
  u[gamma_field_] = (*gamma0_)(c.parameter) * c.dparameter;
  if (formulation_ == Formulation::kappa_l) {
    plane::write(in, frame_, u);
  } else {
    // theta exactly from dX/da at each point, unwrapped; its periodic part is the field.
    const int n = grid_->size();
    Field theta(n);
    for (int j = 0; j < n; ++j) theta[j] = std::atan2(c.derivatives[0](1, j), c.derivatives[0](0, j));
    for (int j = 1; j < n; ++j) theta[j] -= two_pi * std::round((theta[j] - theta[j - 1]) / two_pi);
    winding_ = std::round(in.length * in.kappa.mean() / two_pi);
    u[shape_field_] = theta - two_pi * winding_ * grid_->nodes() / grid_->period();
    u[frame_.length] = in.length;
    u[frame_.x0] = in.anchor[0];
    u[frame_.y0] = in.anchor[1];
  }
  return u;
}

Kinematics VortexSheet::shape(const State& u) const {
  const double length = u[frame_.length];
  const double s_alpha = length / grid_->period();
  Kinematics k;
  plane::Curve c;
  if (formulation_ == Formulation::kappa_l) {
    k.kappa = u[frame_.kappa];
    c = plane::reconstruct(*grid_, u, frame_, shift_);
  } else {
    const Field theta = u[shape_field_];
    k.kappa = (grid_->derivative(theta) + two_pi * winding_ / grid_->period()) / s_alpha;
    c = plane::reconstruct(*grid_, k.kappa, length, theta[0], {u[frame_.x0], u[frame_.y0]}, shift_);
  }
  k.points = std::move(c.points);
  k.theta = std::move(c.theta);
  k.closure = c.closure;
  return k;
}

Kinematics VortexSheet::kinematics(const State& u) {
  Kinematics k = shape(u);
  const Field gamma = u[gamma_field_];
  br_->evaluate(k.points.row(0).transpose().array(), k.points.row(1).transpose().array(), gamma, grid_->period(), k.u,
                k.v);
  const Field ct = k.theta.cos(), st = k.theta.sin();
  k.normal = -k.u * st + k.v * ct;
  k.tangential_w = k.u * ct + k.v * st;
  return k;
}

void VortexSheet::rhs(double, const State& u, State& dudt) {
  const double length = u[frame_.length];
  const double s_alpha = length / grid_->period();
  const Kinematics k = kinematics(u);
  const Field gamma = u[gamma_field_];
  Field tangential;
  if (formulation_ == Formulation::kappa_l) {
    const plane::Rates r = plane::kappa_l_rates(*grid_, k.kappa, length, k.normal, u[frame_.theta0]);
    plane::store_rates(r, frame_, dudt);
    tangential = r.tangential;
  } else {
    const Field theta_a = s_alpha * k.kappa;
    const Field u_theta = theta_a * k.normal;
    tangential = grid_->antiderivative(u_theta);                                          // eq. (98)
    dudt[shape_field_] = (grid_->derivative(k.normal) + tangential * theta_a) / s_alpha;  // eq. (96)
    dudt[frame_.length] = -grid_->period() * u_theta.mean();                              // eq. (95)
    const Eigen::Vector2d n0(-std::sin(k.theta[0]), std::cos(k.theta[0]));                // T(0) = 0
    dudt[frame_.x0] = k.normal[0] * n0[0];
    dudt[frame_.y0] = k.normal[0] * n0[1];
  }
  // eq. (21) with A = 0, written as one spectral derivative so that int gamma is conserved.
  const Field flux = (tangential - k.tangential_w) * gamma / s_alpha + s_ * k.kappa;
  dudt[gamma_field_] = grid_->derivative(flux);
}

// The Hilbert transform and odd derivatives drop the Nyquist mode (the kernel leaves it out).
std::vector<StiffBlock> VortexSheet::stiff_blocks() const { return {{{shape_field_, gamma_field_}}}; }

void VortexSheet::stiff_parameters(const State& predicted, std::vector<double>& parameters) const {
  parameters.push_back(predicted[frame_.length]);
}

void VortexSheet::stiff_symbol(std::size_t, int k, const std::vector<double>& parameters, StiffMatrix& a) const {
  const double s_alpha = parameters[0] / grid_->period();
  const double q = grid_->wavenumber(k);  // >= 0 for stored modes
  const std::complex<double> i(0.0, 1.0);
  if (formulation_ == Formulation::kappa_l) {
    a(0, 1) = i * (q * q / (2.0 * s_alpha * s_alpha * s_alpha));
    a(1, 0) = i * (s_ * q);
  } else {
    a(0, 1) = q / (2.0 * s_alpha * s_alpha);
    a(1, 0) = -s_ * q * q / s_alpha;
  }
}

std::optional<std::string> VortexSheet::refuse_scheme(const ImexScheme& scheme, double dt,
                                                      const SpectralGrid& grid) const {
  // SBDF3/4 amplify purely imaginary stiff symbols iy per step for 0 < y < sqrt(15)/2 and
  // 0 < y < 10 sqrt(2)/3 (NOTES.md). This block's eigenvalues are +- i sqrt(S/2) |q|^1.5 / s_alpha^1.5
  // (q = 2 pi k / P): dispersive, and at any useful dt some mode k has its y = dt |lambda_k| in the
  // amplifying band (README.md: fig09 at dt = 1.25e-4 blows up with sbdf4 at t = 0.10).
  if (scheme.explicit_rk() || scheme.imaginary_axis_stable || s_ == 0.0) return std::nullopt;
  const double s_alpha = initial_length_ / grid.period();
  const double q1 = grid.wavenumber(1);
  const double y1 = dt * std::sqrt(s_ / 2.0) * std::pow(q1 / s_alpha, 1.5);
  const double y_top = dt * std::sqrt(s_ / 2.0) * std::pow(grid.wavenumber(grid.size() / 2 - 1) / s_alpha, 1.5);
  return fmt::format(
      "{} amplifies on part of the imaginary axis (SBDF3: 0 < y < 1.94, SBDF4: 0 < y < 4.71 per step), and this "
      "model's stiff block is dispersive: at dt = {:g} its modes have y = dt |lambda_k| from {:.3g} to {:.3g}, so some "
      "grow every step (fig09 blows up with sbdf4 at t = 0.10; plugins/vortex_sheet/README.md); use cnab2, cnlf or "
      "sbdf2, which are stable on the imaginary axis",
      scheme.name, dt, y1, y_top);
}

void VortexSheet::project(State& u) {
  // The alternating-point rule feeds a sawtooth (k = N/2) mode that grows like pi N / 2: remove it.
  const int m = grid_->modes();
  Spectrum fhat(m);
  for (int f = 0; f < u.field_count(); ++f) {
    grid_->forward(u.field(f), fhat);
    fhat[m - 1] = 0.0;
    grid_->inverse(fhat, u.field(f));
  }
}

void VortexSheet::declare_diagnostics(DiagnosticTable& table) {
  // Circulation is conserved to round-off (gamma_t is a derivative); the energy only to the
  // scheme's error, so it is information, not a checked invariant.
  Columns& c = columns_;
  c.length = table.add(Diagnostic("L", Role::accuracy).means("length of one period of the sheet", "length"));
  c.kappa_max = table.add(Diagnostic("kappa_max", Role::accuracy).means("largest |curvature|", "1/length"));
  c.circulation = table.add(Diagnostic("circulation", Role::invariant).means("int gamma d alpha over a period"));
  c.y_amplitude = table.add(Diagnostic("y_amplitude").means("half the sheet's height, (y_max - y_min) / 2", "length"));
  c.min_neck = table.add(Diagnostic("min_neck").means("narrowest gap between non-neighbouring parts", "length"));
  c.closure =
      table.add(Diagnostic("closure", Role::closure).means("how far the intrinsic variables fail to close one period"));
  c.energy = table.add(Diagnostic("energy").means("kinetic energy (far field removed) + S L"));
}

void VortexSheet::save_state(CheckpointWriter& out) const { out.put("winding", winding_); }

void VortexSheet::load_state(CheckpointReader& in) { winding_ = in.get_real("winding"); }

void VortexSheet::measure(double, const State& u, Measurement& m) {
  const Columns& c = columns_;
  const Kinematics k = shape(u);
  m.set(c.closure, k.closure);
  if (!m.wanted(c.length)) return;  // a watched step: only the closure
  const auto y = k.points.row(1);
  m.set(c.length, u[frame_.length]);
  m.set(c.kappa_max, k.kappa.abs().maxCoeff());
  m.set(c.circulation, u[gamma_field_].mean() * grid_->period());
  m.set(c.y_amplitude, 0.5 * (y.maxCoeff() - y.minCoeff()));
  m.set(c.min_neck, min_neck(k.points, shift_));
  m.set(c.energy, energy(u));
}

double VortexSheet::energy(const State& u) {
  // H = -(1/8 pi) int int gamma gamma' log(cosh 2 pi dy - cos 2 pi dx) + S L, and
  // cosh 2 pi dy - cos 2 pi dx = 2 |sin pi dz|^2. Split log|sin pi dz| = log|sin pi dalpha/P|
  // + log|sin pi dz / sin pi dalpha/P|: the first part is diagonal in Fourier space
  // (int_0^P log|2 sin pi (a - a')/P| e^{2 pi i k a'/P} da' = -P/(2|k|) e^{2 pi i k a/P}), the second
  // is smooth (diagonal value log L) and the trapezoidal rule is spectrally accurate on it.
  const Kinematics k = kinematics(u);
  const Field gamma = u[gamma_field_];
  const int n = grid_->size();
  const double p = grid_->period(), h = grid_->spacing(), length = u[frame_.length];
  const double circ = gamma.sum() * h;
  const Spectrum ghat = grid_->forward(gamma);
  double spectral = 0.0;
  for (int j = 1; j < grid_->modes(); ++j) spectral += std::norm(ghat[j]) / j * (j == n / 2 ? 0.5 : 1.0);
  const double log_sin_part = -p * p * spectral - std::log(2.0) * circ * circ;
  // E = exp(2 pi i z) (y centred): |sin pi (z_j - z_k)| = |E_j - E_k| / (2 sqrt(|E_j| |E_k|)).
  const double ybar = k.points.row(1).mean();
  Eigen::ArrayXd er(n), ei(n), mag(n);
  for (int j = 0; j < n; ++j) {
    mag[j] = std::exp(-two_pi * (k.points(1, j) - ybar));
    er[j] = mag[j] * std::cos(two_pi * k.points(0, j));
    ei[j] = mag[j] * std::sin(two_pi * k.points(0, j));
  }
  // Rows in parallel, summed in order afterwards: a reduction clause would sum in an order that
  // depends on the threads' schedule, and runs would differ in the last bits.
  Eigen::ArrayXd rows(n);
#pragma omp parallel for schedule(dynamic, 16)
  for (int j = 0; j < n; ++j) {
    double row = 0.0;
    for (int l = 0; l < n; ++l) {
      if (l == j) {
        row += gamma[l] * std::log(length);
        continue;
      }
      const double dr = er[j] - er[l], di = ei[j] - ei[l];
      const double sin_dz2 = (dr * dr + di * di) / (4.0 * mag[j] * mag[l]);
      const double sin_da = std::sin(std::numbers::pi * (j - l) / static_cast<double>(n));
      row += gamma[l] * 0.5 * std::log(sin_dz2 / (sin_da * sin_da));
    }
    rows[j] = gamma[j] * row;
  }
  double smooth = 0.0;
  for (int j = 0; j < n; ++j) smooth += rows[j];
  smooth *= h * h;
  const double log_sin = log_sin_part + smooth;  // int int gamma gamma' log|sin pi dz|
  const double kinetic = -std::log(2.0) / (8.0 * std::numbers::pi) * circ * circ - log_sin / (4.0 * std::numbers::pi);
  return kinetic + s_ * length;
}

std::vector<CurveGeometry> VortexSheet::geometry(const State& u) {
  const Kinematics k = kinematics(u);
  CurveGeometry g;
  g.points = Eigen::Matrix3Xd::Zero(3, grid_->size());
  g.points.topRows(2) = k.points;
  g.closed = false;
  g.point_data = {{"alpha", grid_->nodes()},
                  {"kappa", k.kappa},
                  {"gamma", u[gamma_field_]},
                  {"theta", k.theta},
                  {"normal_velocity", k.normal}};
  return {g};
}

double min_neck(const Eigen::MatrixXd& points, const Eigen::Vector2d& shift) {
  const long n = points.cols();
  auto at = [&](long j) -> Eigen::Vector2d {  // X_j extended periodically with the shift
    const long m = (j >= 0 ? j / n : -((-j + n - 1) / n));
    return points.col(j - m * n) + static_cast<double>(m) * shift;
  };
  // D(i, d) = |X_{i+d} - X_i| for d in [2, n-2]; necks are local minima with d in [3, n-3].
  const long dmin = 2, dmax = n - 2, width = dmax - dmin + 1;
  if (width < 3) return std::numeric_limits<double>::quiet_NaN();
  Eigen::ArrayXXd dist(width, n);
  for (long i = 0; i < n; ++i)
    for (long d = dmin; d <= dmax; ++d) dist(d - dmin, i) = (at(i + d) - at(i)).norm();
  double best = std::numeric_limits<double>::infinity();
  long bi = -1, bd = -1;
  for (long i = 0; i < n; ++i)
    for (long d = dmin + 1; d < dmax; ++d) {
      const double v = dist(d - dmin, i);
      if (v >= best) continue;
      bool minimum = true;
      for (long di = -1; di <= 1 && minimum; ++di)
        for (long dd = -1; dd <= 1 && minimum; ++dd)
          if (di != 0 || dd != 0) {
            // moving i by di with the partner fixed changes d by -di
            const long i2 = ((i + di) % n + n) % n, d2 = d + dd - di;
            if (d2 < dmin || d2 > dmax) continue;
            if (dist(d2 - dmin, i2) < v) minimum = false;
          }
      if (minimum) best = v, bi = i, bd = d;
    }
  if (bi < 0) return std::numeric_limits<double>::quiet_NaN();
  // Refine: point-to-segment distances around the pair.
  auto point_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (a + t * ab - p).norm();
  };
  const long j = bi + bd;
  for (long e = -1; e <= 0; ++e) {
    best = std::min(best, point_segment(at(bi), at(j + e), at(j + e + 1)));
    best = std::min(best, point_segment(at(j), at(bi + e), at(bi + e + 1)));
  }
  return best;
}

}  // namespace strand::vortex_sheet

STRAND_REGISTER_MODEL(strand::vortex_sheet::VortexSheet,
                      "2-D inertial vortex sheet with surface tension, x-periodic, Atwood 0 (kappa-L or theta-L, "
                      "paper Sec. 2.2-2.4, 7.3)",
                      strand_vortex_sheet_default_toml)
