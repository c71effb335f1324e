#include "intrinsic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace strand::kirchhoff {

// The tension to a preconditioned relative residual of 1e-11 (the solver's default is 1e-13):
// five orders below a step's relative error at the paper's dt, and on Fig. 15 (contact on) about
// 2.2 CG iterations fewer per solve than 1e-13 (13.9 instead of 16.1 on average; 2 FFTs each).
IntrinsicRod::IntrinsicRod(const SpectralGrid& grid, const Parameters& p) : p_(p), solver_(grid, tension_tolerance) {}

space::FilamentFields IntrinsicRod::fields() const {
  space::FilamentFields f;
  f.fields = {"U", "V", "lambda3"};
  f.scalars = {"Wbar"};
  return f;
}

void IntrinsicRod::bind(const space::FilamentSet& set) {
  u_ = set.field("U");
  v_ = set.field("V");
  lambda3_ = set.field("lambda3");
  wbar_ = set.scalar("Wbar");
}

void IntrinsicRod::initialise(const SpectralGrid&, const space::Filament& f, const space::Intrinsic& in,
                              const Eigen::Matrix3Xd&, State& u) const {
  f.write(in, u);  // at rest: U = V = lambda3 = 0, W-bar = 0 (the set's zeros)
}

void IntrinsicRod::rhs(const SpectralGrid& grid, const space::Filament& f, const State& u, const ExternalForce* force,
                       State& dudt) {
  const int n = grid.size();
  const Field k1 = f.kappa1(u), k2 = f.kappa2(u), w = f.omega(u);
  const auto uu = f.field(u, u_), vv = f.field(u, v_), l3 = f.field(u, lambda3_);  // views, not copies
  const double length = f.length(u), s_alpha = length / grid.period();
  const double wbar = f.scalar(u, wbar_);
  auto d_s = [&](const FieldRef& x) {
    Field d = grid.derivative(x);
    d /= s_alpha;  // in place: one field allocated, not two
    return d;
  };
  const space::Rates r = space::kinematics(grid, k1, k2, w, length, uu, vv, l3, f.anchor(u),
                                           {space::TangentialGauge::Kind::material, wbar});
  f.store(r, dudt);
  Field g1 = Field::Zero(n), g2 = Field::Zero(n), gt = Field::Zero(n);
  if (force) {
    // The points and frame for the external force only, rebuilt at every right-hand side: sub-
    // cells in which the frame turns by up to 0.25 rad (6th-order Magnus; the points' error is
    // ~2e-9 of L, space::reconstruct's measurement, far below the step's) instead of the
    // diagnostics' 0.03 rad.
    const double rate = (k1.square() + k2.square() + w.square()).sqrt().maxCoeff() * s_alpha;
    const int refine = std::max(1, static_cast<int>(std::ceil(rate * grid.spacing() / 0.25)));
    const space::Reconstruction rec = f.reconstruct(grid, u, refine);
    const Eigen::Matrix3Xd g = (*force)(rec.points);
    for (int j = 0; j < n; ++j) {
      g1[j] = g.col(j).dot(rec.frame.n1.col(j));
      g2[j] = g.col(j).dot(rec.frame.n2.col(j));
      gt[j] = g.col(j).dot(rec.frame.t.col(j));
    }
  }
  // d/ds of two fields with one complex transform pair.
  auto d_s_pair = [&](const FieldRef& a, const FieldRef& b, Field& da, Field& db) {
    da.resize(n);
    db.resize(n);
    grid.derivatives(a, b, da, db);
    da /= s_alpha;
    db /= s_alpha;
  };
  const double bend = 1.0 / p_.gamma;
  Field k1s, k2s, f1s, f2s;
  d_s_pair(k1, k2, k1s, k2s);
  const Field f1 = -bend * k1s + (1.0 - bend) * w * k2;
  const Field f2 = bend * k2s + (1.0 - bend) * w * k1;
  d_s_pair(f1, f2, f1s, f2s);
  Field w_s, gt_s;
  if (force)
    d_s_pair(w, gt, w_s, gt_s);
  else
    w_s = d_s(w);
  const Field& l1 = r.lambda1;
  const Field& l2 = r.lambda2;
  const Field& wt = r.tangential;
  Field rhs_t = 2.0 * k1 * f1s - 2.0 * k2 * f2s + k1s * f1 - k2s * f2 - w * (k1 * f2 + k2 * f1) -
                (l1.square() + l2.square()) + k1 * g1 - k2 * g2;
  if (force) rhs_t -= gt_s;
  const Field c = k1.square() + k2.square();
  tension_ = solver_.solve(c, rhs_t, s_alpha, tension_.size() == n ? &tension_ : nullptr);
  const Field& ft = tension_;
  f.field(dudt, u_) = f1s - w * f2 + k1 * ft + vv * l3 - wt * l2 - p_.eta1 * uu + g1;
  f.field(dudt, v_) = f2s + w * f1 - k2 * ft - uu * l3 + wt * l1 - p_.eta1 * vv + g2;
  f.field(dudt, lambda3_) = w_s - p_.eta2 * l3;
  f.scalar(dudt, wbar_) = (-k1 * f1 + k2 * f2 + uu * l2 - vv * l1 + gt).mean() - p_.eta1 * wbar;
}

Rod IntrinsicRod::rod(const SpectralGrid& grid, const space::Filament& f, const State& u) const {
  const space::Reconstruction rec = f.reconstruct(grid, u);
  Rod rod;
  rod.points = rec.points;
  rod.frame = rec.frame;
  rod.kappa1 = f.kappa1(u);
  rod.kappa2 = f.kappa2(u);
  rod.omega = f.omega(u);
  rod.lambda3 = f.field(u, lambda3_);
  rod.length = f.length(u);
  rod.closure = rec.closure;
  const Field uu = f.field(u, u_), vv = f.field(u, v_);
  const double s_alpha = rod.length / grid.period();
  // W = W-bar + int (U k1 - V k2) ds with mean W-bar, as the kinematics use it.
  const Field a = s_alpha * grid.antiderivative(uu * rod.kappa1 - vv * rod.kappa2);
  const Field wt = f.scalar(u, wbar_) + a - a.mean();
  rod.velocity.resize(3, grid.size());
  for (int j = 0; j < grid.size(); ++j)
    rod.velocity.col(j) = uu[j] * rec.frame.n1.col(j) + vv[j] * rec.frame.n2.col(j) + wt[j] * rec.frame.t.col(j);
  return rod;
}

std::vector<StiffBlock> IntrinsicRod::stiff_blocks(const space::Filament& f) const {
  return {{{f.kappa1_id(), f.kappa2_id(), f.id(u_), f.id(v_)}}, {{f.omega_id(), f.id(lambda3_)}}};
}

void IntrinsicRod::stiff_symbol(std::size_t block, double q, double mean_twist, StiffMatrix& a) const {
  const double bend = 1.0 / p_.gamma;
  const std::complex<double> iq(0.0, q), twist_q = mean_twist * iq;
  if (block == 0) {  // (kappa1, kappa2, U, V), intrinsic.hpp
    a(0, 2) = -q * q;
    a(0, 3) = -2.0 * twist_q;
    a(1, 2) = -2.0 * twist_q;
    a(1, 3) = q * q;
    a(2, 0) = bend * q * q;
    a(2, 1) = (1.0 - 2.0 * bend) * twist_q;
    a(2, 2) = -p_.eta1;
    a(3, 0) = (1.0 - 2.0 * bend) * twist_q;
    a(3, 1) = -bend * q * q;
    a(3, 3) = -p_.eta1;
  } else {  // (omega, lambda3)
    a(0, 1) = iq;
    a(1, 0) = iq;
    a(1, 1) = -p_.eta2;
  }
}

void IntrinsicRod::project(const SpectralGrid& grid, const space::Filament& f, State& u) const {
  f.orthonormalise(u);
  // The derivatives are first derivatives applied twice, which drop the Nyquist mode: nothing
  // controls it, so remove it (as the stiff symbols, zero there, assume). Its coefficient is
  // the alternating mean, so this needs no transform.
  const int n = grid.size();
  for (const FieldId id : {f.kappa1_id(), f.kappa2_id(), f.omega_id(), f.id(u_), f.id(v_), f.id(lambda3_)}) {
    auto field = u[id];
    double alternating = 0.0;
    for (int j = 0; j < n; ++j) alternating += j % 2 == 0 ? field[j] : -field[j];
    alternating /= n;
    for (int j = 0; j < n; ++j) field[j] -= j % 2 == 0 ? alternating : -alternating;
  }
}

void IntrinsicRod::save_state(CheckpointWriter& out) const { out.put("tension", tension_); }

void IntrinsicRod::load_state(CheckpointReader& in) { tension_ = in.get_reals("tension"); }

}  // namespace strand::kirchhoff
