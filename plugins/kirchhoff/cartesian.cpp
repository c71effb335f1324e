// The Cartesian explicit reference of the Kirchhoff rod; the equations are in cartesian.hpp.
// Why they are written as they are (each choice measured on the perturbed twisted ring of
// test_cartesian.cpp, N = 32 .. 128, Gamma = 1, Tw = 1, eta = 0, dt = 1e-3 at N = 64):
//
// - T is X_alpha / |X_alpha| (normalised), while d_s stays (1 / s_alpha) d_alpha with the material
//   s_alpha = L / P. An explicit scheme drifts off |X_alpha| = s_alpha; a unit T keeps the frame
//   (T, N1, N2) orthonormal, so kappa B, omega, M and F_perp are the rod quantities of the current
//   centre line, T . T_s = 0 and T . T_ss = -|T_s|^2 hold (used below), and
//   T_t = (X_t)_alpha,perp / |X_alpha| is the exact time derivative of this T.
// - F_perp = T x M_s is evaluated in its expanded form -Gamma^-1 (T_ss + |T_s|^2 T) + omega T x T_s
//   (T x (T x T_s)_s = T x (T x T_ss) = -T_ss - |T_s|^2 T for a unit T, and T x (omega T)_s =
//   omega T x T_s), so the highest derivative acts linearly on T. The product form
//   T x d_s(T x d_s T) aliases at the top of the spectrum: its frozen Jacobian on the perturbed
//   ring has real eigenvalues ~ 6-10 (for modes k > 0.85 N/2, N = 32 and 64) and the run blows up by
//   t = 0.8 without a filter; the expanded form has none.
// - The tension enforces the second time derivative of inextensibility for any |X_alpha|, not
//   only on the constraint: d_t |X_alpha| = T . V_alpha, d_tt |X_alpha| = |X_alpha| |T_t|^2 +
//   s_alpha T . (X_tt)_s, and T . (X_tt)_s = T . F_ss - eta1 T . V_s + T . g_s with
//   T . F_ss = T . (F_perp)_ss + F_T,ss - |T_s|^2 F_T (unit T). Enforcing only d_tt |X_alpha| = 0
//   leaves the constraint neutral, and its discretisation error then grows: the extension
//   max | |X_alpha| / s_alpha - 1 | went from 1e-10 to 1e-3 by t = 4 and the run failed at t = 5.
//   Baumgarte's stabilisation d_tt l = -2 beta d_t l - beta^2 l (l = |X_alpha| - s_alpha) damps the
//   drift critically at rate beta; its terms vanish on the constraint, so the dynamics there is
//   unchanged. beta = 10 (default) is 10x the slowest bending frequency (2 pi / L)^2 / sqrt(Gamma) of
//   the unit ring and far inside RK4's real-axis limit (beta dt <~ 0.03 at any stable dt); measured
//   to t = 10: extension <= 5e-11 for beta = 5 .. 20 (2e-10 at 100), blow-up at t = 8 for beta = 2.
// - kappa^2 = |T_s|^2 is the solver's coefficient (>= 0, as it requires; = -T . T_ss for a unit T).
//   The solver applies d_ss with the true Nyquist symbol (kirchhoff-derivation.md's numerical
//   remark); T_ss and (F_perp)_ss are second spectral derivatives with the same symbol.
// - N1 is re-orthogonalised to T in every evaluation (the stored field drifts at the scheme's
//   error) and re-normalised in the state by project() after each step.
#include "cartesian.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>

namespace strand::kirchhoff {

namespace {

using Vectors = Eigen::Array<double, Eigen::Dynamic, 3>;

// out = a x b per node (out must not alias a or b).
void cross(const Vectors& a, const Vectors& b, Vectors& out) {
  out.col(0) = a.col(1) * b.col(2) - a.col(2) * b.col(1);
  out.col(1) = a.col(2) * b.col(0) - a.col(0) * b.col(2);
  out.col(2) = a.col(0) * b.col(1) - a.col(1) * b.col(0);
}

// a . b per node, as an expression.
auto dot(const Vectors& a, const Vectors& b) { return (a * b).rowwise().sum(); }

void check_grid(const SpectralGrid& grid, Eigen::Index n) {
  if (grid.size() != n)
    throw std::logic_error(fmt::format("kirchhoff cartesian: made for N = {}, called with N = {}", n, grid.size()));
}

}  // namespace

CartesianRod::CartesianRod(const SpectralGrid& grid, const Parameters& parameters, double constraint_rate)
    : p_(parameters), beta_(constraint_rate), solver_(grid) {
  if (!(p_.gamma > 0.0)) throw std::invalid_argument(fmt::format("kirchhoff: gamma = {} must be > 0", p_.gamma));
  if (!(beta_ >= 0.0) || !std::isfinite(beta_))
    throw std::invalid_argument(fmt::format("kirchhoff cartesian: constraint rate {} must be finite and >= 0", beta_));
  const Eigen::Index n = grid.size();
  hat_.resize(grid.modes());
  for (Vectors* v : {&xa_, &t_}) v->resize(n, 3);
  for (Vectors* v :
       {&ts_, &tss_, &kb_, &n1_, &n2_, &n1s_, &fp_, &fpss_, &v_, &vs_, &tt_, &g_, &gs_, &f_, &fs_, &lambda_})
    v->resize(n, 3);
  speed_.resize(n);
  for (Field* f : {&kappa_sq_, &omega_, &omegas_, &r_, &tmp_}) f->resize(n);
}

space::FilamentFields CartesianRod::fields() const {
  space::FilamentFields f;
  f.kind = space::FilamentFields::Kind::cartesian;
  f.fields = {"vx", "vy", "vz", "n1x", "n1y", "n1z", "spin"};
  f.scalars = {"L"};
  return f;
}

void CartesianRod::bind(const space::FilamentSet& set) {
  const char* axes[] = {"x", "y", "z"};
  for (std::size_t d = 0; d < 3; ++d) {
    velocity_[d] = set.field(fmt::format("v{}", axes[d]));
    normal_[d] = set.field(fmt::format("n1{}", axes[d]));
  }
  spin_ = set.field("spin");
  length_ = set.scalar("L");
}

const Field& CartesianRod::tension(int index) const { return tension_.at(static_cast<std::size_t>(index)); }

// The number of filaments, then per filament its last tension (empty before the first solve).
void CartesianRod::save_state(CheckpointWriter& out) const {
  out.put("filaments", static_cast<std::int64_t>(tension_.size()));
  for (const Field& t : tension_) out.put("tension", t);
}

void CartesianRod::load_state(CheckpointReader& in) {
  const std::int64_t count = in.get_integer("filaments");
  std::vector<Field> tension;
  for (std::int64_t i = 0; i < count; ++i) {
    tension.push_back(in.get_reals("tension"));
    if (tension.back().size() != 0 && tension.back().size() != speed_.size())
      in.corrupt(fmt::format("kirchhoff cartesian: a saved tension of {} points on a grid of {}", tension.back().size(),
                             speed_.size()));
  }
  tension_ = std::move(tension);
}

void CartesianRod::derivative(const SpectralGrid& grid, const FieldRef& in, int order, double s_alpha,
                              Eigen::Ref<Field> out) const {
  grid.forward(in, hat_);
  grid.differentiate(hat_, order);
  double scale = 1.0;
  for (int p = 0; p < order; ++p) scale /= s_alpha;
  hat_ *= scale;
  grid.inverse(hat_, out);
}

void CartesianRod::derivative(const SpectralGrid& grid, const Vectors& in, int order, double s_alpha,
                              Vectors& out) const {
  for (int d = 0; d < 3; ++d) derivative(grid, in.col(d), order, s_alpha, out.col(d));
}

void CartesianRod::tangent(const SpectralGrid& grid, const space::Filament& f, const State& u) const {
  check_grid(grid, speed_.size());
  for (int d = 0; d < 3; ++d) {
    derivative(grid, u[f.point_id(static_cast<int>(d))], 1, 1.0, xa_.col(d));
    xa_.col(d) += f.shift()[d] / grid.period();  // X = x + shift alpha / P
  }
  speed_ = xa_.square().rowwise().sum().sqrt();
  t_ = xa_.colwise() / speed_;
}

void CartesianRod::initialise(const SpectralGrid& grid, const space::Filament& f, const space::Intrinsic& in,
                              const Eigen::Matrix3Xd& points, State& u) const {
  check_grid(grid, speed_.size());
  if (points.cols() != grid.size() || in.frame.n1.cols() != grid.size())
    throw std::invalid_argument(fmt::format("kirchhoff cartesian: {} points and {} normals on a grid of {}",
                                            points.cols(), in.frame.n1.cols(), grid.size()));
  const Field alpha = grid.nodes() / grid.period();
  for (std::size_t d = 0; d < 3; ++d) {
    const auto i = static_cast<Eigen::Index>(d);
    u[f.point_id(static_cast<int>(d))] = points.row(i).transpose().array() - f.shift()[i] * alpha;
    f.field(u, velocity_[static_cast<std::size_t>(d)]).setZero();
    f.field(u, normal_[static_cast<std::size_t>(d)]) = in.frame.n1.row(i).transpose().array();
  }
  f.field(u, spin_).setZero();
  // The material length, measured once: the rod is inextensible, so s_alpha = L / P for good.
  tangent(grid, f, u);
  f.scalar(u, length_) = speed_.mean() * grid.period();
}

void CartesianRod::rhs(const SpectralGrid& grid, const space::Filament& f, const State& u, const ExternalForce* force,
                       State& dudt) {
  const double s_alpha = f.scalar(u, length_) / grid.period();
  const double inv_gamma = 1.0 / p_.gamma;

  // Geometry: T, T_s, kappa^2, the projected N1, N2 and the twist omega = N1_s . N2.
  tangent(grid, f, u);
  derivative(grid, t_, 1, s_alpha, ts_);
  kappa_sq_ = ts_.square().rowwise().sum();
  for (int d = 0; d < 3; ++d) n1_.col(d) = f.field(u, normal_[static_cast<std::size_t>(d)]);
  tmp_ = dot(n1_, t_);
  n1_ -= t_.colwise() * tmp_;
  tmp_ = n1_.square().rowwise().sum().sqrt();
  n1_.colwise() /= tmp_;
  cross(t_, n1_, n2_);
  derivative(grid, n1_, 1, s_alpha, n1s_);
  omega_ = dot(n1s_, n2_);

  // The normal force F_perp = T x M_s, M = Gamma^-1 T x T_s + omega T, expanded for a unit T:
  // F_perp = -Gamma^-1 (T_ss + |T_s|^2 T) + omega T x T_s (why expanded: the header comment).
  derivative(grid, t_, 2, s_alpha, tss_);
  cross(t_, ts_, kb_);
  fp_ = -inv_gamma * (tss_ + t_.colwise() * kappa_sq_) + kb_.colwise() * omega_;
  derivative(grid, fp_, 2, s_alpha, fpss_);

  // Velocity, T . V_s (the extension rate / s_alpha) and T_t = V_alpha,perp / |X_alpha|.
  for (int d = 0; d < 3; ++d) v_.col(d) = f.field(u, velocity_[static_cast<std::size_t>(d)]);
  derivative(grid, v_, 1, s_alpha, vs_);
  tmp_ = dot(t_, vs_);
  tt_ = vs_ - t_.colwise() * tmp_;
  tt_.colwise() *= s_alpha / speed_;

  // Tension: F_T,ss - kappa^2 F_T = -T . F_perp,ss - |T_t|^2 |X_alpha| / s_alpha + eta1 T . V_s - T . g_s
  //                                  - 2 beta T . V_s - beta^2 (|X_alpha| / s_alpha - 1).
  r_ = -dot(t_, fpss_) - tt_.square().rowwise().sum() * speed_ / s_alpha + (p_.eta1 - 2.0 * beta_) * tmp_ -
       (beta_ * beta_) * (speed_ / s_alpha - 1.0);
  if (force != nullptr) {
    const Eigen::Matrix3Xd g = (*force)(f.points(grid, u));
    if (g.cols() != grid.size())
      throw std::invalid_argument(
          fmt::format("kirchhoff cartesian: a force at {} nodes on a grid of {}", g.cols(), grid.size()));
    g_ = g.transpose().array();
    derivative(grid, g_, 1, s_alpha, gs_);
    r_ -= dot(t_, gs_);
  } else {
    g_.setZero();
  }
  const auto index = static_cast<std::size_t>(f.index());
  if (tension_.size() <= index) tension_.resize(index + 1);
  Field& tension = tension_[index];
  const Field* guess = tension.size() == grid.size() ? &tension : nullptr;
  tension = solver_.solve(kappa_sq_, r_, s_alpha, guess);

  // X_tt = F_s - eta1 X_t + g with F = F_perp + F_T T; X_t is the state's velocity.
  f_ = fp_ + t_.colwise() * tension;
  derivative(grid, f_, 1, s_alpha, fs_);
  for (std::size_t d = 0; d < 3; ++d) {
    const auto i = static_cast<Eigen::Index>(d);
    dudt[f.point_id(static_cast<int>(d))] = v_.col(i);
    f.field(dudt, velocity_[static_cast<std::size_t>(d)]) = fs_.col(i) - p_.eta1 * v_.col(i) + g_.col(i);
  }

  // Frame: N1_t = Lambda x N1, Lambda = lambda3 T + T x T_t; spin: lambda3_t = omega_s - eta2 lambda3.
  const auto spin = f.field(u, spin_);
  cross(t_, tt_, lambda_);
  lambda_ += t_.colwise() * spin;
  f.field(dudt, normal_[0]) = lambda_.col(1) * n1_.col(2) - lambda_.col(2) * n1_.col(1);
  f.field(dudt, normal_[1]) = lambda_.col(2) * n1_.col(0) - lambda_.col(0) * n1_.col(2);
  f.field(dudt, normal_[2]) = lambda_.col(0) * n1_.col(1) - lambda_.col(1) * n1_.col(0);
  derivative(grid, omega_, 1, s_alpha, omegas_);
  f.field(dudt, spin_) = omegas_ - p_.eta2 * spin;
  f.scalar(dudt, length_) = 0.0;
}

Rod CartesianRod::rod(const SpectralGrid& grid, const space::Filament& f, const State& u) const {
  const int n = grid.size();
  const double s_alpha = f.scalar(u, length_) / grid.period();
  Rod r;
  r.points = f.points(grid, u);
  tangent(grid, f, u);
  Vectors ts(n, 3), n1(n, 3), n2(n, 3), n1s(n, 3), v(n, 3);
  derivative(grid, t_, 1, s_alpha, ts);
  for (int d = 0; d < 3; ++d) {
    n1.col(d) = f.field(u, normal_[static_cast<std::size_t>(d)]);
    v.col(d) = f.field(u, velocity_[static_cast<std::size_t>(d)]);
  }
  const Field along = dot(n1, t_);
  n1 -= t_.colwise() * along;
  const Field norm = n1.square().rowwise().sum().sqrt();
  n1.colwise() /= norm;
  cross(t_, n1, n2);
  derivative(grid, n1, 1, s_alpha, n1s);
  r.frame.t = t_.matrix().transpose();
  r.frame.n1 = n1.matrix().transpose();
  r.frame.n2 = n2.matrix().transpose();
  r.kappa1 = dot(ts, n1);
  r.kappa2 = -dot(ts, n2);
  r.omega = dot(n1s, n2);
  r.velocity = v.matrix().transpose();
  r.lambda3 = f.field(u, spin_);
  r.length = speed_.mean() * grid.period();  // spectral (trapezoidal) quadrature of |X_alpha|
  r.closure = 0.0;
  return r;
}

void CartesianRod::project(const SpectralGrid& grid, const space::Filament& f, State& u) const {
  tangent(grid, f, u);
  // xa_ and speed_ are free once T is known (every user recomputes them): N1 and its norms here.
  for (int d = 0; d < 3; ++d) xa_.col(d) = f.field(u, normal_[static_cast<std::size_t>(d)]);
  speed_ = dot(xa_, t_);
  xa_ -= t_.colwise() * speed_;
  speed_ = xa_.square().rowwise().sum().sqrt();
  for (std::size_t d = 0; d < 3; ++d)
    f.field(u, normal_[static_cast<std::size_t>(d)]) = xa_.col(static_cast<Eigen::Index>(d)) / speed_;
}

}  // namespace strand::kirchhoff
