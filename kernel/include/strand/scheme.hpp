// Linear multistep IMEX schemes as data. One step of an s-step scheme solves
//   sum_{j=0..s} a_j u^{n+1-j} = dt sum_{j=1..s} b_j f(u^{n+1-j}) + dt sum_{j=0..s} c_j A u^{n+1-j}
// where A is the model's stiff linear part (block-diagonal in Fourier space) and f = full - A u
// the explicit remainder. "rk4" is the classical explicit Runge-Kutta method on the full
// right-hand side, for the Cartesian reference formulations.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>

#include "strand/api.hpp"

namespace strand {

struct ImexScheme {
  std::string_view name;
  int steps;  // history length s (0 for the explicit one-step rk4)
  int order;
  std::array<double, 5> a;  // a_0 .. a_s
  std::array<double, 5> b;  // b_0 unused (explicit part), b_1 .. b_s
  std::array<double, 5> c;  // c_0 .. c_s
  // Whether the scheme is neutral (|amplification| <= 1) for every purely imaginary stiff
  // symbol: false for SBDF3/4, which amplify weakly on part of the imaginary axis.
  bool imaginary_axis_stable;
  std::string_view source;
  bool explicit_rk() const { return steps == 0; }
};

STRAND_API std::span<const ImexScheme> schemes();
// Throws InputError listing the valid names.
STRAND_API const ImexScheme& scheme_by_name(std::string_view name);
STRAND_API std::string scheme_names();

}  // namespace strand
