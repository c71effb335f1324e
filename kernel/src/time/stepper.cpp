#include "strand/time/stepper.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "strand/error.hpp"

namespace strand {

// One entry (i, j) of a block's per-mode matrices, over all modes k: the stiff symbol A_k or
// the solve's inverse, the field it maps from and the field it adds to (fields' spectra are
// contiguous in k, so the products run over k without a gather and vectorise).
struct Stepper::ModeCoupling {
  std::size_t block = 0;
  Eigen::Index row = 0, col = 0;  // the entry (i, j) in the block's matrix
  Eigen::Index to = 0, from = 0;  // offsets of the fields' spectra in the all-fields spectrum
  Eigen::ArrayXcd value;          // one per mode
};

Stepper::ModeCoupling Stepper::entry(std::size_t b, const std::vector<FieldId>& fields, Eigen::Index i, Eigen::Index j,
                                     int m) {
  ModeCoupling c;
  c.block = b;
  c.row = i;
  c.col = j;
  c.to = fields[static_cast<std::size_t>(i)].slot * static_cast<Eigen::Index>(m);
  c.from = fields[static_cast<std::size_t>(j)].slot * static_cast<Eigen::Index>(m);
  c.value.resize(m);
  return c;
}

namespace {
// out[to + k] += value[k] in[from + k] for every mode k, in real arithmetic: the complex product
// ar br - ai bi, ar bi + ai br (std::complex's, without its NaN check's library call).
void add_product(const Eigen::ArrayXcd& value, const std::complex<double>* in, std::complex<double>* out) {
  const auto* a = reinterpret_cast<const double*>(value.data());
  const auto* b = reinterpret_cast<const double*>(in);
  auto* o = reinterpret_cast<double*>(out);
  for (Eigen::Index k = 0; k < value.size(); ++k) {
    const double ar = a[2 * k], ai = a[2 * k + 1], br = b[2 * k], bi = b[2 * k + 1];
    o[2 * k] += ar * br - ai * bi;
    o[2 * k + 1] += ar * bi + ai * br;
  }
}
}  // namespace

struct Stepper::Level {
  Eigen::ArrayXcd u_hat, f_hat, g_hat;  // all fields' spectra: u, explicit remainder, A u
  Eigen::ArrayXd scalars, scalar_rates;
};

void check_stiff_blocks(const std::vector<StiffBlock>& blocks, const StateLayout& layout) {
  const auto nf = static_cast<int>(layout.fields.size());
  std::vector<int> owner(static_cast<std::size_t>(nf), -1);
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const auto& fields = blocks[b].fields;
    if (fields.empty() || fields.size() > 4)
      throw std::logic_error(fmt::format("stiff block {} couples {} fields; a block couples 1 to 4", b, fields.size()));
    for (const FieldId id : fields) {
      const int f = id.slot;
      if (f < 0 || f >= nf) throw std::logic_error(fmt::format("stiff block {} names field {} of {}", b, f, nf));
      auto& o = owner[static_cast<std::size_t>(f)];
      if (o >= 0)
        throw std::logic_error(fmt::format("stiff blocks {} and {} both contain field '{}'; blocks must not overlap", o,
                                           b, layout.fields[static_cast<std::size_t>(f)]));
      o = static_cast<int>(b);
    }
  }
}

Stepper::Stepper(Model& model, const SpectralGrid& grid, const ImexScheme& scheme, double dt, Filter filter)
    : model_(model),
      grid_(grid),
      scheme_(scheme),
      dt_(dt),
      filter_(filter),
      filter_in_stiff_part_(filter.in_stiff_part && scheme.additive_rk() && filter.kind == FilterKind::exponential &&
                            filter.step > 0.0),
      blocks_(model.stiff_blocks()) {
  check_stiff_blocks(blocks_, *model.layout());
  scratch_ = State(model.layout(), grid.size());
}

Stepper::~Stepper() = default;

void Stepper::reset() {
  history_.clear();
  first_valid_ = false;
  symbols_valid_ = false;
}

// Per level a section of its arrays; an additive pair whose last stage is the step also keeps
// its next first stage (so a restart evaluates no extra right-hand side).
void Stepper::save_history(CheckpointWriter& out) const {
  const auto put_level = [&](std::string_view key, const Level& lv) {
    CheckpointWriter level;
    level.put("u_hat", lv.u_hat);
    level.put("f_hat", lv.f_hat);
    level.put("g_hat", lv.g_hat);
    level.put("scalars", lv.scalars);
    level.put("scalar_rates", lv.scalar_rates);
    out.put_section(key, level.records());
  };
  out.put("levels", static_cast<std::int64_t>(history_.size()));
  for (const Level& lv : history_) put_level("level", lv);
  const bool first_stage = scheme_.additive_rk() && scheme_.ark->last_stage_is_step() && first_valid_;
  out.put("first_stage", std::int64_t{first_stage});
  if (!first_stage) return;
  out.put("first_time", first_time_);
  out.put("first_input", first_input_.data);
  put_level("first_level", stages_.front());
}

void Stepper::load_history(CheckpointReader& in) {
  const Eigen::Index spectrum = static_cast<Eigen::Index>(scratch_.field_count()) * grid_.modes();
  const Eigen::Index scalars = scratch_.scalars().size();
  const auto sized = [&](CheckpointReader& from, std::string_view key, auto array, Eigen::Index size) {
    if (array.size() != size)
      from.corrupt(fmt::format("history: '{}' holds {} values, this model and grid need {}", key, array.size(), size));
    return array;
  };
  const auto get_level = [&](std::string_view key) {
    CheckpointReader level = in.section(key);
    Level lv;
    lv.u_hat = sized(level, "u_hat", level.get_complexes("u_hat"), spectrum);
    lv.f_hat = sized(level, "f_hat", level.get_complexes("f_hat"), spectrum);
    lv.g_hat = sized(level, "g_hat", level.get_complexes("g_hat"), spectrum);
    lv.scalars = sized(level, "scalars", level.get_reals("scalars"), scalars);
    lv.scalar_rates = sized(level, "scalar_rates", level.get_reals("scalar_rates"), scalars);
    level.finish();
    return lv;
  };
  history_.clear();
  const std::int64_t levels = in.get_integer("levels");
  for (std::int64_t i = 0; i < levels; ++i) history_.push_back(get_level("level"));
  first_valid_ = in.get_integer("first_stage") != 0;
  if (!first_valid_) return;
  if (!scheme_.additive_rk()) in.corrupt("history: a first stage kept for a scheme that has none");
  first_time_ = in.get_real("first_time");
  first_input_ = scratch_;
  first_input_.data = sized(in, "first_input", in.get_reals("first_input"), scratch_.data.size());
  stages_.resize(static_cast<std::size_t>(scheme_.ark->stages));
  stages_.front() = get_level("first_level");
}

void Stepper::spectra(const State& u, Eigen::ArrayXcd& out) const {
  const int m = grid_.modes();
  out.resize(static_cast<Eigen::Index>(u.field_count()) * m);
  for (int f = 0; f < u.field_count(); ++f) grid_.forward(u.field(f), out.segment(static_cast<Eigen::Index>(f) * m, m));
}

namespace {
// Block b's symbol at every stored mode for the stiff parameters p; zero at the Nyquist mode (the
// last stored one, N being even) unless the block keeps it.
std::vector<StiffMatrix> tabulate(const Model& model, std::size_t b, const StiffBlock& block, int m,
                                  const std::vector<double>& p) {
  std::vector<StiffMatrix> symbol(static_cast<std::size_t>(m), StiffMatrix::Zero());
  const int modes = block.keeps_nyquist ? m : m - 1;
  for (int k = 0; k < modes; ++k) model.stiff_symbol(b, k, p, symbol[static_cast<std::size_t>(k)]);
  return symbol;
}
}  // namespace

std::vector<std::vector<StiffMatrix>> stiff_symbols(const Model& model, const SpectralGrid& grid,
                                                    const State& predicted) {
  std::vector<double> p;
  model.stiff_parameters(predicted, p);
  const std::vector<StiffBlock> blocks = model.stiff_blocks();
  std::vector<std::vector<StiffMatrix>> out;
  for (std::size_t b = 0; b < blocks.size(); ++b) out.push_back(tabulate(model, b, blocks[b], grid.modes(), p));
  return out;
}

void Stepper::refresh_symbols(const State& u) const {
  // The symbols are a pure function of the model's stiff parameters: tabulated again only when
  // one of them changed (the first call always tabulates).
  parameters_scratch_.clear();
  model_.stiff_parameters(u, parameters_scratch_);
  if (symbols_valid_ && parameters_scratch_ == parameters_) return;
  std::swap(parameters_, parameters_scratch_);
  const int m = grid_.modes();
  couplings_.clear();
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const std::vector<StiffMatrix> symbol = tabulate(model_, b, blocks_[b], m, parameters_);
    const auto& fields = blocks_[b].fields;
    const auto size = static_cast<Eigen::Index>(fields.size());
    for (Eigen::Index i = 0; i < size; ++i)
      for (Eigen::Index j = 0; j < size; ++j) {
        ModeCoupling c = entry(b, fields, i, j, m);
        bool nonzero = false;  // (a NaN counts: it must reach the solve and fail the step)
        for (int k = 0; k < m; ++k) {
          c.value[k] = symbol[static_cast<std::size_t>(k)](i, j);
          nonzero = nonzero || c.value[k] != 0.0;
        }
        if (nonzero) couplings_.push_back(std::move(c));
      }
  }
  symbols_valid_ = true;
  solvers_valid_ = false;
}

void Stepper::apply_stiff(const State& u, const Eigen::ArrayXcd& uhat, Eigen::ArrayXcd& out) const {
  const int m = grid_.modes();
  out = Eigen::ArrayXcd::Zero(uhat.size());
  if (filter_in_stiff_part_)
    for (int f = 0; f < u.field_count(); ++f)
      for (int k = 0; k < m; ++k) out[f * m + k] = -damping(k) * uhat[f * m + k];
  if (blocks_.empty()) return;
  refresh_symbols(u);
  for (const ModeCoupling& c : couplings_) add_product(c.value, uhat.data() + c.from, out.data() + c.to);
}

State Stepper::stiff_part(const State& u) const {
  Eigen::ArrayXcd uhat, ghat;
  spectra(u, uhat);
  apply_stiff(u, uhat, ghat);
  State out(u.layout_ptr(), u.size());
  const int m = grid_.modes();
  for (int f = 0; f < u.field_count(); ++f)
    grid_.inverse(ghat.segment(static_cast<Eigen::Index>(f) * m, m), out.field(f));
  return out;
}

State Stepper::rate(double t, const State& u) {
  State out(u.layout_ptr(), u.size());
  model_.rhs(t, u, out);
  ++rhs_evaluations_;
  return out;
}

Stepper::Level Stepper::evaluate(const State& u, double t, Eigen::ArrayXcd* u_hat) {
  model_.rhs(t, u, scratch_);
  ++rhs_evaluations_;
  Level lv;
  if (u_hat)
    lv.u_hat = std::move(*u_hat);
  else
    spectra(u, lv.u_hat);
  spectra(scratch_, lv.f_hat);
  apply_stiff(u, lv.u_hat, lv.g_hat);
  if (filter_in_stiff_part_) {  // the full rate F includes the filter's damping, which g_hat holds
    const int m = grid_.modes();
    for (int f = 0; f < u.field_count(); ++f)
      for (int k = 0; k < m; ++k) lv.f_hat[f * m + k] -= damping(k) * lv.u_hat[f * m + k];
  }
  lv.f_hat -= lv.g_hat;  // the explicit remainder f = full - A u
  lv.scalars = u.scalars();
  lv.scalar_rates = scratch_.scalars();
  return lv;
}

namespace {
// 1 / z in real arithmetic (std::complex's division handles infinities through a library call,
// which the per-mode solves of a stiff block do not need: z is a0 - dt c0 A_k, away from 0).
std::complex<double> reciprocal(std::complex<double> z) {
  const double n = z.real() * z.real() + z.imag() * z.imag();
  return {z.real() / n, -z.imag() / n};
}
}  // namespace

void Stepper::factorise(double a0, double c0dt) const {
  if (solvers_valid_ && a0 == solver_a0_ && c0dt == solver_c0dt_) return;
  const int m = grid_.modes();
  solvers_.clear();
  for (std::size_t b = 0; b < blocks_.size(); ++b) {
    const auto& fields = blocks_[b].fields;
    const auto size = static_cast<Eigen::Index>(fields.size());
    const std::size_t first = solvers_.size();
    for (Eigen::Index i = 0; i < size; ++i)
      for (Eigen::Index j = 0; j < size; ++j) solvers_.push_back(entry(b, fields, i, j, m));
    // The inverse of (a0 + c0dt d_k) I - c0dt A_k per mode: a reciprocal for one field, Cramer's
    // rule with one reciprocal of the determinant for two, Eigen's closed forms (cofactors, one
    // complex division) for three or four.
    std::vector<const ModeCoupling*> symbol;  // the block's entries of A_k
    for (const ModeCoupling& c : couplings_)
      if (c.block == b) symbol.push_back(&c);
    if (size == 1) {  // one field: the reciprocal, without the 4 x 4 matrices below
      Eigen::ArrayXcd& inverse = solvers_[first].value;
      for (int k = 0; k < m; ++k) {
        std::complex<double> lhs(a0 + c0dt * damping(k), 0.0);
        for (const ModeCoupling* c : symbol) lhs -= c0dt * c->value[k];
        inverse[k] = reciprocal(lhs);
      }
      continue;
    }
    for (int k = 0; k < m; ++k) {
      StiffMatrix lhs = (a0 + c0dt * damping(k)) * StiffMatrix::Identity();  // minus c0dt A_k:
      for (const ModeCoupling* c : symbol) lhs(c->row, c->col) -= c0dt * c->value[k];
      StiffMatrix inverse = StiffMatrix::Zero();
      if (size == 2) {
        const std::complex<double> r = reciprocal(lhs(0, 0) * lhs(1, 1) - lhs(0, 1) * lhs(1, 0));
        inverse(0, 0) = lhs(1, 1) * r;
        inverse(0, 1) = -lhs(0, 1) * r;
        inverse(1, 0) = -lhs(1, 0) * r;
        inverse(1, 1) = lhs(0, 0) * r;
      } else if (size == 3) {
        inverse.topLeftCorner<3, 3>() = lhs.topLeftCorner<3, 3>().inverse();
      } else {
        inverse = lhs.inverse();
      }
      for (Eigen::Index i = 0; i < size; ++i)
        for (Eigen::Index j = 0; j < size; ++j)
          solvers_[first + static_cast<std::size_t>(i * size + j)].value[k] = inverse(i, j);
    }
  }
  solver_a0_ = a0;
  solver_c0dt_ = c0dt;
  solvers_valid_ = true;
}

Eigen::ArrayXcd Stepper::solve_modes(const Eigen::ArrayXcd& rhs_hat, double a0, double c0dt, const State& u) const {
  const int m = grid_.modes();
  Eigen::ArrayXcd uhat = rhs_hat / a0;  // fields outside every block
  if (filter_in_stiff_part_)
    for (Eigen::Index f = 0; f < u.field_count(); ++f)
      for (int k = 0; k < m; ++k) uhat[f * m + k] = rhs_hat[f * m + k] / (a0 + c0dt * damping(k));
  if (blocks_.empty()) return uhat;
  refresh_symbols(u);  // u: the new scalars, the last level's fields
  factorise(a0, c0dt);
  for (const auto& b : blocks_)
    for (const FieldId f : b.fields) uhat.segment(static_cast<Eigen::Index>(f.slot) * m, m).setZero();
  for (const ModeCoupling& c : solvers_) add_product(c.value, rhs_hat.data() + c.from, uhat.data() + c.to);
  return uhat;
}

void Stepper::to_fields(Eigen::ArrayXcd uhat, State& u, double h) const {
  const int m = grid_.modes();
  for (int f = 0; f < u.field_count(); ++f) {
    auto spectrum = uhat.segment(static_cast<Eigen::Index>(f) * m, m);
    if (!filter_in_stiff_part_) filter_.apply(spectrum, grid_.size(), h);
    grid_.inverse(spectrum, u.field(f));
  }
}

void Stepper::solve(const Eigen::ArrayXcd& rhs_hat, double a0, double c0dt, State& u, double h) const {
  to_fields(solve_modes(rhs_hat, a0, c0dt, u), u, h);
}

void Stepper::multistep(const ImexScheme& s, const std::deque<Level>& history, double h, State& u) const {
  // history[j - 1] holds level n + 1 - j.
  const Level& newest = history.front();
  Eigen::ArrayXd scalars = Eigen::ArrayXd::Zero(newest.scalars.size());
  Eigen::ArrayXcd rhs = Eigen::ArrayXcd::Zero(newest.u_hat.size());
  for (int j = 1; j <= s.steps; ++j) {
    const Level& lv = history[static_cast<std::size_t>(j - 1)];
    const double a = s.a[static_cast<std::size_t>(j)], b = s.b[static_cast<std::size_t>(j)],
                 c = s.c[static_cast<std::size_t>(j)];
    if (a != 0.0) rhs -= a * lv.u_hat, scalars -= a * lv.scalars;
    if (b != 0.0) rhs += (h * b) * lv.f_hat, scalars += (h * b) * lv.scalar_rates;
    if (c != 0.0) rhs += (h * c) * lv.g_hat;
  }
  u.scalars() = scalars / s.a[0];  // explicit: scalars carry no stiff part
  solve(rhs, s.a[0], h * s.c[0], u, h);
}

int Stepper::state_arrays(const ImexScheme& scheme) {
  constexpr int level = 3;    // u_hat, f_hat, g_hat: a state's worth each
  constexpr int scratch = 2;  // scratch_, error_
  if (scheme.additive_rk()) return level * scheme.ark->stages + 1 + scratch;  // + first_input_
  if (scheme.explicit_rk()) return 5 + scratch;                               // k1 .. k4, v
  return level * scheme.steps + scheme.order + 1 + scratch;                   // + extrapolated_start's table and v
}

void Stepper::extrapolated_start(State& u, double t) {
  // Aitken-Neville extrapolation of IMEX Euler with n_j = j substeps, j = 1..p.
  const ImexScheme& euler = scheme_by_name("sbdf1");
  const int p = scheme_.order;
  std::vector<Eigen::ArrayXd> table(static_cast<std::size_t>(p));
  for (int j = 1; j <= p; ++j) {
    State v = u;
    const double h = dt_ / j;
    for (int i = 0; i < j; ++i) {
      // The first step from the start (p (p + 1) / 2 substeps, seconds at N = 2^20) is part of
      // the set-up: a stop request ends it (Interrupted), the start's checkpoint holding the state.
      if (history_.size() == 1) check_interrupt();
      std::deque<Level> one;
      one.push_back(i == 0 ? history_.front() : evaluate(v, t + i * h));
      multistep(euler, one, h, v);
      model_.project(v);
    }
    table[static_cast<std::size_t>(j - 1)] = v.data;
  }
  // table[i] becomes T_{i+1, k}; after column k, table[p-1] holds the order-(k+1) value.
  for (int k = 1; k < p; ++k)
    for (int j = p; j > k; --j) {
      auto& hi = table[static_cast<std::size_t>(j - 1)];
      const auto& lo = table[static_cast<std::size_t>(j - 2)];
      hi = hi + (hi - lo) / (static_cast<double>(j) / (j - k) - 1.0);
    }
  u.data = table[static_cast<std::size_t>(p - 1)];
}

void Stepper::runge_kutta(State& u, double t) {
  State k1(u.layout_ptr(), u.size()), k2 = k1, k3 = k1, k4 = k1, v = u;
  model_.rhs(t, u, k1);
  v.data = u.data + 0.5 * dt_ * k1.data;
  model_.rhs(t + 0.5 * dt_, v, k2);
  v.data = u.data + 0.5 * dt_ * k2.data;
  model_.rhs(t + 0.5 * dt_, v, k3);
  v.data = u.data + dt_ * k3.data;
  model_.rhs(t + dt_, v, k4);
  rhs_evaluations_ += 4;
  u.data += (dt_ / 6.0) * (k1.data + 2.0 * k2.data + 2.0 * k3.data + k4.data);
  if (filter_.kind != FilterKind::none) {
    Eigen::ArrayXcd uhat;
    spectra(u, uhat);
    to_fields(std::move(uhat), u, dt_);
  }
}

void Stepper::additive_rk(State& u, double t, double h, bool estimate) {
  const ArkTableau& tab = *scheme_.ark;
  const auto s = static_cast<std::size_t>(tab.stages);
  const bool fsal = tab.last_stage_is_step();
  stages_.resize(s);
  // A retried step (same state and time) has the same first stage, and so has the step after a
  // first-same-as-last one.
  // (Times within a few ulps match: the caller's t_n = t_0 + n dt need not be t_{n-1} + dt.)
  const bool same_time = std::abs(first_time_ - t) <=
                         8.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t), std::abs(first_time_));
  if (!(first_valid_ && same_time && first_input_.data.size() == u.data.size() &&
        (first_input_.data == u.data).all())) {
    stages_[0] = evaluate(u, t);
    first_input_ = u;
    first_time_ = t;
    first_valid_ = true;
  }
  const Level& first = stages_[0];
  const ArkTableau::Row& be = tab.explicit_b();
  State v = u;  // the stage state: its scalars are the stage's, its fields the previous stage's
  for (std::size_t i = 1; i < s; ++i) {
    Eigen::ArrayXcd rhs = first.u_hat;
    Eigen::ArrayXd scalars = first.scalars;
    for (std::size_t j = 0; j < i; ++j) {
      const double ae = h * tab.ae[i][j], ai = h * tab.ai[i][j];
      if (ae != 0.0) rhs += ae * stages_[j].f_hat, scalars += ae * stages_[j].scalar_rates;
      if (ai != 0.0) rhs += ai * stages_[j].g_hat;
    }
    v.scalars() = scalars;  // explicit: scalars carry no stiff part
    Eigen::ArrayXcd uhat = tab.ai[i][i] != 0.0 ? solve_modes(rhs, 1.0, h * tab.ai[i][i], v) : rhs;
    if (fsal && i + 1 == s) {
      // The last stage is u^{n+1}: filtered and projected as a step's result, and evaluated
      // there, so that evaluation is exactly the next step's first stage.
      to_fields(uhat, v, h);
      model_.project(v);
      stages_[i] = evaluate(v, t + tab.c[i] * h);
      continue;
    }
    const int m = grid_.modes();
    for (int f = 0; f < v.field_count(); ++f) {
      auto spectrum = uhat.segment(static_cast<Eigen::Index>(f) * m, m);
      grid_.inverse(spectrum, v.field(f));
      // The fields' spectrum is uhat but for what the inverse transform drops: no transform back.
      spectrum[0].imag(0.0);
      spectrum[m - 1].imag(0.0);
    }
    stages_[i] = evaluate(v, t + tab.c[i] * h, &uhat);
  }
  // u^{n+1} = u^n + h sum (be_i f + b_i A U)(U_i); the error estimate the same sum with the
  // differences of the weights and their embeddings.
  if (fsal) {
    u = v;
  } else {
    Eigen::ArrayXcd next = first.u_hat;
    Eigen::ArrayXd scalars = first.scalars;
    for (std::size_t i = 0; i < s; ++i) {
      const Level& lv = stages_[i];
      const double e = h * be[i], b = h * tab.b[i];
      if (e != 0.0) next += e * lv.f_hat, scalars += e * lv.scalar_rates;
      if (b != 0.0) next += b * lv.g_hat;
    }
    u.scalars() = scalars;
    to_fields(std::move(next), u, h);
  }
  if (!estimate) return;
  const ArkTableau::Row& behat = tab.explicit_bhat();
  Eigen::ArrayXcd err = Eigen::ArrayXcd::Zero(first.u_hat.size());
  Eigen::ArrayXd scalar_err = Eigen::ArrayXd::Zero(first.scalars.size());
  for (std::size_t i = 0; i < s; ++i) {
    const Level& lv = stages_[i];
    const double e = h * (be[i] - behat[i]), d = h * (tab.b[i] - tab.bhat[i]);
    if (e != 0.0) err += e * lv.f_hat, scalar_err += e * lv.scalar_rates;
    if (d != 0.0) err += d * lv.g_hat;
  }
  // The filter is linear and applied to both solutions, so the kept step's error estimate is
  // the filtered difference: the controller does not chase modes the filter removes.
  error_ = State(u.layout_ptr(), u.size());
  to_fields(std::move(err), error_, h);
  error_.scalars() = scalar_err;
}

void Stepper::step(State& u, double t, double h) {
  if (!scheme_.embedded()) throw std::logic_error(fmt::format("Stepper: {} has no variable-step form", scheme_.name));
  runge_kutta_pair(u, t, h, true);
}

void Stepper::runge_kutta_pair(State& u, double t, double h, bool estimate) {
  additive_rk(u, t, h, estimate);
  if (!scheme_.ark->last_stage_is_step()) {
    model_.project(u);
  } else {
    // additive_rk projected u (its last stage); the next step starts from its evaluation.
    stages_.front() = std::move(stages_.back());
    first_input_ = u;
    first_time_ = t + h;
    first_valid_ = true;
  }
  last_tail_ = largest_tail_fraction(grid_, u);
}

void Stepper::step(State& u, double t) {
  if (scheme_.additive_rk()) {
    runge_kutta_pair(u, t, dt_, false);  // fixed step: no error estimate
    return;
  }
  if (scheme_.explicit_rk()) {
    runge_kutta(u, t);
  } else {
    history_.push_front(evaluate(u, t));
    if (history_.size() > static_cast<std::size_t>(scheme_.steps)) history_.pop_back();
    if (history_.size() < static_cast<std::size_t>(scheme_.steps))
      extrapolated_start(u, t);
    else
      multistep(scheme_, history_, dt_, u);
  }
  model_.project(u);
  last_tail_ = largest_tail_fraction(grid_, u);
}

double largest_tail_fraction(const SpectralGrid& grid, const State& u) {
  const int m = grid.modes();
  const Eigen::Index start = (3 * (m - 1)) / 4;  // k > 3N/8, as tail_fraction
  std::vector<double> total(static_cast<std::size_t>(u.field_count())), tail(total.size());
  Spectrum hat(m);
  double largest = 0.0;
  for (int f = 0; f < u.field_count(); ++f) {
    grid.forward(u.field(f), hat);
    total[static_cast<std::size_t>(f)] = hat.abs2().sum();
    tail[static_cast<std::size_t>(f)] = hat.tail(m - start).abs2().sum();
    largest = std::max(largest, total[static_cast<std::size_t>(f)]);
  }
  // A field below 1e-2 of the largest field's amplitude is measured against that level, not its
  // own. Such a field inherits its tail from the rest of the state: the spin of a rod coming to
  // rest (Fig. 16 at eta1 = 15.2: amplitude 8e-5 of kappa's, its tail 5e-6 absolute), or of a rod
  // whose contact forces leave tails of 1e-4 of kappa in every field (Fig. 15 at eta2 = 2:
  // spin 2e-3 of kappa's with a tail of 4e-4, 5 % of its own amplitude, the rod neither growing
  // nor blowing up). A genuine instability grows past tail_limit x 1e-2 of the state's scale
  // within a few tens of steps of passing tail_limit of the small field.
  const double floor = 1e-4 * largest + 1e-20;
  double worst = 0.0;
  for (std::size_t f = 0; f < total.size(); ++f) worst = std::max(worst, std::sqrt(tail[f] / (total[f] + floor)));
  return worst;
}

}  // namespace strand
