// Advances a model's state with an IMEX multistep scheme, an additive Runge-Kutta pair (or
// explicit rk4).
//
// Per step, at u^n: the model's full right-hand side F(u^n) and the stiff part A(u^n) u^n
// (applied per Fourier mode from the model's symbol) give the explicit remainder
// f = F - A u, so no model can forget a term. Scalars (L, anchors) have no stiff part and are
// stepped first, by the explicit half of the same scheme; A is then evaluated (from the model's
// stiff parameters, Model::stiff_parameters) at the new scalars and the last level's fields, and
// (a_0 I - dt c_0 A_k) uhat_k = rhat_k solved per mode and block.
// Until s history levels exist, steps are taken by extrapolated IMEX Euler (Aitken-Neville on
// 1, 2, .., p substeps), whose local error O(dt^{p+1}) keeps the scheme's order p.
// An additive Runge-Kutta step evaluates F, A u and f at each stage U_i; a stage's scalars are
// the explicit table's combination, A is evaluated at them (and the previous stage's fields) and
// (I - dt ai_ii A_k) Uhat_k = rhat_k solved per mode and block. The step's embedded error
// estimate dt sum_i (b_i - bhat_i) F(U_i) is kept for the step-size controller.
// A configured Fourier filter is applied to every field after each step (not to the stages), as
// after a step of that size (Filter::step); with an additive Runge-Kutta pair and
// Filter::in_stiff_part an exponential filter is instead the damping u_t = -Filter::rate(k) u of
// every mode, added to the stiff part and so integrated to the pair's order (a filter applied
// after each step is a first-order splitting: the result depends on the step sizes through it).
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/plugin/model.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"
#include "strand/time/scheme.hpp"

namespace strand {

// Throws std::logic_error (a model bug) if a block couples 0 or more than 4 fields, names a field
// the layout lacks, or shares a field with another block.
STRAND_API void check_stiff_blocks(const std::vector<StiffBlock>& blocks, const StateLayout& layout);

// The largest spectral-tail fraction (tail_fraction) over a state's fields, each field's energy
// floored at (1e-2 x the largest field amplitude)^2: a field that is zero up to round-off,
// noise or a small remainder whose tail the rest of the state sets (the velocities and spin of
// a rod coming to rest or in contact, kappa2 of a planar curve, a spin measured from a
// numerical frame) is not all tail.
STRAND_API double largest_tail_fraction(const SpectralGrid& grid, const State& u);

// The model's stiff symbols at a predicted state, as the stepper uses them: [block][mode k],
// zero at the Nyquist mode unless the block keeps it (for tests, checks and the Python module).
STRAND_API std::vector<std::vector<StiffMatrix>> stiff_symbols(const Model& model, const SpectralGrid& grid,
                                                               const State& predicted);

class STRAND_API Stepper {
 public:
  Stepper(Model& model, const SpectralGrid& grid, const ImexScheme& scheme, double dt, Filter filter = {});
  ~Stepper();

  // Advances u from t to t + dt.
  void step(State& u, double t);
  // Advances u from t to t + h with an embedded (additive Runge-Kutta) scheme; last_error()
  // then holds the step's local error estimate. A repeated call from the same u and t (a
  // rejected step retried) reuses the first stage.
  void step(State& u, double t, double h);
  const State& last_error() const { return error_; }
  // The model's full right-hand side F(t, u) (counted as an evaluation).
  State rate(double t, const State& u);
  // Right-hand-side evaluations (Model::rhs calls) so far.
  long rhs_evaluations() const { return rhs_evaluations_; }
  // Forgets the history (the next steps are start-up steps again).
  void reset();
  // The history as checkpoint records, and back (a restored stepper continues bit for bit).
  void save_history(CheckpointWriter& out) const;
  void load_history(CheckpointReader& in);
  double dt() const { return dt_; }
  const ImexScheme& scheme() const { return scheme_; }
  // Largest spectral-tail fraction over the fields of the last state produced.
  double last_tail_fraction() const { return last_tail_; }
  // Applies the stiff part: returns A(u) u for the fields (zero elsewhere), for tests.
  State stiff_part(const State& u) const;
  // The state-sized arrays a stepper of this scheme holds at once (history levels or stages of
  // three spectra each, the start-up table, scratch): the run's memory estimate.
  static int state_arrays(const ImexScheme& scheme);

 private:
  struct Level;  // one history level: spectra of u, f, A u; scalars and their rates
  // F, A u and f at u; u_hat (moved from), if given, is the spectrum u's fields are the inverse
  // transform of, so they need no forward transform.
  Level evaluate(const State& u, double t, Eigen::ArrayXcd* u_hat = nullptr);
  // (a0 I - c0dt A_k) uhat_k = rhs_k per mode and block, A prepared at u; fields outside every
  // block get rhs / a0.
  Eigen::ArrayXcd solve_modes(const Eigen::ArrayXcd& rhs_hat, double a0, double c0dt, const State& u) const;
  // The fields of a spectrum into u, filtered as after a step of size h.
  void to_fields(Eigen::ArrayXcd uhat, State& u, double h) const;
  void solve(const Eigen::ArrayXcd& rhs_hat, double a0, double c0dt, State& u, double h) const;
  // One step of the pair; `estimate`: also the error estimate (error_).
  void additive_rk(State& u, double t, double h, bool estimate);
  // additive_rk, then the projection (or, first same as last, the next step's first stage).
  void runge_kutta_pair(State& u, double t, double h, bool estimate);
  void multistep(const ImexScheme& s, const std::deque<Level>& history, double h, State& u) const;
  void extrapolated_start(State& u, double t);
  void runge_kutta(State& u, double t);
  void spectra(const State& u, Eigen::ArrayXcd& out) const;
  void apply_stiff(const State& u, const Eigen::ArrayXcd& uhat, Eigen::ArrayXcd& out) const;
  // The model's symbols, asked again only when its stiff parameters at u changed.
  void refresh_symbols(const State& u) const;
  // The per-mode solvers for (a0, c0dt) and the current symbols.
  void factorise(double a0, double c0dt) const;

  Model& model_;
  const SpectralGrid& grid_;
  ImexScheme scheme_;
  double dt_;
  Filter filter_;              // applied to every field's spectrum after each solve
  bool filter_in_stiff_part_;  // the exponential filter as a damping rate in A (additive_rk)
  // The filter's damping rate of mode k when it is part of the stiff part, else 0.
  double damping(int k) const { return filter_in_stiff_part_ ? filter_.rate(k, grid_.size()) : 0.0; }
  std::vector<StiffBlock> blocks_;
  // Memos of the const solves (not state: a copied or restored stepper recomputes them): the
  // symbols A_k of every block as the model last gave them, entry by entry over the modes, and
  // their per-mode solvers for one (a0, c0dt), the same for every stage of an ESDIRK pair and
  // every step of a fixed-step multistep scheme.
  struct ModeCoupling;  // one entry of a block's per-mode matrices (stepper.cpp)
  // Entry (i, j) of block b, whose fields are `fields`, with m modes per field (values unset).
  static ModeCoupling entry(std::size_t b, const std::vector<FieldId>& fields, Eigen::Index i, Eigen::Index j, int m);
  mutable std::vector<ModeCoupling> couplings_;                  // the symbols' entries (i, j) not 0 at some k
  mutable std::vector<ModeCoupling> solvers_;                    // every entry of every block's inverse
  mutable std::vector<double> parameters_, parameters_scratch_;  // the stiff parameters tabulated, and the last asked
  mutable bool symbols_valid_ = false, solvers_valid_ = false;
  mutable double solver_a0_ = 0.0, solver_c0dt_ = 0.0;
  std::deque<Level> history_;  // newest first
  std::vector<Level> stages_;  // additive_rk: the last step's stages
  State first_input_;          // additive_rk: the state (and time) stages_[0] was evaluated at
  double first_time_ = 0.0;
  bool first_valid_ = false;
  State scratch_, error_;
  long rhs_evaluations_ = 0;
  double last_tail_ = 0.0;
};

}  // namespace strand
