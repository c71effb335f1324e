// Self-contact force of a closed rod: the law (see contact.hpp) and its cell-list evaluation.
#include "strand/forces/contact.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

#include "strand/error.hpp"

namespace strand {

namespace {

bool finite_nonnegative(double x) { return std::isfinite(x) && x >= 0.0; }

// x^p for an integer p >= 1, by repeated squaring (a fixed operation count, no libm).
double integer_power(double x, int p) {
  double base = x, result = 1.0;
  for (unsigned e = static_cast<unsigned>(p); e != 0; e >>= 1) {
    if (e & 1u) result *= base;
    base *= base;
  }
  return result;
}

std::uint64_t hash_cell(std::int64_t x, std::int64_t y, std::int64_t z) {
  // splitmix64 finaliser of a linear combination of the three coordinates.
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ull;
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return h;
}

// Out of line, so that the pair evaluation that reports it stays small enough to inline.
[[noreturn]] [[gnu::noinline]] void coincide(int i, int j) {
  throw std::domain_error(fmt::format("self-contact: nodes {} and {} coincide (the rod has crossed itself)", i, j));
}

}  // namespace

void ContactLaw::validate() const {
  if (bands.empty()) throw std::invalid_argument("contact law: at least one band is needed");
  for (std::size_t k = 0; k < bands.size(); ++k) {
    const ContactBand& b = bands[k];
    if (!std::isfinite(b.below) || b.below <= 0.0)
      throw std::invalid_argument(fmt::format(
          "contact band {}: below = {} must be a positive, finite distance (in units of ds)", k + 1, b.below));
    if (k > 0 && !(b.below > bands[k - 1].below))
      throw std::invalid_argument(
          fmt::format("contact band {}: below = {} is not greater than band {}'s below = {} (bands must be sorted by "
                      "ascending distance)",
                      k + 1, b.below, k, bands[k - 1].below));
    if (!finite_nonnegative(b.strength))
      throw std::invalid_argument(
          fmt::format("contact band {}: strength = {} must be finite and non-negative", k + 1, b.strength));
  }
  if (!finite_nonnegative(exclusion))
    throw std::invalid_argument(fmt::format(
        "contact law: exclusion = {} must be finite and non-negative (in units of ds; 0: automatic)", exclusion));
  if (power < 2) throw std::invalid_argument(fmt::format("contact law: power = {} must be at least 2", power));
  if (!finite_nonnegative(strength))
    throw std::invalid_argument(fmt::format("contact law: strength = {} must be finite and non-negative", strength));
  if (units != Units::grid && units != Units::length)
    throw std::invalid_argument("contact law: units must be grid or length");
  if (shape != Mollifier::step && shape != Mollifier::smooth)
    throw std::invalid_argument("contact law: the mollifier must be step or smooth");
  if (shape == Mollifier::smooth) {
    if (!std::isfinite(ramp) || ramp <= 0.0)
      throw std::invalid_argument(
          fmt::format("contact law: ramp = {} must be positive and finite (in units of ds)", ramp));
    for (std::size_t k = 0; k < bands.size(); ++k) {
      const double width = bands[k].below - (k > 0 ? bands[k - 1].below : 0.0);
      if (ramp > width)
        throw std::invalid_argument(
            fmt::format("contact law: ramp = {} is wider than band {} ({} ds)", ramp, k + 1, width));
    }
  }
}

double ContactLaw::exclusion_radius() const { return exclusion > 0.0 ? exclusion : std::numbers::pi / 2 * outer(); }

namespace {

// The smooth mollifier's value and slope at rho_grid within band k (rho_grid < bands[k].below):
// M_k, then the quintic smoothstep to the next band's strength (0 beyond the last) across the
// ramp just inside the edge.
std::pair<double, double> smooth_mollifier(const ContactLaw& law, std::size_t k, double rho_grid) {
  const double m = law.bands[k].strength;
  const double x = (rho_grid - law.bands[k].below + law.ramp) / law.ramp;
  if (x <= 0.0) return {m, 0.0};
  const double next = k + 1 < law.bands.size() ? law.bands[k + 1].strength : 0.0;
  const double step = x * x * x * (10.0 + x * (6.0 * x - 15.0)), slope = 30.0 * x * x * (1.0 - x) * (1.0 - x);
  return {m + (next - m) * step, (next - m) * slope / law.ramp};
}

}  // namespace

double ContactLaw::mollifier(double rho_grid) const {
  for (std::size_t k = 0; k < bands.size(); ++k)
    if (rho_grid < bands[k].below)
      return shape == Mollifier::smooth ? smooth_mollifier(*this, k, rho_grid).first : bands[k].strength;
  return 0.0;
}

double ContactLaw::mollifier_slope(double rho_grid) const {
  if (shape == Mollifier::step) return 0.0;
  for (std::size_t k = 0; k < bands.size(); ++k)
    if (rho_grid < bands[k].below) return smooth_mollifier(*this, k, rho_grid).second;
  return 0.0;
}

double ContactLaw::line_force(double rho_grid, double ds) const {
  // I_n(θ) = ∫_0^θ cos^n = cos^(n-1) θ sin θ / n + (n-1)/n I_(n-2)(θ), I_0 = θ, I_1 = sin θ.
  const auto cos_power_integral = [](int n, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    const bool even = n % 2 == 0;
    double value = even ? theta : s, cos_m1 = even ? c : c * c;  // I_(m-2), cos^(m-1) for m = 2 or 3
    for (int m = even ? 2 : 3; m <= n; m += 2, cos_m1 *= c * c) value = cos_m1 * s / m + (m - 1.0) / m * value;
    return value;
  };
  const double d = rho_grid * ds, c = units == Units::grid ? 1.0 / ds : 1.0;
  double total = 0.0, previous = 0.0;
  for (const ContactBand& b : bands) {
    const double theta = b.below > rho_grid ? std::acos(rho_grid / b.below) : 0.0;
    const double integral = cos_power_integral(power - 1, theta);
    total += b.strength * 2 * (integral - previous);
    previous = integral;
  }
  return strength * integer_power(1.0 / (c * d), power) * d * total;
}

ContactLaw ContactLaw::fig15() {
  ContactLaw law;
  law.bands = {{8.0, 0.1}, {12.0, 0.005}};
  return law;
}

ContactLaw ContactLaw::fig16() {
  ContactLaw law;
  law.bands = {{8.0, 0.04}, {14.0, 0.004}};
  return law;
}

SelfContact::SelfContact(ContactLaw law, Search search) : law_(std::move(law)), search_(search) { law_.validate(); }

int SelfContact::find_cell(std::int64_t x, std::int64_t y, std::int64_t z) const {
  const std::size_t mask = table_.size() - 1;
  for (std::size_t s = hash_cell(x, y, z) & mask;; s = (s + 1) & mask) {
    const Slot& slot = table_[s];
    if (slot.cell < 0) return -1;
    if (slot.x == x && slot.y == y && slot.z == z) return slot.cell;
  }
}

// Hashes each point into the cube of side `side` containing it; cell_points_ lists the points
// cell by cell (cell_start_[c] .. cell_start_[c + 1]), each cell's points in increasing index.
void SelfContact::build_cells(const Eigen::Matrix3Xd& points, double side) {
  const int n = static_cast<int>(points.cols());
  // Load factor <= 1/2 (at most n distinct cells).
  table_.assign(std::bit_ceil(static_cast<std::size_t>(2 * n)), Slot{0, 0, 0, -1});
  coords_.resize(3 * static_cast<std::size_t>(n));
  cell_of_.resize(n);
  const std::size_t mask = table_.size() - 1;
  int cells = 0;
  for (int i = 0; i < n; ++i) {
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double q = std::floor(points(a, i) / side);
      if (!(std::abs(q) < 0x1p60))
        throw std::invalid_argument(
            fmt::format("self-contact: point {} is {} band radii from the origin (too far for the cell list)", i, q));
      c[a] = static_cast<std::int64_t>(q);
      coords_[3 * i + a] = c[a];
    }
    std::size_t s = hash_cell(c[0], c[1], c[2]) & mask;
    while (table_[s].cell >= 0 && !(table_[s].x == c[0] && table_[s].y == c[1] && table_[s].z == c[2]))
      s = (s + 1) & mask;
    if (table_[s].cell < 0) table_[s] = Slot{c[0], c[1], c[2], cells++};
    cell_of_[i] = table_[s].cell;
  }
  // Counting sort by cell, stable: index order within each cell.
  cell_start_.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_points_.resize(n);
  partners_.assign(cell_start_.begin(), cell_start_.end() - 1);  // fill cursors
  for (int i = 0; i < n; ++i) cell_points_[partners_[cell_of_[i]]++] = i;
  partners_.clear();
  // The occupied cells among the 27 around each cell (its own included), looked up once per cell.
  neighbour_start_.assign(cells + 1, 0);
  neighbours_.clear();
  for (int c = 0; c < cells; ++c) {
    const std::int64_t* x = &coords_[3 * static_cast<std::size_t>(cell_points_[cell_start_[c]])];
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const int cell = find_cell(x[0] + dx, x[1] + dy, x[2] + dz);
          if (cell >= 0) neighbours_.push_back(cell);
        }
    neighbour_start_[c + 1] = static_cast<int>(neighbours_.size());
  }
}

// Bounding spheres of runs of block_size consecutive nodes, and for each block the blocks
// J >= I (ascending) that may hold a node within `range` of one of its nodes.
void SelfContact::build_blocks(const Eigen::Matrix3Xd& points, double range) {
  const int n = static_cast<int>(points.cols());
  const int blocks = (n + block_size - 1) / block_size;
  centres_.resize(3, blocks);
  radii_.resize(blocks);
  for (int b = 0; b < blocks; ++b) {
    const int first = b * block_size, count = std::min(n, first + block_size) - first;
    const Eigen::Vector3d c = points.middleCols(first, count).rowwise().mean();
    centres_.col(b) = c;
    // sqrt is monotonic and correctly rounded: the largest norm, with one square root.
    radii_[b] = std::sqrt((points.middleCols(first, count).colwise() - c).colwise().squaredNorm().maxCoeff());
  }
  near_start_.assign(blocks + 1, 0);
  near_.clear();
  // A margin of 1e-12 of the reach keeps the test conservative under round-off; the pair test
  // (d^2 < range^2) decides.
  for (int a = 0; a < blocks; ++a) {
    for (int b = a; b < blocks; ++b) {
      const double reach = (radii_[a] + radii_[b] + range) * (1.0 + 1e-12);
      if ((centres_.col(a) - centres_.col(b)).squaredNorm() < reach * reach) near_.push_back(b);
    }
    near_start_[a + 1] = static_cast<int>(near_.size());
  }
}

const Eigen::Matrix3Xd& SelfContact::force(const Eigen::Matrix3Xd& points, double ds) {
  if (!std::isfinite(ds) || ds <= 0.0)
    throw std::invalid_argument(fmt::format("self-contact: ds = {} must be positive and finite", ds));
  if (!points.allFinite()) throw NonFiniteError("self-contact: the points are not all finite");
  const int n = static_cast<int>(points.cols());
  force_.setZero(3, n);
  stats_ = ContactStats{};
  pairs_.clear();
  if (n < 2) return force_;

  const double range = law_.outer() * ds;  // search radius, in length
  const double range2 = range * range;
  // Pairs interact iff their periodic index separation k >= kmin (k < exclusion is excluded).
  const double kmin_real = std::ceil(law_.exclusion_radius());
  const int kmin = kmin_real > n ? n : static_cast<int>(kmin_real);
  if (kmin > n / 2) return force_;  // every pair is excluded (k <= n/2)
  const int p = law_.power;
  const bool grid = law_.units == ContactLaw::Units::grid;
  const double rho_scale = grid ? 1.0 / ds : 1.0;  // ρ = d · rho_scale
  const double inv_rho_scale = grid ? ds : 1.0;    // 1/ρ = (1/d) · inv_rho_scale
  const double ell = grid ? ds : 1.0;              // Φ = strength M ℓ ρ^(1-p)/(p-1)
  const double force_scale = law_.strength * ds;   // trapezoidal weight ds of the σ sum
  const double energy_scale = law_.strength * ell * ds * ds / (p - 1);
  const bool smooth = law_.shape == ContactLaw::Mollifier::smooth;
  double min_d2 = std::numeric_limits<double>::infinity();

  const auto excluded = [&](int i, int j) {
    const int k = j - i;  // j > i
    return std::min(k, n - k) < kmin;
  };
  // The mollifier's bands as squared lengths, so that a pair's band is found from d^2 (no d / ds
  // per pair); M = strength[b] for d^2 < below2[b] and >= below2[b - 1].
  band_below2_.resize(law_.bands.size());
  for (std::size_t b = 0; b < law_.bands.size(); ++b)
    band_below2_[b] = law_.bands[b].below * law_.bands[b].below * ds * ds;
  // x^p, with the paper's p = 10 unrolled (the same products as integer_power: x^2 x^8).
  const auto power = [p](double x) {
    if (p != 10) return integer_power(x, p);
    const double x2 = x * x, x4 = x2 * x2;
    return x2 * (x4 * x4);
  };
  // The pair (i, j > i): its distance is known to be below the range.
  const auto interact = [&](int i, int j, const Eigen::Vector3d& r, double d2) {
    if (d2 == 0.0) coincide(i, j);
    ++stats_.pairs;
    pairs_.push_back({i, j});
    if (d2 < min_d2) {
      min_d2 = d2;
      stats_.closest_i = i;
      stats_.closest_j = j;
    }
    std::size_t band = 0;
    while (band < band_below2_.size() && !(d2 < band_below2_[band])) ++band;
    if (band == band_below2_.size()) return;
    double m = law_.bands[band].strength, slope_term = 0.0;  // f ∝ ρ^-p (M - ρ_g M'/(p-1))
    const double d = std::sqrt(d2);
    if (smooth) {
      const double rho_grid = d / ds;
      const auto [value, slope] = smooth_mollifier(law_, band, rho_grid);
      m = value;
      slope_term = -rho_grid * slope / (p - 1);
    }
    if (m == 0.0 && slope_term == 0.0) return;
    const double inv_d = 1.0 / d;
    const double rp = power(inv_d * inv_rho_scale);  // ρ^-p
    const Eigen::Vector3d f = (force_scale * (m + slope_term) * rp * inv_d) * r;
    force_.col(i) += f;
    force_.col(j) -= f;
    stats_.energy += energy_scale * m * rp * (d * rho_scale);
  };

  if (search_ == Search::direct) {
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        if (excluded(i, j)) continue;
        ++stats_.candidates;
        const Eigen::Vector3d r = points.col(i) - points.col(j);
        const double d2 = r.squaredNorm();
        if (d2 < range2) interact(i, j, r, d2);
      }
  } else if (search_ == Search::blocks) {
    build_blocks(points, range);
    // For j > i the pair is excluded unless kmin <= j - i <= n - kmin: one index interval per i,
    // so the distance loop below has no branch and vectorises (one block's d^2 at a time).
    double d2s[block_size];
    for (int i = 0; i < n; ++i) {
      const int own = i / block_size;
      const double xi = points(0, i), yi = points(1, i), zi = points(2, i);
      for (int k = near_start_[own]; k < near_start_[own + 1]; ++k) {
        const int block = near_[k];
        const int first = std::max({i + std::max(kmin, 1), block * block_size}),
                  end = std::min({n, (block + 1) * block_size, i + n - kmin + 1});
        if (first >= end) continue;
        // The node against the block's sphere first (conservative, as build_blocks' test).
        const double reach = (radii_[block] + range) * (1.0 + 1e-12);
        const double cx = xi - centres_(0, block), cy = yi - centres_(1, block), cz = zi - centres_(2, block);
        if (!(cx * cx + cy * cy + cz * cz < reach * reach)) continue;
        stats_.candidates += end - first;
        for (int j = first; j < end; ++j) {
          const double dx = xi - points(0, j), dy = yi - points(1, j), dz = zi - points(2, j);
          d2s[j - first] = dx * dx + dy * dy + dz * dz;
        }
        for (int j = first; j < end; ++j)
          if (d2s[j - first] < range2) interact(i, j, points.col(i) - points.col(j), d2s[j - first]);
      }
    }
  } else {
    build_cells(points, range);
    for (int i = 0; i < n; ++i) {
      partners_.clear();
      const int own = cell_of_[i];
      for (int k = neighbour_start_[own]; k < neighbour_start_[own + 1]; ++k) {
        const int cell = neighbours_[k];
        // Each cell lists its points in increasing index: walk down to the first j <= i.
        for (int q = cell_start_[cell + 1] - 1; q >= cell_start_[cell]; --q) {
          const int j = cell_points_[q];
          if (j <= i) break;
          if (excluded(i, j)) continue;
          ++stats_.candidates;
          if ((points.col(i) - points.col(j)).squaredNorm() < range2) partners_.push_back(j);
        }
      }
      std::sort(partners_.begin(), partners_.end());
      for (int j : partners_) {
        const Eigen::Vector3d r = points.col(i) - points.col(j);
        interact(i, j, r, r.squaredNorm());
      }
    }
  }
  if (stats_.pairs > 0) stats_.min_distance = std::sqrt(min_d2) / ds;
  stats_.max_force = n > 0 ? force_.colwise().norm().maxCoeff() : 0.0;
  return force_;
}

void ContactTerm::declare(ConfigSpec& spec) const {
  spec.add("contact.kind", ValueType::string, std::string("none"),
           "self-contact: none, or paper (Sec. 6.3: a d^-10 repulsion between points far apart in arclength, with "
           "a step mollifier in two distance bands)")
      .one_of({"none", "paper"});
  spec.add("contact.inner", ValueType::real, 8.0,
           "paper: inner band radius, in units of the grid spacing L/N (strength inner_strength below it)")
      .greater_than(0.0);
  spec.add("contact.outer", ValueType::real, 12.0,
           "paper: outer band radius in units of L/N (outer_strength between inner and outer, 0 beyond)")
      .greater_than(0.0);
  spec.add("contact.inner_strength", ValueType::real, 0.1, "paper: mollifier M inside the inner band").at_least(0.0);
  spec.add("contact.outer_strength", ValueType::real, 0.005, "paper: mollifier M in the outer band").at_least(0.0);
  spec.add("contact.diameter", ValueType::real, 6.0,
           "paper: the rod's diameter d0 in units of L/N (the paper: 6): the force per unit partner length is "
           "stiffness M(d) (d0/d)^10, repulsive")
      .greater_than(0.0);
  spec.add("contact.stiffness", ValueType::real, 10000.0,
           "paper: the force scale at d = d0 per unit of M (the paper's M alone gives no usable force in either "
           "unit of d; strand/forces/contact.hpp)")
      .greater_than(0.0);
  spec.add("contact.mollifier", ValueType::string, std::string("step"),
           "paper: the mollifier M across each band edge: step (the paper's jumps; the contact energy is then not a "
           "potential of the force where a pair crosses an edge) or smooth (a C2 ramp of width contact.ramp inside "
           "each edge, the force the exact negative gradient of the energy)")
      .one_of({"step", "smooth"});
  spec.add("contact.ramp", ValueType::real, 2.0,
           "paper, smooth mollifier: the ramp's width in units of L/N (at most the innermost radius and the band "
           "width)")
      .greater_than(0.0);
}

void ContactTerm::configure(const Config& config) {
  contact_.reset();
  if (config.string("contact.kind") != "paper") return;
  const double inner = config.real("contact.inner"), outer = config.real("contact.outer");
  if (!(inner < outer))
    config.fail("contact.outer",
                fmt::format("the outer band must lie beyond the inner one (contact.inner = {})", inner));
  ContactLaw law;
  law.bands = {{inner, config.real("contact.inner_strength")}, {outer, config.real("contact.outer_strength")}};
  law.strength = config.real("contact.stiffness") * std::pow(config.real("contact.diameter"), law.power);
  if (config.string("contact.mollifier") == "smooth") {
    law.shape = ContactLaw::Mollifier::smooth;
    law.ramp = config.real("contact.ramp");
    const double narrowest = std::min(inner, outer - inner);
    if (law.ramp > narrowest)
      config.fail("contact.ramp", fmt::format("the ramp must fit inside each band (at most {} here)", narrowest));
  }
  contact_ = std::make_unique<SelfContact>(law);
  distance_min_ = std::numeric_limits<double>::infinity();
}

void ContactTerm::declare_diagnostics(DiagnosticTable& table) {
  if (!active()) return;
  energy_ = table.add(Diagnostic("contact_energy").means("potential energy of the self-contact force"));
  distance_ = table.add(
      Diagnostic("contact_distance").means("closest approach of points far apart along the rod", "grid spacings"));
  distance_min_id_ = table.add(Diagnostic("contact_distance_min")
                                   .means("closest approach of points far apart along the rod in any force "
                                          "evaluation since the previous row (every step)",
                                          "grid spacings"));
}

void ContactTerm::save_state(CheckpointWriter& out) const { out.put("distance_min", distance_min_); }

void ContactTerm::load_state(CheckpointReader& in) { distance_min_ = in.get_real("distance_min"); }

const Eigen::Matrix3Xd& ContactTerm::force(const Eigen::Matrix3Xd& points, double ds) {
  const Eigen::Matrix3Xd& g = contact_->force(points, ds);
  distance_min_ = std::min(distance_min_, contact_->stats().min_distance);
  return g;
}

double ContactTerm::measure(const Eigen::Matrix3Xd& points, double ds, Measurement& m) {
  if (!active()) return 0.0;
  force(points, ds);
  m.set(energy_, contact_->stats().energy);
  m.set(distance_, contact_->stats().min_distance);
  m.set(distance_min_id_, distance_min_);
  distance_min_ = std::numeric_limits<double>::infinity();
  return contact_->stats().energy;
}

}  // namespace strand
