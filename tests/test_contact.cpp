// The self-contact force of a closed rod (contact.hpp) against an independent O(N^2) sum, the
// analytic force of a straight partner line, and its own energy.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "strand/error.hpp"
#include "strand/forces/contact.hpp"

using namespace strand;
constexpr double pi = std::numbers::pi;

namespace {

Eigen::Matrix3Xd ring(int n, double radius) {
  Eigen::Matrix3Xd x(3, n);
  for (int j = 0; j < n; ++j) x.col(j) << radius * std::cos(2 * pi * j / n), radius * std::sin(2 * pi * j / n), 0.0;
  return x;
}

// A stadium (hairpin loop): two straight arms at separation `sep` (y = -sep/2 and y = +sep/2,
// x in [0, arm]) joined by half circles of radius sep/2; N points at exact arclength spacing ds.
struct Stadium {
  Eigen::Matrix3Xd points;
  double arm = 0.0;
};
Stadium stadium(int n, double ds, double sep) {
  const double a = sep / 2, length = n * ds, arm = (length - 2 * pi * a) / 2;
  Stadium st{Eigen::Matrix3Xd(3, n), arm};
  for (int j = 0; j < n; ++j) {
    const double s = j * ds;
    Eigen::Vector3d p;
    if (s < arm) {
      p << s, -a, 0;
    } else if (s < arm + pi * a) {
      const double t = -pi / 2 + (s - arm) / a;
      p << arm + a * std::cos(t), a * std::sin(t), 0;
    } else if (s < 2 * arm + pi * a) {
      p << arm - (s - arm - pi * a), a, 0;
    } else {
      const double t = pi / 2 + (s - 2 * arm - pi * a) / a;
      p << a * std::cos(t), a * std::sin(t), 0;
    }
    st.points.col(j) = p;
  }
  return st;
}

// A smooth random closed space curve (Fourier modes 1..8, amplitude ~ 1/k, fixed seed).
Eigen::Matrix3Xd random_curve(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double c[3][9][2];
  for (auto& axis : c)
    for (int k = 1; k <= 8; ++k) axis[k][0] = u(gen) / k, axis[k][1] = u(gen) / k;
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, n);
  for (int j = 0; j < n; ++j)
    for (int a = 0; a < 3; ++a)
      for (int k = 1; k <= 8; ++k) {
        const double t = 2 * pi * k * j / n;
        x(a, j) += c[a][k][0] * std::cos(t) + c[a][k][1] * std::sin(t);
      }
  return x;
}

double polygon_length(const Eigen::Matrix3Xd& x) {
  double l = 0;
  for (int j = 0; j < x.cols(); ++j) l += (x.col((j + 1) % x.cols()) - x.col(j)).norm();
  return l;
}

// The law written out again, independently of contact.cpp: every ordered pair, std::pow.
Eigen::Matrix3Xd brute_force(const Eigen::Matrix3Xd& x, double ds, const ContactLaw& law) {
  const int n = static_cast<int>(x.cols());
  const double excl = law.exclusion > 0 ? law.exclusion : pi / 2 * law.bands.back().below;
  Eigen::Matrix3Xd g = Eigen::Matrix3Xd::Zero(3, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int k = std::abs(i - j);
      if (i == j || std::min(k, n - k) < excl) continue;
      const Eigen::Vector3d r = x.col(i) - x.col(j);
      const double d = r.norm();
      double m = 0;
      for (auto it = law.bands.rbegin(); it != law.bands.rend(); ++it)
        if (d / ds < it->below) m = it->strength;
      const double rho = law.units == ContactLaw::Units::grid ? d / ds : d;
      g.col(i) += law.strength * ds * m * std::pow(rho, -law.power) * r / d;
    }
  return g;
}

std::vector<ContactPair> brute_pairs(const Eigen::Matrix3Xd& x, double ds, const ContactLaw& law) {
  const int n = static_cast<int>(x.cols());
  const double excl = law.exclusion > 0 ? law.exclusion : pi / 2 * law.bands.back().below;
  std::vector<ContactPair> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::min(j - i, n - j + i) >= excl && (x.col(i) - x.col(j)).norm() < law.bands.back().below * ds)
        pairs.push_back({i, j});
  return pairs;
}

double max_norm(const Eigen::Matrix3Xd& g) { return g.colwise().norm().maxCoeff(); }

// ∫_0^{asin u} cos^9 θ dθ = ∫_0^{tan} (1 + t²)^(-11/2) dt: the p = 10 line integral.
double cos9_integral(double u) {
  const double u2 = u * u;
  return u * (1 - u2 * (4.0 / 3 - u2 * (6.0 / 5 - u2 * (4.0 / 7 - u2 / 9))));
}

// Force per unit length (grid units, p = 10) on a point at distance rho*ds from an infinite
// straight partner line at node spacing ds, with the law's bands:
//   ds Σ_k M_k ρ^(1-p) 2 [F(u_k) - F(u_{k-1})],  u_k = sqrt(1 - ρ²/b_k²) (0 when b_k <= ρ).
double line_force(const ContactLaw& law, double rho, double ds) {
  double total = 0, previous = 0;
  for (const ContactBand& b : law.bands) {
    const double u = b.below > rho ? std::sqrt(1 - rho * rho / (b.below * b.below)) : 0.0;
    total += b.strength * 2 * (cos9_integral(u) - previous);
    previous = cos9_integral(u);
  }
  return law.strength * ds * std::pow(rho, 1 - law.power) * total;
}

// Leading trapezoid (Riemann-sum) error of the same sum: a jump J of the integrand between two
// nodes costs at most |J| ds / 2; each band edge is crossed twice (either side of the foot).
double line_force_jump_bound(const ContactLaw& law, double ds) {
  double bound = 0;
  for (std::size_t k = 0; k < law.bands.size(); ++k) {
    const double next = k + 1 < law.bands.size() ? law.bands[k + 1].strength : 0.0;
    bound += 2 * 0.5 * ds * std::abs(law.bands[k].strength - next) * std::pow(law.bands[k].below, -law.power);
  }
  return law.strength * bound;
}

// The largest |(-dE/dX_i) / ds - g_i| / |g_i| over the nodes' coordinates, dE by central
// differences of the contact energy about x0 (g: the force at x0).
double gradient_misfit(SelfContact& contact, const Eigen::Matrix3Xd& x0, double ds, const Eigen::Matrix3Xd& g,
                       const std::vector<int>& nodes) {
  const double h = 1e-4 * ds;
  double worst = 0;
  for (int i : nodes)
    for (int a = 0; a < 3; ++a) {
      Eigen::Matrix3Xd x = x0;
      x(a, i) += h;
      contact.force(x, ds);
      const double ep = contact.stats().energy;
      x(a, i) = x0(a, i) - h;
      contact.force(x, ds);
      const double em = contact.stats().energy;
      const double fd = -(ep - em) / (2 * h) / ds;
      worst = std::max(worst, std::abs(fd - g(a, i)) / g.col(i).norm());
    }
  return worst;
}

}  // namespace

TEST_SUITE("contact") {
  TEST_CASE("a unit ring at N = 256 feels exactly zero contact force") {
    for (const ContactLaw& law : {ContactLaw::fig15(), ContactLaw::fig16()}) {
      SelfContact contact(law);
      const Eigen::Matrix3Xd& g = contact.force(ring(256, 1.0), 2 * pi / 256);
      CHECK(g.cols() == 256);
      CHECK((g.array() == 0.0).all());
      CHECK(contact.stats().pairs == 0);
      CHECK(contact.stats().energy == 0.0);
      CHECK(contact.stats().min_distance == std::numeric_limits<double>::infinity());
    }
  }

  TEST_CASE("every ring of any radius feels no force with the automatic exclusion (pi/2) D") {
    // Rings of 8 .. 120 nodes at ds = 1: radius 1.3 ds .. 19 ds, across the critical ring
    // whose half circumference equals the exclusion (N = pi D = 37.7 for D = 12).
    SelfContact contact(ContactLaw::fig15());
    for (int n = 8; n <= 120; ++n) {
      CAPTURE(n);
      contact.force(ring(n, n / (2 * pi)), 1.0);
      CHECK(contact.stats().pairs == 0);
    }
  }

  TEST_CASE("with an exclusion below pi D / 3 a ring of radius D/2 is pushed outwards") {
    // The exclusion rule matters: at exclusion 0.9 pi D / 3 the ring of radius ~ D/2 has
    // non-excluded pairs in range, and the repulsion points radially outwards.
    ContactLaw law = ContactLaw::fig15();
    law.exclusion = 0.9 * pi * 12 / 3;
    SelfContact contact(law);
    const int n = 38;  // radius 6.05 ds
    const Eigen::Matrix3Xd x = ring(n, n / (2 * pi));
    const Eigen::Matrix3Xd& g = contact.force(x, 1.0);
    REQUIRE(contact.stats().pairs > 0);
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d radial = x.col(j).normalized();
      CHECK(g.col(j).dot(radial) > 0.0);
      CHECK((g.col(j) - g.col(j).dot(radial) * radial).norm() < 1e-12 * g.col(j).norm());
    }
  }

  TEST_CASE("a hairpin's straight arms repel with the line integral of the d^-10 law") {
    // Arms at separation 4 ds: every interior node's partners are on the opposite straight arm.
    const double ds = 0.01, rho = 4.0;
    const Stadium st = stadium(1000, ds, rho * ds);
    for (const ContactLaw& law : {ContactLaw::fig15(), ContactLaw::fig16()}) {
      SelfContact contact(law);
      const Eigen::Matrix3Xd& g = contact.force(st.points, ds);
      // Against the independent O(N^2) sum, at every node.
      const Eigen::Matrix3Xd brute = brute_force(st.points, ds, law);
      const double scale = max_norm(brute);
      CHECK(scale > 0);
      MESSAGE("cell list vs independent O(N^2) sum: ", max_norm(g - brute) / scale, " relative");
      CHECK(max_norm(g - brute) <= 1e-12 * scale);
      // Against the analytic band-truncated line integral, at nodes 1 arm-length fifth from the caps.
      const double exact = line_force(law, rho, ds);
      const double bound = line_force_jump_bound(law, ds);
      double worst = 0;
      int checked = 0;
      for (int j = 0; j < st.points.cols(); ++j) {
        const double x = st.points(0, j);
        if (x < 0.2 * st.arm || x > 0.8 * st.arm) continue;
        const double side = st.points(1, j) < 0 ? -1.0 : 1.0;  // repulsion: away from the other arm
        const Eigen::Vector3d expected(0.0, side * exact, 0.0);
        worst = std::max(worst, (g.col(j) - expected).norm());
        ++checked;
      }
      CHECK(checked > 500);
      MESSAGE("analytic line force ", exact, ", worst trapezoid error ", worst, " (", worst / exact,
              " relative), jump bound ", bound);
      CHECK(worst <= 1.5 * bound);
    }
  }

  TEST_CASE("with no band edge near the partners the trapezoid sum matches the line integral to 1e-13") {
    // One band reaching 160 ds: the truncation jump, (8/160)^10 of the peak integrand, costs
    // at most ~(rho/b)^10 rho / 2 ~ 4e-13 of the force, and the sum of the smooth integrand
    // (1 + t^2)^(-11/2) at spacing 1/rho in t is spectrally accurate: error
    // ~(2 pi rho)^4.5 exp(-2 pi rho), 1e-14 at rho = 8 (at rho = 4 it is 2e-7).
    ContactLaw law;
    law.bands = {{160.0, 1.0}};
    law.strength = 3.0;
    const double ds = 0.01, rho = 8.0;
    const Stadium st = stadium(4000, ds, rho * ds);
    SelfContact contact(law);
    const Eigen::Matrix3Xd& g = contact.force(st.points, ds);
    const double exact = line_force(law, rho, ds);
    double worst = 0;
    for (int j = 0; j < st.points.cols(); ++j) {
      const double x = st.points(0, j);
      if (x < 0.2 * st.arm || x > 0.8 * st.arm) continue;
      const double side = st.points(1, j) < 0 ? -1.0 : 1.0;
      worst = std::max(worst, (g.col(j) - Eigen::Vector3d(0.0, side * exact, 0.0)).norm());
    }
    MESSAGE("single band: analytic ", exact, ", worst relative error ", worst / exact);
    CHECK(worst <= 1e-13 * exact);
  }

  TEST_CASE("ContactLaw::line_force is the straight-line integral for any power in both units") {
    // Against the closed form for p = 10 with the paper's bands.
    for (const ContactLaw& law : {ContactLaw::fig15(), ContactLaw::fig16()})
      for (double rho : {0.5, 1.0, 4.0, 7.9, 8.0, 10.0, 13.0})
        CHECK(law.line_force(rho, 0.02) == doctest::Approx(line_force(law, rho, 0.02)).epsilon(1e-13));
    CHECK(ContactLaw::fig15().line_force(12.5, 0.02) == 0.0);
    // Against the trapezoidal sum over a hairpin's opposite arm (one band far from the
    // partners): equal within the band edge's jump, ds M (c b ds)^-p, plus round-off.
    const double ds = 0.01, rho = 8.0;
    const Stadium st = stadium(4000, ds, rho * ds);
    for (int power : {6, 7, 10})
      for (ContactLaw::Units units : {ContactLaw::Units::grid, ContactLaw::Units::length}) {
        CAPTURE(power);
        CAPTURE(static_cast<int>(units));
        ContactLaw law;
        law.bands = {{160.0, 0.5}};
        law.power = power;
        law.units = units;
        SelfContact contact(law);
        const Eigen::Matrix3Xd& g = contact.force(st.points, ds);
        const double exact = law.line_force(rho, ds);
        const double c = units == ContactLaw::Units::grid ? 1 / ds : 1.0;
        const double jump = ds * 0.5 * std::pow(c * 160 * ds, -power);
        double worst = 0;
        for (int j = 0; j < st.points.cols(); ++j)
          if (st.points(0, j) > 0.2 * st.arm && st.points(0, j) < 0.8 * st.arm)
            worst = std::max(worst, std::abs(std::abs(g(1, j)) - exact));
        MESSAGE("p = ", power, std::string(units == ContactLaw::Units::grid ? " grid" : " length"), ": line force ",
                exact, ", worst relative error ", worst / exact, ", jump bound ", jump / exact);
        CHECK(worst <= jump + 1e-13 * exact);
      }
  }

  TEST_CASE("length units scale the grid-unit force by ds^-p") {
    const double ds = 0.5;  // ds^-10 = 1024: a checkable factor
    const Stadium st = stadium(400, ds, 4 * ds);
    ContactLaw law = ContactLaw::fig16();
    SelfContact grid(law);
    const Eigen::Matrix3Xd g = grid.force(st.points, ds);
    const double e = grid.stats().energy;
    law.units = ContactLaw::Units::length;
    SelfContact length(law);
    const Eigen::Matrix3Xd& h = length.force(st.points, ds);
    CHECK(max_norm(h - 1024 * g) <= 1e-13 * max_norm(h));
    // Φ = M ℓ ρ^(1-p)/(p-1): ℓ ρ^(1-p) = ds (d/ds)^-9 in grid units, d^-9 in length units.
    CHECK(length.stats().energy == doctest::Approx(1024 * e).epsilon(1e-13));
    CHECK(max_norm(h - brute_force(st.points, ds, law)) <= 1e-12 * max_norm(h));
  }

  TEST_CASE("Newton's third law: the total contact force vanishes to round-off") {
    const Eigen::Matrix3Xd x = random_curve(3000, 7);
    const double ds = polygon_length(x) / x.cols();
    SelfContact contact(ContactLaw::fig15());
    const Eigen::Matrix3Xd& g = contact.force(x, ds);
    REQUIRE(contact.stats().pairs > 1000);
    const double total = g.rowwise().sum().norm(), gross = g.colwise().norm().sum();
    MESSAGE("total |sum g| = ", total, ", sum |g| = ", gross);
    CHECK(total <= 1e-14 * gross);
  }

  TEST_CASE("the block and cell searches find exactly the pairs the brute force finds and the same force bit for bit") {
    for (unsigned seed : {1u, 2u, 3u}) {
      CAPTURE(seed);
      const Eigen::Matrix3Xd x = random_curve(2000, seed);
      const double ds = polygon_length(x) / x.cols();
      for (const ContactLaw& law : {ContactLaw::fig15(), ContactLaw::fig16()}) {
        SelfContact direct(law, SelfContact::Search::direct);
        const Eigen::Matrix3Xd& h = direct.force(x, ds);
        const std::vector<ContactPair> expected = brute_pairs(x, ds, law);
        REQUIRE(expected.size() > 100);
        CHECK(direct.pairs() == expected);
        for (SelfContact::Search search : {SelfContact::Search::blocks, SelfContact::Search::cells}) {
          CAPTURE(static_cast<int>(search));
          SelfContact fast(law, search);
          const Eigen::Matrix3Xd g = fast.force(x, ds);
          CHECK(fast.pairs() == expected);
          CHECK(fast.stats().pairs == static_cast<long>(expected.size()));
          // Same summation order: bit-identical force, energy and statistics.
          CHECK((g.array() == h.array()).all());
          CHECK(fast.stats().energy == direct.stats().energy);
          CHECK(fast.stats().min_distance == direct.stats().min_distance);
          CHECK(fast.stats().closest_i == direct.stats().closest_i);
          CHECK(fast.stats().closest_j == direct.stats().closest_j);
          // The search visits a small fraction of the N(N-1)/2 pairs.
          CHECK(fast.stats().candidates < direct.stats().candidates / 10);
          // And agrees with the independent sum.
          const double diff = max_norm(g - brute_force(x, ds, law)) / max_norm(g);
          MESSAGE(expected.size(), " pairs, ", fast.stats().candidates, " candidates (direct ",
                  direct.stats().candidates, "), vs independent sum ", diff, " relative");
          CHECK(diff <= 1e-12);
          // Bit-reproducible: a second evaluation (reusing the search's buffers) is identical.
          CHECK((fast.force(x, ds).array() == g.array()).all());
        }
      }
    }
  }

  TEST_CASE("the minimum distance statistic is the closest non-excluded pair in units of ds") {
    const Eigen::Matrix3Xd x = random_curve(2000, 5);
    const double ds = polygon_length(x) / x.cols();
    SelfContact contact(ContactLaw::fig15());
    contact.force(x, ds);
    double best = std::numeric_limits<double>::infinity();
    int bi = -1, bj = -1;
    for (const ContactPair& p : brute_pairs(x, ds, ContactLaw::fig15())) {
      const double d = (x.col(p.i) - x.col(p.j)).norm() / ds;
      if (d < best) best = d, bi = p.i, bj = p.j;
    }
    REQUIRE(bi >= 0);
    CHECK(contact.stats().min_distance == doctest::Approx(best).epsilon(1e-14));
    CHECK(contact.stats().closest_i == bi);
    CHECK(contact.stats().closest_j == bj);
  }

  TEST_CASE("inside each band the force is -1/ds times the gradient of the contact energy") {
    const Eigen::Matrix3Xd x0 = random_curve(2000, 11);
    const double ds = polygon_length(x0) / x0.cols();
    const ContactLaw law = ContactLaw::fig15();
    SelfContact contact(law);
    const Eigen::Matrix3Xd g = contact.force(x0, ds);
    REQUIRE(contact.stats().pairs > 0);
    const std::vector<ContactPair> pairs = contact.pairs();
    // Nodes in contact none of whose partners is within 1e-3 ds of a band edge (the finite
    // difference below moves them by 1e-4 ds).
    const auto near_edge = [&](int i) {
      for (const ContactPair& p : pairs) {
        if (p.i != i && p.j != i) continue;
        const double rho = (x0.col(p.i) - x0.col(p.j)).norm() / ds;
        for (const ContactBand& b : law.bands)
          if (std::abs(rho - b.below) < 1e-3) return true;
      }
      return false;
    };
    // The finite difference of the total energy carries its round-off, ~1e-16 E / h: use nodes
    // whose force is within a factor 100 of the largest.
    std::vector<int> strong;
    for (int i = 0; i < g.cols(); ++i)
      if (g.col(i).norm() > 1e-2 * max_norm(g) && !near_edge(i)) strong.push_back(i);
    std::vector<int> nodes;
    for (std::size_t k = 0; k < strong.size() && nodes.size() < 8; k += strong.size() / 8 + 1)
      nodes.push_back(strong[k]);
    REQUIRE(nodes.size() >= 6);
    const double worst = gradient_misfit(contact, x0, ds, g, nodes);
    MESSAGE("worst |finite difference - force| / |force| over ", nodes.size(), " nodes: ", worst);
    CHECK(worst < 1e-7);
  }

  TEST_CASE("the smooth mollifier is C2 across each ramp and its slope is M's derivative") {
    ContactLaw law = ContactLaw::fig15();
    law.shape = ContactLaw::Mollifier::smooth;
    law.ramp = 2.0;
    law.validate();
    // Plateaus, ramp ends and the vanishing beyond the outer radius.
    CHECK(law.mollifier(5.0) == 0.1);
    CHECK(law.mollifier(6.0) == 0.1);
    CHECK(law.mollifier(7.0) == doctest::Approx(0.0525));  // the ramp's middle: the mean of 0.1 and 0.005
    CHECK(law.mollifier(8.0) == 0.005);
    CHECK(law.mollifier(10.0) == 0.005);
    CHECK(law.mollifier(11.0) == doctest::Approx(0.0025));
    CHECK(law.mollifier(12.0) == 0.0);
    CHECK(law.mollifier_slope(12.0 - 1e-12) == doctest::Approx(0.0).scale(1e-12));
    // The slope against a centred difference of M, at points inside both ramps.
    for (double rho : {6.3, 7.0, 7.7, 10.4, 11.5}) {
      const double h = 1e-5;
      const double fd = (law.mollifier(rho + h) - law.mollifier(rho - h)) / (2 * h);
      CHECK(law.mollifier_slope(rho) == doctest::Approx(fd).epsilon(1e-8));
    }
    // C1 of M' at the ramps' ends (the quintic's slope and curvature vanish there).
    for (double edge : {6.0, 8.0, 10.0, 12.0}) {
      CHECK(std::abs(law.mollifier_slope(edge - 1e-6)) < 1e-9);
      CHECK(std::abs(law.mollifier_slope(edge + 1e-6)) < 1e-9);
    }
    ContactLaw wide = law;
    wide.ramp = 5.0;  // wider than the outer band (4 ds)
    CHECK_THROWS_AS(wide.validate(), std::invalid_argument);
  }

  TEST_CASE("with the smooth mollifier the force is -1/ds times the energy's gradient through the ramps too") {
    const Eigen::Matrix3Xd x0 = random_curve(2000, 11);
    const double ds = polygon_length(x0) / x0.cols();
    ContactLaw law = ContactLaw::fig15();
    law.shape = ContactLaw::Mollifier::smooth;
    SelfContact contact(law);
    const Eigen::Matrix3Xd g = contact.force(x0, ds);
    const std::vector<ContactPair> pairs = contact.pairs();
    // Nodes with a partner inside a ramp, where the step law's force is not the gradient.
    const auto in_ramp = [&](int i) {
      for (const ContactPair& p : pairs) {
        if (p.i != i && p.j != i) continue;
        const double rho = (x0.col(p.i) - x0.col(p.j)).norm() / ds;
        for (const ContactBand& b : law.bands)
          if (rho > b.below - law.ramp && rho < b.below) return true;
      }
      return false;
    };
    std::vector<int> strong;
    for (int i = 0; i < g.cols(); ++i)
      if (g.col(i).norm() > 1e-2 * max_norm(g) && in_ramp(i)) strong.push_back(i);
    std::vector<int> nodes;
    for (std::size_t k = 0; k < strong.size() && nodes.size() < 8; k += strong.size() / 8 + 1)
      nodes.push_back(strong[k]);
    REQUIRE(nodes.size() >= 4);
    const double worst = gradient_misfit(contact, x0, ds, g, nodes);
    MESSAGE("smooth: worst |finite difference - force| / |force| over ", nodes.size(), " nodes in a ramp: ", worst);
    CHECK(worst < 1e-7);
    // The step law at the same nodes misses the ramp's slope term: the check above can fail.
    SelfContact step(ContactLaw::fig15());
    const Eigen::Matrix3Xd gs = step.force(x0, ds);
    double differ = 0;
    for (int i : nodes) differ = std::max(differ, (gs.col(i) - g.col(i)).norm() / g.col(i).norm());
    CHECK(differ > 1e-3);
  }

  TEST_CASE("a contact law with bands out of order or negative values is an invalid_argument") {
    const auto message = [](const ContactLaw& law) {
      try {
        law.validate();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    ContactLaw law;
    CHECK(message(law).find("at least one band") != std::string::npos);
    law.bands = {{12.0, 0.005}, {8.0, 0.1}};
    CHECK(message(law).find("sorted by ascending distance") != std::string::npos);
    CHECK_THROWS_AS(SelfContact{law}, std::invalid_argument);
    law.bands = {{8.0, 0.1}, {8.0, 0.005}};
    CHECK(message(law).find("not greater") != std::string::npos);
    law.bands = {{-1.0, 0.1}};
    CHECK(message(law).find("positive") != std::string::npos);
    law.bands = {{8.0, -0.1}};
    CHECK(message(law).find("non-negative") != std::string::npos);
    law = ContactLaw::fig15();
    CHECK(message(law).empty());
    law.exclusion = -1;
    CHECK(message(law).find("exclusion") != std::string::npos);
    law = ContactLaw::fig15();
    law.power = 1;
    CHECK(message(law).find("power") != std::string::npos);
    law = ContactLaw::fig15();
    law.strength = -2;
    CHECK(message(law).find("strength") != std::string::npos);
    SelfContact contact(ContactLaw::fig15());
    CHECK_THROWS_AS(contact.force(ring(16, 1.0), 0.0), std::invalid_argument);
    Eigen::Matrix3Xd bad = ring(16, 1.0);
    bad(1, 3) = std::nan("");
    CHECK_THROWS_AS(contact.force(bad, 0.1), NonFiniteError);  // a blow-up (exit 3), not a bug
  }

  TEST_CASE("two coinciding non-excluded nodes are a domain_error naming them") {
    Eigen::Matrix3Xd x = ring(256, 1.0);
    x.col(128) = x.col(0);
    SelfContact contact(ContactLaw::fig15());
    CHECK_THROWS_AS(contact.force(x, 2 * pi / 256), std::domain_error);
  }
}
