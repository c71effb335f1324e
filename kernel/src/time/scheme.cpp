#include "strand/time/scheme.hpp"

#include <fmt/format.h>

#include <array>

#include "strand/error.hpp"

namespace strand {

namespace {

// ARK2 of Giraldo, Kelly & Constantinescu, SIAM J. Sci. Comput. 35 (2013) B1162:
// gamma = 1 - 1/sqrt(2), delta = 1/(2 sqrt(2)), alpha = (3 + 2 sqrt(2))/6; the first-order
// embedding bhat = ((4 - sqrt(2))/8, (4 - sqrt(2))/8, 1/(2 sqrt(2))) as in SUNDIALS ARKODE
// (ARK2_ERK_3_1_2 / ARK2_DIRK_3_1_2).
constexpr double sqrt2 = 1.41421356237309504880;
constexpr double g2 = 1.0 - 1.0 / sqrt2, d2 = 1.0 / (2.0 * sqrt2), al2 = (3.0 + 2.0 * sqrt2) / 6.0;
constexpr ArkTableau ark213{3,
                            1,
                            {{{}, {2.0 * g2}, {1.0 - al2, al2}}},
                            {{{}, {g2, g2}, {d2, d2, g2}}},
                            {d2, d2, g2},
                            {(4.0 - sqrt2) / 8.0, (4.0 - sqrt2) / 8.0, 1.0 / (2.0 * sqrt2)},
                            {0.0, 2.0 * g2, 1.0},
                            std::nullopt,
                            std::nullopt};

// ARS(2,2,2) of Ascher, Ruuth & Spiteri, Appl. Numer. Math. 25 (1997) 151-167, Sec. 2.6:
// gamma = 1 - 1/sqrt(2), delta = 1 - 1/(2 gamma); L-stable SDIRK implicit part, both parts
// stiffly accurate, so the last stage is the solution (2 right-hand sides a step). Embedding
// (ours): u^n + dt (f(U_1) + A U_2), IMEX Euler with the implicit stage U_2, first order.
constexpr double g22 = 1.0 - 1.0 / sqrt2, d22 = 1.0 - 1.0 / (2.0 * g22);
constexpr ArkTableau ars222{3,
                            1,
                            {{{}, {g22}, {d22, 1.0 - d22}}},
                            {{{}, {0.0, g22}, {0.0, 1.0 - g22, g22}}},
                            {0.0, 1.0 - g22, g22},
                            {0.0, 1.0, 0.0},
                            {0.0, g22, 1.0},
                            ArkTableau::Row{d22, 1.0 - d22, 0.0},
                            ArkTableau::Row{1.0, 0.0, 0.0}};

// ARK3(2)4L[2]SA, Kennedy & Carpenter, Appl. Numer. Math. 44 (2003) 139-181.
constexpr double g3 = 1767732205903.0 / 4055673282236.0;
constexpr ArkTableau ark324{
    4,
    2,
    {{{},
      {1767732205903.0 / 2027836641118.0},
      {5535828885825.0 / 10492691773637.0, 788022342437.0 / 10882634858940.0},
      {6485989280629.0 / 16251701735622.0, -4246266847089.0 / 9704473918619.0, 10755448449292.0 / 10357097424841.0}}},
    {{{},
      {g3, g3},
      {2746238789719.0 / 10658868560708.0, -640167445237.0 / 6845629431997.0, g3},
      {1471266399579.0 / 7840856788654.0, -4482444167858.0 / 7529755066697.0, 11266239266428.0 / 11593286722821.0,
       g3}}},
    {1471266399579.0 / 7840856788654.0, -4482444167858.0 / 7529755066697.0, 11266239266428.0 / 11593286722821.0, g3},
    {2756255671327.0 / 12835298489170.0, -10771552573575.0 / 22201958757719.0, 9247589265047.0 / 10645013368117.0,
     2193209047091.0 / 5459859503100.0},
    {0.0, 2.0 * g3, 3.0 / 5.0, 1.0},
    std::nullopt,
    std::nullopt};

// ARK4(3)6L[2]SA, Kennedy & Carpenter (2003); gamma = 1/4.
constexpr ArkTableau ark436{
    6,
    3,
    {{{},
      {0.5},
      {13861.0 / 62500.0, 6889.0 / 62500.0},
      {-116923316275.0 / 2393684061468.0, -2731218467317.0 / 15368042101831.0, 9408046702089.0 / 11113171139209.0},
      {-451086348788.0 / 2902428689909.0, -2682348792572.0 / 7519795681897.0, 12662868775082.0 / 11960479115383.0,
       3355817975965.0 / 11060851509271.0},
      {647845179188.0 / 3216320057751.0, 73281519250.0 / 8382639484533.0, 552539513391.0 / 3454668386233.0,
       3354512671639.0 / 8306763924573.0, 4040.0 / 17871.0}}},
    {{{},
      {0.25, 0.25},
      {8611.0 / 62500.0, -1743.0 / 31250.0, 0.25},
      {5012029.0 / 34652500.0, -654441.0 / 2922500.0, 174375.0 / 388108.0, 0.25},
      {15267082809.0 / 155376265600.0, -71443401.0 / 120774400.0, 730878875.0 / 902184768.0, 2285395.0 / 8070912.0,
       0.25},
      {82889.0 / 524892.0, 0.0, 15625.0 / 83664.0, 69875.0 / 102672.0, -2260.0 / 8211.0, 0.25}}},
    {82889.0 / 524892.0, 0.0, 15625.0 / 83664.0, 69875.0 / 102672.0, -2260.0 / 8211.0, 0.25},
    {4586570599.0 / 29645900160.0, 0.0, 178811875.0 / 945068544.0, 814220225.0 / 1159782912.0, -3700637.0 / 11593932.0,
     61727.0 / 225920.0},
    {0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0},
    std::nullopt,
    std::nullopt};

// Multistep: a_0..a_s multiply u^{n+1}..u^{n+1-s}; b_j the explicit part f(u^{n+1-j}); c_j the
// stiff part. explicit_imaginary_limit: tests/test_schemes.cpp computes each from the tables.
constexpr auto multistep = SchemeKind::multistep;
constexpr std::array<ImexScheme, 11> table{{
    {"sbdf1",
     multistep,
     1,
     1,
     {1.0, -1.0},
     {0.0, 1.0},
     {1.0, 0.0},
     nullptr,
     true,
     true,
     0.0,
     "IMEX Euler; Ascher, Ruuth & Wetton, SIAM J. Numer. Anal. 32 (1995)"},
    {"sbdf2",
     multistep,
     2,
     2,
     {1.5, -2.0, 0.5},
     {0.0, 2.0, -1.0},
     {1.0, 0.0, 0.0},
     nullptr,
     true,
     true,
     0.0,
     "Ascher, Ruuth & Wetton (1995)"},
    {"sbdf3",
     multistep,
     3,
     3,
     {11.0 / 6.0, -3.0, 1.5, -1.0 / 3.0},
     {0.0, 3.0, -3.0, 1.0},
     {1.0, 0.0, 0.0, 0.0},
     nullptr,
     false,
     true,
     0.63,
     "Ascher, Ruuth & Wetton (1995); amplifies for 0 < y < sqrt(15)/2 on the imaginary axis"},
    {"sbdf4",
     multistep,
     4,
     4,
     {25.0 / 12.0, -4.0, 3.0, -4.0 / 3.0, 0.25},
     {0.0, 4.0, -6.0, 4.0, -1.0},
     {1.0, 0.0, 0.0, 0.0, 0.0},
     nullptr,
     false,
     true,
     0.54,
     "Ascher, Ruuth & Wetton (1995); the paper's eq. (83); amplifies for 0 < y < 10 sqrt(2)/3"},
    {"cnlf",
     multistep,
     2,
     2,
     {1.0, 0.0, -1.0},
     {0.0, 2.0, 0.0},
     {1.0, 0.0, 1.0},
     nullptr,
     true,
     false,
     1.0,
     "Crank-Nicolson leap-frog; the paper's eq. (109)"},
    {"cnab2",
     multistep,
     2,
     2,
     {1.0, -1.0, 0.0},
     {0.0, 1.5, -0.5},
     {0.5, 0.5, 0.0},
     nullptr,
     true,
     false,
     0.0,
     "Crank-Nicolson Adams-Bashforth 2; Ascher, Ruuth & Wetton (1995)"},
    {"ark213",
     SchemeKind::additive_rk,
     0,
     2,
     {},
     {},
     {},
     &ark213,
     true,
     true,
     1.73,
     "ARK2: Giraldo, Kelly & Constantinescu, SIAM J. Sci. Comput. 35 (2013); 3 stages, L-stable ESDIRK, "
     "first-order embedding"},
    {"ars222",
     SchemeKind::additive_rk,
     0,
     2,
     {},
     {},
     {},
     &ars222,
     true,
     true,
     0.0,
     "ARS(2,2,2), Ascher, Ruuth & Spiteri, Appl. Numer. Math. 25 (1997); 3 stages, L-stable, first same as last "
     "(2 right-hand sides a step), first-order embedding"},
    {"ark324",
     SchemeKind::additive_rk,
     0,
     3,
     {},
     {},
     {},
     &ark324,
     true,
     true,
     2.48,
     "ARK3(2)4L[2]SA, Kennedy & Carpenter, Appl. Numer. Math. 44 (2003)"},
    {"ark436",
     SchemeKind::additive_rk,
     0,
     4,
     {},
     {},
     {},
     &ark436,
     true,
     true,
     4.0,
     "ARK4(3)6L[2]SA, Kennedy & Carpenter (2003)"},
    {"rk4",
     SchemeKind::explicit_rk,
     0,
     4,
     {},
     {},
     {},
     nullptr,
     false,
     false,
     2.82,
     "classical explicit Runge-Kutta on the full right-hand side"},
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
