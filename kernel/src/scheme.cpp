#include "strand/scheme.hpp"

#include <fmt/format.h>

#include <array>

#include "strand/error.hpp"

namespace strand {

namespace {
// a_0..a_s multiply u^{n+1}..u^{n+1-s}; b_j the explicit part f(u^{n+1-j}); c_j the stiff part.
constexpr std::array<ImexScheme, 7> table{{
    {"sbdf1",
     1,
     1,
     {1.0, -1.0},
     {0.0, 1.0},
     {1.0, 0.0},
     true,
     "IMEX Euler; Ascher, Ruuth & Wetton, SIAM J. Numer. Anal. 32 (1995)"},
    {"sbdf2", 2, 2, {1.5, -2.0, 0.5}, {0.0, 2.0, -1.0}, {1.0, 0.0, 0.0}, true, "Ascher, Ruuth & Wetton (1995)"},
    {"sbdf3",
     3,
     3,
     {11.0 / 6.0, -3.0, 1.5, -1.0 / 3.0},
     {0.0, 3.0, -3.0, 1.0},
     {1.0, 0.0, 0.0, 0.0},
     false,
     "Ascher, Ruuth & Wetton (1995); amplifies for 0 < y < sqrt(15)/2 on the imaginary axis"},
    {"sbdf4",
     4,
     4,
     {25.0 / 12.0, -4.0, 3.0, -4.0 / 3.0, 0.25},
     {0.0, 4.0, -6.0, 4.0, -1.0},
     {1.0, 0.0, 0.0, 0.0, 0.0},
     false,
     "Ascher, Ruuth & Wetton (1995); the paper's eq. (83); amplifies for 0 < y < 10 sqrt(2)/3"},
    {"cnlf",
     2,
     2,
     {1.0, 0.0, -1.0},
     {0.0, 2.0, 0.0},
     {1.0, 0.0, 1.0},
     true,
     "Crank-Nicolson leap-frog; the paper's eq. (109)"},
    {"cnab2",
     2,
     2,
     {1.0, -1.0, 0.0},
     {0.0, 1.5, -0.5},
     {0.5, 0.5, 0.0},
     true,
     "Crank-Nicolson Adams-Bashforth 2; Ascher, Ruuth & Wetton (1995)"},
    {"rk4", 0, 4, {}, {}, {}, false, "classical explicit Runge-Kutta on the full right-hand side"},
}};
}  // namespace

std::span<const ImexScheme> schemes() { return table; }

std::string scheme_names() {
  std::string out;
  for (const auto& s : table) out += (out.empty() ? "" : ", ") + std::string(s.name);
  return out;
}

const ImexScheme& scheme_by_name(std::string_view name) {
  for (const auto& s : table)
    if (s.name == name) return s;
  throw InputError(fmt::format("unknown scheme '{}' (valid: {})", name, scheme_names()));
}

}  // namespace strand
