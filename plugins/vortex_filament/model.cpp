// vortex_filament: n thin-core vortex filaments under the full Biot-Savart law, each closed or
// z-periodic (all alike), with circulation Gamma_i, core radius a ([model] core_radius) and core
// parameter Delta ([model] core_parameter): X_t is the velocity of biot_savart.hpp (README.md of
// this folder derives it and the stiff block below).
//
//   runner --model vortex_filament                                          # a ring (default.toml)
//   runner --model vortex_filament --config share/configs/vf_kelvin_waves.toml
//   runner --model vortex_filament --set model.formulation=cartesian-rk4 --set time.scheme=rk4
//          --set time.dt=1e-4                                                (one command line)
//
// Formulations ([model] formulation):
//   intrinsic (default): kappa1, kappa2, omega, L and the anchor per filament in the kernel's
//     equal-arclength frame (strand/geometry/frame3d.hpp), U = v . N1, V = v . N2, lambda3 = 0. The stiff
//     part per filament is the local term's (kappa1, kappa2) block with the wavenumber's
//     logarithm (README.md, (BS7)):
//       d/dt (kappa1, kappa2)^_k = beta(q) q^2 [[0, -1], [1, 0]] (kappa1, kappa2)^_k,
//       beta(q) = (Gamma / 4 pi) [ln(2 / (|q| a)) - gamma_E + 1/2 - Delta],  q = 2 pi k / L,
//     the small-scale limit of the full law (its Kelvin-wave dispersion); the nonlocal remainder
//     is explicit (the kernel forms it: full minus stiff).
//   cartesian-rk4: the points by explicit RK4 with the same velocity and the equal-arclength
//     tangential velocity: the independent reference, stiff like h^2 / ln(h / a).
// The far field ([model] summation): direct (every pair, the default) or tree (closed filaments:
// a Barnes-Hut treecode of order tree_order and opening angle tree_theta, the product rule within
// tree_band points; README.md, (BS9)).
// Filaments closer than max(run.meet_cores a, run.meet_fraction L/N) (two of them, or two parts
// of one: points whose chord is under half their arclength apart) stop the run naming the
// filaments, the place and the time: the thin-core model ends where the cores touch and would
// reconnect.
#include "strand/plugin/model.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "biot_savart.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/filament.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/time/scheme.hpp"
#include "treecode.hpp"

namespace strand::vortex_filament {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double euler_gamma = std::numbers::egamma;

Field row(const Eigen::Matrix3Xd& m, int d) { return m.row(d).transpose().array(); }

// One filament as the velocity and the diagnostics see it.
struct Shape {
  Eigen::Matrix3Xd points, xa, kb;  // X, dX/dalpha, kappa B
  Field kappa;
  double length = 0.0, closure = 0.0;
  space::Frame frame;  // intrinsic only
};

Shape intrinsic_shape(const SpectralGrid& grid, const space::Filament& f, const State& u) {
  space::Reconstruction rec = f.reconstruct(grid, u);
  Shape s;
  const Field k1 = f.kappa1(u), k2 = f.kappa2(u);
  s.kappa = (k1.square() + k2.square()).sqrt();
  s.length = f.length(u);
  s.xa = (s.length / grid.period()) * rec.frame.t;
  // kappa B = T x (kappa1 N1 - kappa2 N2) = kappa2 N1 + kappa1 N2 (frame of eq. (45)).
  s.kb = rec.frame.n1.array().rowwise() * k2.transpose();
  s.kb += (rec.frame.n2.array().rowwise() * k1.transpose()).matrix();
  s.points = std::move(rec.points);
  s.closure = rec.closure;
  s.frame = std::move(rec.frame);
  return s;
}

Shape cartesian_shape(const SpectralGrid& grid, const space::Filament& f, const State& u) {
  Shape s;
  s.points = f.points(grid, u);
  s.xa = curve_derivative(grid, s.points, f.shift(), 1);
  const Eigen::MatrixXd xaa = curve_derivative(grid, s.points, f.shift(), 2);
  s.kb.resize(3, grid.size());
  for (int j = 0; j < grid.size(); ++j) {
    const Eigen::Vector3d a = s.xa.col(j), b = xaa.col(j);
    s.kb.col(j) = a.cross(b) / std::pow(a.norm(), 3);  // X_s x X_ss
  }
  s.kappa = s.kb.colwise().norm().transpose().array();
  s.length = curve_length(grid, s.points, f.shift());
  return s;
}

}  // namespace

class VortexFilament final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    space::FilamentSet::declare(spec);
    space::FilamentSet::declare_key(spec, "circulation", ValueType::real, std::nullopt,
                                    "circulation Gamma of the filament (required; positive: vorticity along the "
                                    "direction of increasing a)");
    spec.set_default("time.scheme", std::string("cnlf")).doc += " (vortex_filament: cnlf)";
    spec.add("model.formulation", ValueType::string, std::string("intrinsic"),
             "intrinsic (kappa1-kappa2-omega-L per filament, the local term's (kappa1, kappa2) block implicit with "
             "its wavenumber's logarithm) or cartesian-rk4 (the points by explicit RK4; needs time.scheme = \"rk4\")")
        .one_of({"intrinsic", "cartesian-rk4"});
    spec.add("model.core_radius", ValueType::real, 1e-3, "core radius a of every filament").greater_than(0.0);
    spec.add("model.core_parameter", ValueType::real, 0.25,
             "core parameter Delta in the local term ln(2 delta / a) - Delta: 1/4 a solid (Rankine) core, 1/2 a "
             "hollow one")
        .at_least(0.0)
        .at_most(1.0);
    spec.add("model.images", ValueType::integer, 8LL,
             "z-periodic filaments: periodic images summed directly on each side, the rest as an integral with its "
             "first Euler-Maclaurin correction (remainder O(images^-5))")
        .at_least(1.0);
    spec.add("model.summation", ValueType::string, std::string("direct"),
             "direct (every pair, O(N^2)) or tree (a Barnes-Hut treecode of order model.tree_order and opening "
             "angle model.tree_theta, the product rule within model.tree_band points; closed filaments only)")
        .one_of({"direct", "tree"});
    spec.add("model.tree_order", ValueType::integer, static_cast<long long>(Summation{}.order),
             "summation = \"tree\": Taylor order p of a cluster's expansion (its relative error O(tree_theta^(p + 1)))")
        .at_least(0.0)
        .at_most(Treecode::max_order);
    spec.add("model.tree_theta", ValueType::real, Summation{}.theta,
             "summation = \"tree\": a cluster of radius r is expanded at distances over r / tree_theta")
        .greater_than(0.0)
        .at_most(0.9);
    spec.add("model.tree_band", ValueType::integer, static_cast<long long>(Summation{}.band),
             "summation = \"tree\": the product rule takes the filament's own kernel times a window of this many "
             "points each side (1 within tree_band / 4, 0 from 3 tree_band / 4), the trapezoidal rule the rest")
        .at_least(8.0);
    spec.add("run.meet_fraction", ValueType::real, 1.0,
             "the run stops when two filaments (or two parts of one) come closer than this many grid spacings L/N "
             "or run.meet_cores core radii, whichever is larger")
        .greater_than(0.0);
    spec.add("run.meet_cores", ValueType::real, 2.0,
             "the run stops when two filaments (or two parts of one) come closer than this many core radii a or "
             "run.meet_fraction grid spacings, whichever is larger")
        .greater_than(0.0);
  }

  void configure(const Config& config, const SpectralGrid& grid) override {
    grid_ = std::make_unique<SpectralGrid>(grid);
    cartesian_ = config.string("model.formulation") == "cartesian-rk4";
    space::FilamentFields fields;
    if (cartesian_) fields.kind = space::FilamentFields::Kind::cartesian;
    set_ = std::make_unique<space::FilamentSet>(config, grid, fields);
    core_ = {config.real("model.core_radius"), config.real("model.core_parameter")};
    meet_fraction_ = config.real("run.meet_fraction");
    meet_cores_ = config.real("run.meet_cores");
    Summation summation;
    summation.tree = config.string("model.summation") == "tree";
    summation.order = static_cast<int>(config.integer("model.tree_order"));
    summation.theta = config.real("model.tree_theta");
    summation.band = static_cast<int>(config.integer("model.tree_band"));
    sum_ = std::make_unique<BiotSavart>(grid.size(), grid.period(), core_,
                                        static_cast<int>(config.integer("model.images")), summation);

    // Every filament closed, or every one z-periodic with the same shift (0, 0, P): the images
    // of one filament are the images of all.
    const space::Filament& first = (*set_)[0];
    bool moving = false;
    for (const space::Filament& f : *set_) {
      const Eigen::Vector3d p = f.shift();
      if (p.x() != 0.0 || p.y() != 0.0)
        config.fail(f.key("shift"), "a vortex filament is closed or periodic along z: the shift must be (0, 0, P)");
      if (f.closed() != first.closed())
        config.fail(f.key("shift"), fmt::format("filament {} is {} and filament 1 {}: the filaments must be all "
                                                "closed or all z-periodic (the images are summed for all or none)",
                                                f.index() + 1, f.closed() ? "closed" : "z-periodic",
                                                first.closed() ? "closed" : "z-periodic"));
      if (p != first.shift())
        config.fail(f.key("shift"), fmt::format("every z-periodic filament must have the same shift (filament 1: "
                                                "(0, 0, {:g})): the images are one lattice",
                                                first.shift().z()));
      if (summation.tree && !f.closed())
        config.fail("model.summation", fmt::format("filament {} is z-periodic: the tree summation sums closed "
                                                   "filaments only (the periodic images need summation = \"direct\")",
                                                   f.index() + 1));
      gamma_.push_back(config.real(f.key("circulation")));
      moving = moving || gamma_.back() != 0.0;
    }
    if (!moving) config.fail(first.key("circulation"), "every filament has circulation 0: nothing would move");
    for (const space::Filament& f : *set_)
      located_.push_back(fmt::format("{}: {} = \"{}\"", config.where(f.key("x")), Config::shown(f.key("x")),
                                     config.string(f.key("x"))));
  }

  SchemeRequirement scheme_requirement() const override {
    return cartesian_ ? SchemeRequirement::explicit_only : SchemeRequirement::imex;
  }

  // The (kappa1, kappa2) block's eigenvalues +- i beta q^2 lie on the imaginary axis.
  std::optional<std::string> refuse_scheme(const ImexScheme& scheme, double, const SpectralGrid&) const override {
    if (scheme.explicit_rk() || scheme.imaginary_axis_stable) return std::nullopt;
    return fmt::format(
        "{} amplifies on part of the imaginary axis, where the local term's (kappa1, kappa2) block's eigenvalues "
        "+- i beta(q) q^2 lie: use cnlf (the default) or sbdf2",
        scheme.name);
  }

  std::shared_ptr<const StateLayout> layout() const override { return set_->layout(); }

  State initial_state() override {
    State u = set_->initial_state(*grid_);
    if (const auto met = meeting(evaluate(u)))
      throw InputError(fmt::format("{}: {} at t = 0", located_[static_cast<std::size_t>(met->second)], met->first));
    return u;
  }

  void rhs(double, const State& u, State& dudt) override {
    const Evaluation& e = evaluate(u);
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      if (cartesian_)
        cartesian_rates(f, e.shapes[i], e.induced.velocity[i], dudt);
      else
        intrinsic_rates(f, u, e.shapes[i], e.induced.velocity[i], dudt);
    }
  }

  std::vector<StiffBlock> stiff_blocks() const override {
    std::vector<StiffBlock> blocks;
    if (!cartesian_)
      for (const space::Filament& f : *set_) blocks.push_back({{f.kappa1_id(), f.kappa2_id()}});
    return blocks;
  }
  // a, Delta, then per filament its L and Gamma.
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override {
    parameters.push_back(core_.radius);
    parameters.push_back(core_.parameter);
    for (const space::Filament& f : *set_) {
      parameters.push_back(f.length(predicted));
      parameters.push_back(gamma_[static_cast<std::size_t>(f.index())]);
    }
  }
  // (BS7); mode 0 has q^2 ln(1/q) -> 0. Two first derivatives drop the Nyquist mode.
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    if (k == 0) return;
    const double q = std::abs((*set_)[block].wavenumber(*grid_, k, p[2 + 2 * block]));
    const double beta = p[3 + 2 * block] / (4.0 * pi) * (std::log(2.0 / (q * p[0])) - euler_gamma + 0.5 - p[1]);
    a(0, 1) = -beta * q * q;  // kappa1_t ~ beta kappa2_ss
    a(1, 0) = beta * q * q;   // kappa2_t ~ -beta kappa1_ss
  }

  void project(State& u) override { set_->project(u); }

  // Filaments (or two parts of one) meeting: the thin-core model's end, a reconnection the
  // model cannot follow; a physical event, not a blow-up.
  std::optional<StopEvent> event(double t, const State& u) const override {
    if (const auto met = meeting(evaluate(u), fmt::format(" at t = {:.6g}", t)))
      return StopEvent{"reconnection", met->first};
    return std::nullopt;
  }

  void declare_diagnostics(DiagnosticTable& table) override {
    filament_columns_.clear();
    for (const space::Filament& f : *set_) {
      FilamentColumns c;
      c.length = table.add(f.column(Diagnostic("L", Role::accuracy).means("length of the filament", "length")));
      c.kappa_max =
          table.add(f.column(Diagnostic("kappa_max", Role::accuracy, "kappa").means("largest curvature", "1/length")));
      if (!cartesian_)
        c.closure = table.add(f.column(
            Diagnostic("closure", Role::closure).means("how far the intrinsic variables fail to close the filament")));
      filament_columns_.push_back(c);
    }
    Columns& c = columns_;
    c.min_distance = table.add(Diagnostic("min_distance", Role::info)
                                   .means("closest approach of two filaments or two parts of one", "length"));
    // d/dt sum Gamma (1/2) oint X x dX = sum Gamma oint X_t x dX = 0 for a Hamiltonian, translation
    // invariant motion (README.md); over a period of z-periodic filaments its z-component is
    // sum Gamma (1/2) int (x dy - y dx) and x, y are sum Gamma int (y, -x) dz.
    c.impulse_x = table.add(Diagnostic("impulse_x", Role::invariant, "impulse").means("x component of the impulse"));
    c.impulse_y = table.add(Diagnostic("impulse_y", Role::invariant, "impulse").means("y component of the impulse"));
    c.impulse_z = table.add(Diagnostic("impulse_z", Role::invariant, "impulse").means("z component of the impulse"));
    if ((*set_)[0].closed())
      c.energy = table.add(Diagnostic("energy", Role::invariant).means("the thin-core model's Hamiltonian (BS6)"));
  }

  void measure(double, const State& u, Measurement& m) override {
    const Evaluation& e = evaluate(u);
    if (!cartesian_)
      for (const space::Filament& f : *set_)
        m.set(filament_columns_[static_cast<std::size_t>(f.index())].closure,
              e.shapes[static_cast<std::size_t>(f.index())].closure);
    if (!m.wanted(filament_columns_[0].length)) return;  // a watched step: only the closures
    const double h = grid_->spacing();
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      const Shape& s = e.shapes[i];
      m.set(filament_columns_[i].length, s.length);
      m.set(filament_columns_[i].kappa_max, s.kappa.maxCoeff());
      for (int j = 0; j < grid_->size(); ++j) {
        const Eigen::Vector3d x = s.points.col(j), xa = s.xa.col(j);
        if (f.closed()) {
          impulse += 0.5 * gamma_[i] * h * x.cross(xa);
        } else {
          impulse.x() += gamma_[i] * h * x.y() * xa.z();
          impulse.y() -= gamma_[i] * h * x.x() * xa.z();
          impulse.z() += 0.5 * gamma_[i] * h * (x.x() * xa.y() - x.y() * xa.x());
        }
      }
    }
    m.set(columns_.min_distance, e.induced.closest.distance);
    m.set(columns_.impulse_x, impulse.x());
    m.set(columns_.impulse_y, impulse.y());
    m.set(columns_.impulse_z, impulse.z());
    if ((*set_)[0].closed()) m.set(columns_.energy, sum_->energy(curves(e)));
  }

  std::vector<CurveGeometry> geometry(const State& u) override {
    const Evaluation& e = evaluate(u);
    std::vector<CurveGeometry> out;
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      const Shape& s = e.shapes[i];
      CurveGeometry g;
      g.name = f.name();
      g.points = s.points;
      g.closed = f.closed();
      g.point_data = {{"alpha", grid_->nodes()}, {"kappa", s.kappa}};
      if (!cartesian_) g.vector_data = {{"N1", s.frame.n1}, {"N2", s.frame.n2}};
      g.vector_data.emplace_back("velocity", e.induced.velocity[i]);
      out.push_back(std::move(g));
    }
    return out;
  }

 private:
  // The shapes and velocities of one state, kept for the next call with the same state.
  struct Evaluation {
    Eigen::ArrayXd state;
    std::vector<Shape> shapes;
    Induced induced;
    double spacing = 0.0;  // the smallest L_i / N
  };

  std::vector<FilamentCurve> curves(const Evaluation& e) const {
    std::vector<FilamentCurve> c;
    for (const space::Filament& f : *set_) {
      const Shape& s = e.shapes[static_cast<std::size_t>(f.index())];
      c.push_back({&s.points, &s.xa, &s.kb, f.shift(), gamma_[static_cast<std::size_t>(f.index())]});
    }
    return c;
  }

  const Evaluation& evaluate(const State& u) const {
    if (cache_.state.size() == u.data.size() && (cache_.state == u.data).all()) return cache_;
    cache_.state = u.data;
    cache_.shapes.clear();
    cache_.spacing = std::numeric_limits<double>::infinity();
    for (const space::Filament& f : *set_) {
      cache_.shapes.push_back(cartesian_ ? cartesian_shape(*grid_, f, u) : intrinsic_shape(*grid_, f, u));
      cache_.spacing = std::min(cache_.spacing, cache_.shapes.back().length / grid_->size());
    }
    cache_.induced = sum_->velocity(curves(cache_), meeting_limit(cache_));
    return cache_;
  }

  double meeting_limit(const Evaluation& e) const {
    return std::max(meet_cores_ * core_.radius, meet_fraction_ * e.spacing);
  }

  // The message of a meeting (and the filament to locate it by), or nothing.
  std::optional<std::pair<std::string, int>> meeting(const Evaluation& e, const std::string& when = {}) const {
    const Closest& c = e.induced.closest;
    const double limit = meeting_limit(e);
    if (c.distance >= limit) return std::nullopt;
    const std::string who = c.i == c.j ? fmt::format("two parts of filament {}", c.i + 1)
                                       : fmt::format("filaments {} and {}", c.i + 1, c.j + 1);
    return std::make_pair(
        fmt::format("reconnection: {} met{} at ({:.6g}, {:.6g}, {:.6g}), distance {:.3g} below max(run.meet_cores = "
                    "{:g} core radii, run.meet_fraction = {:g} grid spacings) = {:.3g}",
                    who, when, c.where.x(), c.where.y(), c.where.z(), c.distance, meet_cores_, meet_fraction_, limit),
        std::max(c.i, c.j));
  }

  void intrinsic_rates(const space::Filament& f, const State& u, const Shape& s, const Eigen::Matrix3Xd& v,
                       State& dudt) const {
    const int n = grid_->size();
    Field big_u(n), big_v(n);
    for (int j = 0; j < n; ++j) {
      big_u[j] = v.col(j).dot(s.frame.n1.col(j));
      big_v[j] = v.col(j).dot(s.frame.n2.col(j));
    }
    f.store(space::kinematics(*grid_, f.kappa1(u), f.kappa2(u), f.omega(u), f.length(u), big_u, big_v, Field::Zero(n),
                              f.anchor(u)),
            dudt);
  }

  // The normal velocity plus the equal-arclength tangential one, W_alpha = g |X_alpha| - mean
  // (frame3d.hpp with g = v . kappa N), so alpha labels the points as in the intrinsic formulation.
  void cartesian_rates(const space::Filament& f, const Shape& s, const Eigen::Matrix3Xd& v, State& dudt) const {
    const int n = grid_->size();
    Eigen::Matrix3Xd rate(3, n), tangent(3, n);
    Field g(n);
    for (int j = 0; j < n; ++j) {
      const double speed = s.xa.col(j).norm();
      const Eigen::Vector3d t = s.xa.col(j) / speed, w = v.col(j);
      rate.col(j) = w - w.dot(t) * t;
      tangent.col(j) = t;
      g[j] = rate.col(j).dot(t.cross(s.kb.col(j))) * -speed;  // kappa N = -T x kappa B
    }
    const Field w = grid_->antiderivative(g);
    for (int j = 0; j < n; ++j) rate.col(j) += w[j] * tangent.col(j);
    for (int d = 0; d < 3; ++d) dudt[f.point_id(d)] = row(rate, d);
  }

  std::unique_ptr<SpectralGrid> grid_;
  bool cartesian_ = false;
  std::unique_ptr<space::FilamentSet> set_;
  std::unique_ptr<BiotSavart> sum_;
  Core core_;
  std::vector<double> gamma_;
  double meet_fraction_ = 1.0, meet_cores_ = 2.0;
  std::vector<std::string> located_;  // "file:line: filament[i].x = ..." per filament
  struct FilamentColumns {
    DiagnosticId length, kappa_max, closure;
  };
  struct Columns {
    DiagnosticId min_distance, impulse_x, impulse_y, impulse_z, energy;
  };
  std::vector<FilamentColumns> filament_columns_;
  Columns columns_;
  mutable Evaluation cache_;
};

}  // namespace strand::vortex_filament

STRAND_REGISTER_MODEL(strand::vortex_filament::VortexFilament,
                      "thin-core vortex filaments under the full Biot-Savart law, the local term's (kappa1, kappa2) "
                      "block implicit with its wavenumber's logarithm (kappa1-kappa2-omega-L)",
                      strand_vortex_filament_default_toml)
