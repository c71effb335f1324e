// klein_majda: interacting nearly parallel vortex filaments (paper Sec. 5, 7.6); the equations,
// their variants and the formulations are in model.hpp, the interaction in strand/forces/interaction.hpp.
//
//   runner --model klein_majda                                     # the paper's pair (fig17.toml)
//   runner --model klein_majda --config share/configs/bundle.toml   # three co-rotating filaments
//   runner --model klein_majda --set model.partner=alpha --set model.distance=3d
//   runner --model klein_majda --set model.formulation=cartesian-rk4 --set time.scheme=rk4
//          --set grid.N=128 --set time.dt=2e-5 --set time.t_end=0.2    (one command line)
//
// Diagnostics: per filament L, kappa_max, closure; min_distance (the smallest partner distance D
// over all pairs) with its height min_distance_z and filaments min_distance_i, _j; and the
// invariants of the system (derived in README.md of this folder): impulse (the centre of
// vorticity sum Gamma_i int (x_i, y_i) dz_i, or (1/2) sum Gamma_i oint X_i x dX_i for closed
// filaments), angular_impulse sum Gamma_i int (x_i^2 + y_i^2) dz_i and the Hamiltonian. They are
// exact invariants (role invariant) when the interaction pairs points at equal height (partner =
// "z") or there is one filament; otherwise they are reported as info. Filaments that meet (D
// below run.meet_fraction grid spacings) end the run as the event filaments_met (exit 0, status
// "event"), naming the filaments, t and z.
#include "model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "strand/geometry/curve.hpp"
#include "strand/plugin/model.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/time/scheme.hpp"

namespace strand::klein_majda {

namespace {

Field row(const Eigen::Matrix3Xd& m, int d) { return m.row(d).transpose().array(); }

std::string vector_text(const Eigen::Vector3d& v) { return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z()); }

}  // namespace

class KleinMajda final : public Model {
 public:
  void declare(ConfigSpec& spec) const override {
    space::FilamentSet::declare(spec);
    space::FilamentSet::declare_key(spec, "circulation", ValueType::real, std::nullopt,
                                    "circulation Gamma of the filament (required; sign = sense of rotation about "
                                    "the filament's direction of increasing a)");
    spec.set_default("time.scheme", std::string("cnlf")).doc += " (klein_majda: cnlf, eq. (109))";
    spec.add("model.formulation", ValueType::string, std::string("intrinsic"),
             "intrinsic (kappa1-kappa2-omega-L per filament, the self-induction's Schroedinger-like block implicit) "
             "or cartesian-rk4 (the points evolved directly by explicit RK4; needs time.scheme = \"rk4\")")
        .one_of({"intrinsic", "cartesian-rk4"});
    spec.add("model.self", ValueType::string, std::string("kappaB"),
             "self-induction: kappaB (Gamma kappa B, local induction, eq. (81)) or asymptotic (Gamma t0 x X_zz, the "
             "Klein-Majda-Damodaran form psi_t = i Gamma psi_zz; z-periodic filaments only)")
        .one_of({"kappaB", "asymptotic"});
    forces_.declare(spec);  // model.partner, model.distance
    spec.add("run.meet_fraction", ValueType::real, 1.0,
             "the filaments meet (the run ends: the event filaments_met, exit 0) when the partner distance falls below "
             "this many grid "
             "spacings L/N (the smallest filament's)")
        .greater_than(0.0);
  }

  void configure(const Config& config, const SpectralGrid& grid) override {
    grid_ = std::make_unique<SpectralGrid>(grid);
    const std::string name = config.string("model.formulation");
    cartesian_ = name == "cartesian-rk4";
    if (cartesian_)
      formulation_ = std::make_unique<CartesianFilaments>();
    else
      formulation_ = std::make_unique<IntrinsicFilaments>();
    self_ = config.string("model.self") == "asymptotic" ? Self::asymptotic : Self::kappa_b;
    forces_.configure(config);
    meet_fraction_ = config.real("run.meet_fraction");
    set_ = std::make_unique<space::FilamentSet>(config, grid, formulation_->fields());

    // Every filament closed, or every one z-periodic with the same shift (0, 0, P).
    const space::Filament& first = (*set_)[0];
    bool any_circulation = false;
    for (const space::Filament& f : *set_) {
      const Eigen::Vector3d p = f.shift();
      if (p.x() != 0.0 || p.y() != 0.0)
        config.fail(f.key("shift"),
                    "a vortex filament is closed or periodic along t0 = (0, 0, 1): the shift must be (0, 0, P)");
      if (p != first.shift())
        config.fail(f.key("shift"),
                    fmt::format("every filament must have the same period (filament 1: shift {}); the interaction "
                                "pairs the filaments point by point",
                                first.closed() ? std::string("none, closed") : vector_text(first.shift())));
      gamma_.push_back(config.real(f.key("circulation")));
      any_circulation = any_circulation || gamma_.back() != 0.0;
    }
    if (!any_circulation) config.fail(first.key("circulation"), "every filament has circulation 0: nothing would move");
    if (first.closed()) {
      if (self_ == Self::asymptotic)
        config.fail("model.self",
                    "the asymptotic self-induction needs filaments that are graphs over z (z-periodic, "
                    "shift (0, 0, P)); these are closed: use self = \"kappaB\"");
      if (interaction_.law().partner == interaction::Partner::z && set_->size() > 1)
        config.fail("model.partner",
                    "partner = \"z\" needs filaments that are graphs over z (z-periodic, shift "
                    "(0, 0, P)); these are closed: use partner = \"alpha\"");
    }
    exact_ = set_->size() == 1 || interaction_.law().partner == interaction::Partner::z;

    // Where each filament is written, for initial_state's check that no two touch.
    // Where each filament is written, for initial_state's check that no two touch: its formula,
    // file or points, whichever form the kernel's reader took.
    for (const space::Filament& f : *set_) {
      const std::string form = config.has(f.key("x")) ? "x" : config.has(f.key("file")) ? "file" : "points";
      const std::string key = f.key(form);
      located_.push_back(form == "points" ? fmt::format("{}: {}", config.where(key), Config::shown(key))
                                          : fmt::format("{}: {} = \"{}\"", config.where(key), Config::shown(key),
                                                        shortened(config.string(key))));
    }
  }

  SchemeRequirement scheme_requirement() const override {
    return cartesian_ ? SchemeRequirement::explicit_only : SchemeRequirement::imex;
  }

  std::optional<std::string> refuse_scheme(const ImexScheme& scheme, double dt,
                                           const SpectralGrid& grid) const override {
    if (scheme.explicit_rk()) return std::nullopt;
    double y = 0.0;  // dt c q^2 at the highest mode, over the filaments
    for (const space::Filament& f : *set_) {
      Eigen::MatrixXd x(3, grid.size());
      for (int j = 0; j < grid.size(); ++j) x.col(j) = f.formula()(grid.nodes()[j]);
      const double q = f.wavenumber(grid, grid.size() / 2 - 1, curve_length(grid, x, f.shift()));
      y = std::max(y, dt * std::abs(gamma_[static_cast<std::size_t>(f.index())]) * q * q);
    }
    // Measured on the paper's pair (fig17.toml, N = 1024; share/report/klein_majda/README.md):
    // sbdf4 blows up after ~160 steps at dt = 0.00125, 0.000625 and 0.0003125 alike (the band
    // of growing modes moves with dt), sbdf3 at t = 0.68; cnab2 at t = 0.71, 0.59, 0.47 for those
    // dt (earlier the smaller dt, so per step); cnlf, sbdf2 (and sbdf1) reach the collapse.
    if (!scheme.imaginary_axis_stable)
      return fmt::format(
          "{} amplifies on part of the imaginary axis (SBDF3: y < 1.94, SBDF4: y < 4.71) and the self-induction's "
          "(kappa1, kappa2) block is dispersive, +- i Gamma q^2: at dt = {:g} its modes span y = dt Gamma q^2 up to "
          "{:.3g}, through that band (measured on fig17.toml: sbdf4 blows up after ~160 steps at any dt); use cnlf",
          scheme.name, dt, y);
    // A Crank-Nicolson implicit part (no stiff decay) with an explicit part that is weakly
    // unstable on the whole imaginary axis (cnab2's AB2): the stiff modes stay undamped and the
    // extrapolated remainder that couples to them grows. cnlf's leapfrog is neutral there.
    if (!scheme.stiff_decay && scheme.explicit_imaginary_limit == 0.0)
      return fmt::format(
          "{} leaves the stiff (kappa1, kappa2) modes undamped (Crank-Nicolson, y up to {:.3g} at dt = {:g}) and "
          "extrapolates the explicit remainder that couples to them: measured on fig17.toml it blows up before the "
          "collapse, the sooner the smaller dt (t = 0.71, 0.59, 0.47 at dt = 0.00125, 0.000625, 0.0003125); use cnlf "
          "(leapfrog is neutral there) or sbdf2",
          scheme.name, y, dt);
    return std::nullopt;
  }

  std::shared_ptr<const StateLayout> layout() const override { return set_->layout(); }
  State initial_state() override {
    State u = set_->initial_state(*grid_);
    if (set_->size() > 1) {
      const Evaluation& e = evaluate(u);
      const interaction::Separation& s = e.induced.closest;
      if (!(s.distance >= meet_fraction_ * e.spacing))
        throw InputError(fmt::format(
            "{}: filaments {} and {} touch at t = 0: distance {:.3g} at z = {:.6g}, below run.meet_fraction = {:g} "
            "grid spacings ({:.3g})",
            located_[static_cast<std::size_t>(std::max(s.i, s.j))], s.i + 1, s.j + 1, s.distance, s.z, meet_fraction_,
            meet_fraction_ * e.spacing));
    }
    return u;
  }

  void rhs(double, const State& u, State& dudt) override {
    const Evaluation& e = evaluate(u);
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      formulation_->rates(*grid_, f, u, e.shapes[i], e.induced.velocity[i], gamma_[i], self_, dudt);
    }
  }

  std::vector<StiffBlock> stiff_blocks() const override {
    std::vector<StiffBlock> blocks;
    if (formulation_->intrinsic())
      for (const space::Filament& f : *set_) blocks.push_back({{f.kappa1_id(), f.kappa2_id()}});
    return blocks;
  }
  // Per filament: its L (in q) and the frozen coefficient of its (kappa1, kappa2) block (model.hpp).
  void stiff_parameters(const State& predicted, std::vector<double>& parameters) const override {
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      const double length = f.length(predicted);
      parameters.push_back(length);
      parameters.push_back(self_ == Self::kappa_b ? gamma_[i] : gamma_[i] * length / std::abs(f.shift().z()));
    }
  }
  // The first derivatives applied twice drop the Nyquist mode (the kernel leaves it out).
  void stiff_symbol(std::size_t block, int k, const std::vector<double>& p, StiffMatrix& a) const override {
    const double q = (*set_)[block].wavenumber(*grid_, k, p[2 * block]);
    const double c = p[2 * block + 1] * q * q;
    a(0, 1) = -c;  // kappa1_t ~ Gamma kappa2_ss
    a(1, 0) = c;   // kappa2_t ~ -Gamma kappa1_ss
  }

  void project(State& u) override { set_->project(u); }
  void save_state(CheckpointWriter& out) const override { forces_.save_state(out); }
  void load_state(CheckpointReader& in) override { forces_.load_state(in); }

  std::optional<std::string> breakdown(const State& u) const override {
    if (set_->size() < 2) return std::nullopt;
    const Evaluation& e = evaluate(u);
    if (interaction_.law().partner == interaction::Partner::z)
      for (const space::Filament& f : *set_) {
        const Eigen::Matrix3Xd& xa = e.shapes[static_cast<std::size_t>(f.index())].xa;
        Eigen::Index j = 0;
        const double rise = (f.shift().z() > 0.0 ? row(xa, 2) : Field(-row(xa, 2))).minCoeff(&j);
        if (!(rise > 0.0))
          return fmt::format(
              "filament {} is no longer a graph over z (z turns back at alpha = {:.4g}, z = {:.6g}): the partner "
              "at equal height (model.partner = \"z\") is undefined",
              f.index() + 1, grid_->nodes()[j], e.shapes[static_cast<std::size_t>(f.index())].points(2, j));
      }
    return std::nullopt;
  }

  // The collapse the paper's pair is meant to reach (Sec. 7.6): a physical end, not a blow-up.
  std::optional<StopEvent> event(double t, const State& u) const override {
    if (set_->size() < 2) return std::nullopt;
    const Evaluation& e = evaluate(u);
    const interaction::Separation& s = e.induced.closest;
    if (s.distance >= meet_fraction_ * e.spacing) return std::nullopt;
    return StopEvent{"filaments_met",
                     fmt::format("filaments {} and {} met at t = {:.6g} (z = {:.6g}; distance {:.3g}, below "
                                 "run.meet_fraction = {:g} grid spacings, {:.3g})",
                                 s.i + 1, s.j + 1, t, s.z, s.distance, meet_fraction_, meet_fraction_ * e.spacing)};
  }

  void declare_diagnostics(DiagnosticTable& table) override {
    filament_columns_.clear();
    for (const space::Filament& f : *set_) {
      FilamentColumns c;
      c.length = table.add(f.column(Diagnostic("L", Role::accuracy).means("length of the filament", "length")));
      c.kappa_max =
          table.add(f.column(Diagnostic("kappa_max", Role::accuracy, "kappa").means("largest curvature", "1/length")));
      if (formulation_->intrinsic())
        // Watched every step (the default), at no cost: the shapes are the next right-hand side's
        // (evaluate() keeps them).
        c.closure = table.add(f.column(
            Diagnostic("closure", Role::closure).means("how far the intrinsic variables fail to close the filament")));
      filament_columns_.push_back(c);
    }
    Columns& c = columns_;
    forces_.declare_diagnostics(table);  // min_distance and its pair, with more than one filament
    // The impulse's components drift relative to the largest of them (one may start at 0).
    const Role role = exact_ ? Role::invariant : Role::info;
    c.impulse_x = table.add(Diagnostic("impulse_x", role, "impulse").means("x component of the impulse"));
    c.impulse_y = table.add(Diagnostic("impulse_y", role, "impulse").means("y component of the impulse"));
    if ((*set_)[0].closed()) {
      c.impulse_z = table.add(Diagnostic("impulse_z", role, "impulse").means("z component of the impulse"));
      if (set_->size() == 1) c.hamiltonian = table.add(Diagnostic("hamiltonian", role).means("the Hamiltonian"));
    } else {
      c.angular_impulse =
          table.add(Diagnostic("angular_impulse", role, "impulse").means("sum Gamma int (x^2 + y^2) dz"));
      c.hamiltonian = table.add(Diagnostic("hamiltonian", role).means("the Hamiltonian"));
    }
  }

  void measure(double, const State& u, Measurement& m) override {
    const Evaluation& e = evaluate(u);
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      if (formulation_->intrinsic()) m.set(filament_columns_[i].closure, e.shapes[i].closure);
    }
    if (!m.wanted(filament_columns_[0].length)) return;  // a watched step: only the closures
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      m.set(filament_columns_[i].length, e.shapes[i].length);
      m.set(filament_columns_[i].kappa_max, e.shapes[i].kappa.maxCoeff());
    }
    const Columns& c = columns_;
    interaction_.measure(e.induced.closest, m);
    const double h = grid_->spacing();
    Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
    double angular = 0.0, hamiltonian = 0.0;
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      const Shape& s = e.shapes[i];
      const Field za = row(s.xa, 2);
      if (f.closed()) {
        // (1/2) oint X x dX: the impulse of a closed filament (conserved by local induction).
        for (int j = 0; j < grid_->size(); ++j) impulse += 0.5 * gamma_[i] * h * s.points.col(j).cross(s.xa.col(j));
        hamiltonian += gamma_[i] * gamma_[i] * s.length;
      } else {
        const Field x = row(s.points, 0), y = row(s.points, 1);
        impulse.x() += gamma_[i] * h * (x * za).sum();
        impulse.y() += gamma_[i] * h * (y * za).sum();
        angular += gamma_[i] * h * ((x.square() + y.square()) * za).sum();
        // Self part of the Hamiltonian: Gamma^2 L (kappaB), (Gamma^2 / 2) int |psi_z|^2 dz (asymptotic).
        if (self_ == Self::kappa_b)
          hamiltonian += gamma_[i] * gamma_[i] * s.length;
        else
          hamiltonian += 0.5 * gamma_[i] * gamma_[i] * h * ((row(s.xa, 0).square() + row(s.xa, 1).square()) / za).sum();
        // - sum_{i<j} Gamma_i Gamma_j int ln D_ij^2 dz at equal height.
        for (std::size_t j = i + 1; j < set_->size(); ++j) {
          const Eigen::Matrix3Xd p = partner_at_height(s.points, e.shapes[j].points, (*set_)[j].shift());
          const Field d2 = (row(s.points, 0) - row(p, 0)).square() + (row(s.points, 1) - row(p, 1)).square();
          hamiltonian -= gamma_[i] * gamma_[j] * h * (d2.log() * za).sum();
        }
      }
    }
    m.set(c.impulse_x, impulse.x());
    m.set(c.impulse_y, impulse.y());
    if ((*set_)[0].closed()) {
      m.set(c.impulse_z, impulse.z());
      if (set_->size() == 1) m.set(c.hamiltonian, hamiltonian);
    } else {
      m.set(c.angular_impulse, angular);
      m.set(c.hamiltonian, hamiltonian);
    }
  }

  std::vector<CurveGeometry> geometry(const State& u) override {
    const Evaluation& e = evaluate(u);
    std::vector<CurveGeometry> curves;
    for (const space::Filament& f : *set_) {
      const auto i = static_cast<std::size_t>(f.index());
      const Shape& s = e.shapes[i];
      CurveGeometry g;
      g.name = f.name();
      g.points = s.points;
      g.closed = f.closed();
      g.point_data = {{"alpha", grid_->nodes()}, {"kappa", s.kappa}};
      if (formulation_->intrinsic()) {
        g.point_data.insert(g.point_data.end(), {{"kappa1", s.kappa1}, {"kappa2", s.kappa2}, {"omega", s.omega}});
        g.vector_data = {{"N1", s.frame.n1}, {"N2", s.frame.n2}};
      }
      g.vector_data.emplace_back("induced", e.induced.velocity[i]);
      curves.push_back(std::move(g));
    }
    return curves;
  }

 private:
  // The shapes and induced velocities of one state, kept for the next call with the same state
  // (the stepper's right-hand side after breakdown and diagnostics have seen the new state).
  struct Evaluation {
    Eigen::ArrayXd state;
    std::vector<Shape> shapes;
    Induced induced;
    double spacing = 0.0;  // the smallest L_i / N
  };

  std::vector<FilamentPoints> inputs(const std::vector<Eigen::Matrix3Xd>& points) const {
    std::vector<FilamentPoints> in;
    for (const space::Filament& f : *set_)
      in.push_back(
          {&points[static_cast<std::size_t>(f.index())], f.shift(), gamma_[static_cast<std::size_t>(f.index())]});
    return in;
  }

  const Evaluation& evaluate(const State& u) const {
    if (cache_.state.size() == u.data.size() && (cache_.state == u.data).all()) return cache_;
    cache_.state = u.data;
    cache_.shapes.clear();
    cache_.spacing = std::numeric_limits<double>::infinity();
    std::vector<Eigen::Matrix3Xd> points;
    for (const space::Filament& f : *set_) {
      cache_.shapes.push_back(formulation_->shape(*grid_, f, u));
      points.push_back(cache_.shapes.back().points);
      cache_.spacing = std::min(cache_.spacing, cache_.shapes.back().length / grid_->size());
    }
    cache_.induced = interaction_.induced(inputs(points));
    return cache_;
  }

  std::unique_ptr<SpectralGrid> grid_;
  bool cartesian_ = false;
  std::unique_ptr<Formulation> formulation_;
  std::unique_ptr<space::FilamentSet> set_;
  std::vector<double> gamma_;
  struct FilamentColumns {
    DiagnosticId length, kappa_max, closure;
  };
  struct Columns {
    DiagnosticId impulse_x, impulse_y, impulse_z, angular_impulse, hamiltonian;
  };
  std::vector<FilamentColumns> filament_columns_;
  Columns columns_;
  Self self_ = Self::kappa_b;
  // The shared term the filaments use (strand/forces): its keys, columns and checkpoint section.
  Forces forces_;
  FilamentInteraction& interaction_ = forces_.use<FilamentInteraction>();
  double meet_fraction_ = 0.5;
  bool exact_ = false;                // whether impulse, angular impulse and Hamiltonian are exact invariants
  std::vector<std::string> located_;  // "file:line: filament[i].x = ..." per filament
  mutable Evaluation cache_;
};

}  // namespace strand::klein_majda

STRAND_REGISTER_MODEL(strand::klein_majda::KleinMajda,
                      "interacting vortex filaments X_t = Gamma kappa B + sum 2 Gamma_j t0 x (X - X_j*) / D^2 "
                      "(kappa1-kappa2-omega-L, paper Sec. 5, 7.6)",
                      strand_klein_majda_default_toml)
