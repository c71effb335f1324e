// IMEX schemes as data: linear multistep schemes, additive Runge-Kutta pairs and the explicit
// rk4 reference.
//
// A multistep (s-step) scheme solves
//   sum_{j=0..s} a_j u^{n+1-j} = dt sum_{j=1..s} b_j f(u^{n+1-j}) + dt sum_{j=0..s} c_j A u^{n+1-j}
// where A is the model's stiff linear part (block-diagonal in Fourier space) and f = full - A u
// the explicit remainder. An additive Runge-Kutta pair (Kennedy & Carpenter 2003) computes
// stages U_i = u^n + dt sum_{j<i} (ae_ij f(U_j) + ai_ij A U_j) + dt ai_ii A U_i and
// u^{n+1} = u^n + dt sum_i (be_i f + b_i A U)(U_i), be = b but for the ARS pairs (Ascher, Ruuth
// & Spiteri 1997), whose explicit weights differ; the embedded weights (behat, bhat) give a
// solution of one order less, and the difference of the two is the local error estimate. "rk4" is the classical
// explicit Runge-Kutta method on the full right-hand side, for the Cartesian reference
// formulations.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "strand/api.hpp"

namespace strand {

// An additive Runge-Kutta pair: explicit table ae (strictly lower), ESDIRK table ai (ai_00 = 0),
// weights b and nodes c, embedded weights bhat; the explicit part's own weights be, behat where
// they differ (ARS pairs; unset: shared). Entries past `stages` are zero.
struct ArkTableau {
  static constexpr int max_stages = 6;
  using Row = std::array<double, max_stages>;
  int stages;
  int embedded_order;
  std::array<Row, max_stages> ae, ai;
  Row b, bhat, c;
  std::optional<Row> be, behat;
  constexpr const Row& explicit_b() const { return be ? *be : b; }
  constexpr const Row& explicit_bhat() const { return behat ? *behat : bhat; }
  // Both parts stiffly accurate (last rows = weights) with c = 1 there: the last stage is the
  // step's solution, so its evaluation is the next step's first stage (FSAL: s - 1 right-hand
  // sides a step).
  constexpr bool last_stage_is_step() const {
    const auto last = static_cast<std::size_t>(stages - 1);
    return c[last] == 1.0 && ai[last] == b && ae[last] == explicit_b();
  }
};

enum class SchemeKind { multistep, additive_rk, explicit_rk };

struct ImexScheme {
  std::string_view name;
  SchemeKind kind;
  int steps;  // multistep: history length s; 0 otherwise
  int order;
  std::array<double, 5> a;  // multistep: a_0 .. a_s
  std::array<double, 5> b;  // multistep: b_0 unused (explicit part), b_1 .. b_s
  std::array<double, 5> c;  // multistep: c_0 .. c_s
  const ArkTableau* ark;    // additive_rk: the tables
  // The implicit part applied to a purely imaginary stiff symbol iy: neutral or damping
  // (|amplification| <= 1) for every y. False for SBDF3/4, which amplify on part of the axis.
  bool imaginary_axis_stable;
  // The implicit part damps the stiff limit: |amplification| -> r < 1 as |dt lambda| -> infinity
  // (SBDF, the L-stable ARK pairs); false for the Crank-Nicolson ones, whose stiff modes
  // alternate undamped.
  bool stiff_decay;
  // The explicit part alone (A = 0) is stable for dt f' = iy, |y| <= this (0: weakly unstable for
  // every y != 0, as AB2 and explicit Euler).
  double explicit_imaginary_limit;
  std::string_view source;
  bool explicit_rk() const { return kind == SchemeKind::explicit_rk; }
  bool additive_rk() const { return kind == SchemeKind::additive_rk; }
  bool multistep() const { return kind == SchemeKind::multistep; }
  // Whether the scheme estimates its local error (and so can adapt its step).
  bool embedded() const { return additive_rk(); }
};

STRAND_API std::span<const ImexScheme> schemes();
// Throws InputError listing the valid names.
STRAND_API const ImexScheme& scheme_by_name(std::string_view name);
STRAND_API std::string scheme_names();

}  // namespace strand
