// Self-contact force of a closed rod (Hou, Klapper & Si 1998, §6.3 eq. (89), §7.5 eq. (106)),
// evaluated in O(N) with a uniform cell list.
//
// Reading of the law. Eq. (106) as printed, -∫ M (r(s) - r(σ)) / |r(s) - r(σ)|^10 dσ, points
// from s towards σ (attractive) with magnitude ∝ d^-9; eq. (89) with U ∝ d^-9 gives a repulsive
// force of magnitude ∝ d^-10, which the text's "stiff inverse power law (∝ r^-10)" and its
// purpose (to prevent self-crossing) support. We implement (89): with p = power (10),
//
//   g(s) = strength ∫ M(d) ρ^-p (r(s) - r(σ)) / d dσ,   d = |r(s) - r(σ)|,
//
// a force per unit length of rod, repulsive (it pushes s away from σ), of magnitude M ρ^-p per
// unit length of partner, where ρ is the distance in the chosen units (below). Discretised by
// the trapezoidal rule over σ on the N nodes X_j of a closed curve at equal arclength spacing
// ds = L/N (the paper's h s_α): g_i = strength ds Σ_j M(d_ij) ρ_ij^-p (X_i - X_j)/d_ij.
//
// Units of ρ (ContactLaw::Units). The bands of M are always in units of ds (the paper's
// "8 h s_α"). The distance in the power law is, by default, also in grid units (ρ = d/ds), so
// that M is the force per unit partner length at one grid spacing: with the paper's Fig. 15
// law (M = 0.1 below 8 ds) at N = 256 on a unit-radius rod (ds = 2π/256 = 0.0245), the force
// just inside d = 8 ds is 0.1 · 8^-10 ≈ 9.3e-11 per unit partner length, at the rod diameter
// 6 ds ≈ 1.7e-9, and it grows to 0.1 only as points touch (d → ds). In length units (ρ = d) the
// same M gives 0.1 · 0.196^-10 ≈ 1.2e6 just inside 8 ds and ≈ 2e7 at 6 ds, a term no explicit
// scheme integrates at the paper's dt = 0.00125. The two readings differ by ds^-p ≈ 1e16;
// Units::length is kept for laws whose constants are given that way. Integrated over a straight
// partner strand (line_force) the grid-unit Fig. 15 law gives 1.9e-10 per unit length at 6 ds,
// 2.0e-3 at 1 ds and O(1) only at ≈ ds/2 (length units: 2.5e6 at 6 ds): with the printed M
// neither reading holds strands 6 ds apart against O(1) elastic forces at a stable dt, so a
// model calibrates `strength` (e.g. strength = F / line_force(6, ds) for a force F at 6 ds) and
// monitors ContactStats::min_distance.
//
// Energy. The force is -1/ds times the gradient, with respect to the node X_i, of the discrete
// contact energy E = Σ_{pairs i<j} Φ(d_ij) ds², the trapezoidal rule of ½ ∮∮ Φ(d) ds dσ, where
// Φ(d) = strength M(d) ℓ ρ^(1-p)/(p-1) and ℓ = ds (grid units) or 1 (length units), so that
// -dΦ/dd = strength M ρ^-p. With the step mollifier (Mollifier::step, the paper's) M is a step
// function of d, so this holds only while every pair stays inside its band: the energy jumps
// when a pair crosses a band edge, and an energy balance that includes E is exact only between
// such crossings.
//
// Smooth mollifier (Mollifier::smooth). M falls from M_k to M_(k+1) (M = 0 beyond the outer
// band) across a ramp of width w = `ramp` grid spacings just inside each band edge b_k, by the
// quintic smoothstep S(x) = x^3 (10 - 15x + 6x^2), x = (ρ_g - b_k + w)/w, ρ_g = d/ds: M is C², so
// the force is C¹, and M vanishes at and beyond the outer radius (the search range and the
// exclusion are the step law's). The potential is the same Φ = strength M(d) ℓ ρ^(1-p)/(p-1) with
// this M, and the force is its exact negative gradient: since dρ/dd · ℓ = 1 in both units,
//   -dΦ/dd = strength ρ^-p (M - ρ_g M'(ρ_g)/(p-1)),   M' = dM/dρ_g ≤ 0 for a decreasing M,
// still repulsive. The energy balance then holds through every band edge.
//
// Exclusion. Points near in arclength must not repel (a smooth ring feels nothing). A pair
// (i, j) is excluded when its periodic index separation k = min(|i - j|, N - |i - j|) is below
// `exclusion` (in units of ds): k < exclusion. The default is (π/2) D, D the outer band radius
// (bands.back().below). Derivation: along a curve whose curvature is at most 1/R, two points at
// arclength separation Δs ≤ πR are at least 2R sin(Δs/2R) apart (the tangent turns by at most
// |t - t_mid|/R ≤ π/2 from the midpoint tangent T_m, so the chord's component along T_m is at
// least ∫ cos(|t - t_mid|/R) dt = 2R sin(Δs/2R)). With exclusion E ≤ πR every non-excluded pair
// with Δs ≤ πR is then at least 2R sin(E/2R) apart, which increases with R; it is ≥ D for all
// R ≥ R_min iff 2 R_min sin(E/2 R_min) ≥ D. E = πD/2 meets this with equality at R_min = D/2
// (half circle, chord = diameter = D, not in the band d < D). So for any curve whose radius of
// curvature is everywhere at least R_c ≥ D/2, every pair at arclength separation Δs = k ds ≤ πR_c
// is either excluded (Δs < E) or out of range (d ≥ D). (The bound is for the smooth curve through
// the nodes at true arclength spacing ds; a ds taken from the polygon's chords is slightly
// smaller, which only makes d/ds larger.) Requiring this only for R ≥ D would need E ≥ πD/3;
// πD/2 is the smallest E for which every circle, of any radius, feels exactly zero force (a
// circle of half-circumference just above E has non-excluded pairs at chord ≈ 2E/π ≥ D).
// Pairs farther apart in arclength than πR are not bounded by the curvature: they are the
// genuine contacts (the two arms of a hairpin).
//
// Search. Search::blocks (the default) bounds each run of 16 consecutive nodes by a sphere and
// tests pairs only between blocks whose spheres come within D ds: (N/16)²/2 sphere tests, then
// the near pairs. Search::cells hashes the points into cubes of side D ds and visits the 27
// cubes around each point's own: O(N) for a bounded number of neighbours per point, at a larger
// constant (share/bench/bench_contact measures both). Search::direct is the O(N²) loop over all
// pairs, kept as a reference. Every search visits pairs as (i, j > i) in increasing i and, for
// each i, in increasing j; each pair's force is computed once and added to g_i and subtracted
// from g_j, so every node's sum runs over its partners in increasing index order: the three
// results are bit-identical and bit-reproducible. Newton's third law holds pair by pair
// exactly; the total force is zero to round-off. (O(N²) in any search only when the whole
// curve is packed within a few band radii.)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/forces/term.hpp"

namespace strand {

// M = strength for distances (in units of ds) below `below` and at or above the previous band's.
struct STRAND_API ContactBand {
  double below = 0.0;
  double strength = 0.0;
};

struct STRAND_API ContactLaw {
  enum class Units { grid, length };      // of ρ in the power law ρ^-power (the bands are always in ds)
  enum class Mollifier { step, smooth };  // M's band edges: jumps (the paper's), or C² ramps

  std::vector<ContactBand> bands;  // sorted by ascending `below`, at least one
  double exclusion = 0.0;          // periodic index separation below which pairs do not interact (0: automatic)
  int power = 10;                  // p: force ∝ ρ^-p, potential ∝ ρ^(1-p)/(p-1); p ≥ 2
  Units units = Units::grid;
  double strength = 1.0;  // multiplies the whole law (force and energy)
  Mollifier shape = Mollifier::step;
  double ramp = 2.0;  // smooth: the ramp's width, in units of ds, inside each band edge

  // Throws std::invalid_argument naming the offending value: no bands, a band radius that is not
  // positive and finite or not above the previous one, a negative or non-finite band strength,
  // a negative exclusion, power < 2, a negative or non-finite strength; smooth: a ramp that is
  // not positive or wider than the innermost radius or than a band.
  void validate() const;
  double outer() const { return bands.empty() ? 0.0 : bands.back().below; }  // D, in units of ds
  // `exclusion`, or (π/2) outer() when it is 0.
  double exclusion_radius() const;
  // M at distance rho_grid = d/ds (0 at or beyond outer()); `strength` not included.
  double mollifier(double rho_grid) const;
  // dM/d(rho_grid): 0 for the step mollifier (its jumps are not in the force), the ramps' slope
  // for the smooth one.
  double mollifier_slope(double rho_grid) const;
  // The continuous force per unit length on a point at distance rho_grid ds from an infinite
  // straight partner line (magnitude; it points away from the line), `strength` included:
  //   strength Σ_k M_k (c d)^-p d 2 ∫_{θ_(k-1)}^{θ_k} cos^(p-1) θ dθ,  cos θ_k = min(ρ/b_k, 1),
  // c = 1/ds (grid units) or 1, d = rho_grid ds. For calibrating `strength`: e.g. the force that
  // holds two strands at the rod diameter 6 ds. The trapezoidal sum on nodes at spacing ds
  // differs from it by at most ~ds Σ_k |M_k - M_(k+1)| (c b_k ds)^-p (the band edges' jumps).
  // The step mollifier's (a calibration estimate for the smooth one).
  double line_force(double rho_grid, double ds) const;

  // The paper's two laws (§7.5): Fig. 15, M = 0.1 below 8 ds, 0.005 for 8-12 ds; Fig. 16,
  // M = 0.04 below 8 ds, 0.004 for 8-14 ds. Grid units, power 10, automatic exclusion.
  static ContactLaw fig15();
  static ContactLaw fig16();
};

struct STRAND_API ContactStats {
  // Non-excluded pairs closer than the outer band radius, each unordered pair once.
  long pairs = 0;
  // Pairs whose distance was computed (the search's work; N(N-1)/2 minus exclusions for direct).
  long candidates = 0;
  // Smallest distance, in units of ds, over non-excluded pairs in range, and its pair (i < j);
  // +infinity and (-1, -1) when no non-excluded pair is closer than the outer band radius.
  double min_distance = std::numeric_limits<double>::infinity();
  int closest_i = -1;
  int closest_j = -1;
  // The discrete contact energy Σ_{i<j} Φ(d_ij) ds² (= ½ Σ_i Σ_j, the double integral's ½).
  double energy = 0.0;
  // max_i |g_i| (force per unit length).
  double max_force = 0.0;
};

struct ContactPair {
  int i = 0;
  int j = 0;  // i < j
  friend bool operator==(const ContactPair&, const ContactPair&) = default;
};

class STRAND_API SelfContact {
 public:
  enum class Search { blocks, cells, direct };

  // Validates the law (std::invalid_argument).
  explicit SelfContact(ContactLaw law, Search search = Search::blocks);

  // Force per unit length at each node (3 x N, world components) of the closed curve `points`
  // (3 x N, equal arclength spacing ds). The reference stays valid until the next call. Throws
  // std::invalid_argument for ds not positive and finite, NonFiniteError (strand/error.hpp: a
  // blow-up) for non-finite points, and
  // std::domain_error when two non-excluded nodes coincide.
  const Eigen::Matrix3Xd& force(const Eigen::Matrix3Xd& points, double ds);
  // Of the last force() call.
  const ContactStats& stats() const { return stats_; }
  // The pairs counted in stats().pairs, sorted by (i, j).
  const std::vector<ContactPair>& pairs() const { return pairs_; }
  const ContactLaw& law() const { return law_; }
  Search search() const { return search_; }

 private:
  struct Slot {
    std::int64_t x, y, z;
    int cell;  // -1: empty
  };
  static constexpr int block_size = 16;
  void build_blocks(const Eigen::Matrix3Xd& points, double range);
  void build_cells(const Eigen::Matrix3Xd& points, double side);
  int find_cell(std::int64_t x, std::int64_t y, std::int64_t z) const;

  ContactLaw law_;
  Search search_;
  Eigen::Matrix3Xd force_;
  ContactStats stats_;
  std::vector<ContactPair> pairs_;
  // Cell list, reused between calls.
  std::vector<Slot> table_;
  std::vector<std::int64_t> coords_;  // 3 per point
  std::vector<int> cell_of_, cell_start_, cell_points_, neighbour_start_, neighbours_;
  std::vector<int> partners_;
  std::vector<double> band_below2_;  // the bands' radii squared, in length (force())
  // Blocks of consecutive nodes, reused between calls.
  Eigen::Matrix3Xd centres_;
  Eigen::VectorXd radii_;
  std::vector<int> near_start_, near_;
};

// Self-contact as a term a model composes: keys [contact] kind (none | paper), inner, outer,
// inner_strength, outer_strength, diameter, stiffness, mollifier (step | smooth), ramp (the
// paper's two-band law, Sec. 6.3 and 7.5); when on, the columns contact_energy,
// contact_distance (at the row) and contact_distance_min: the least distance of a non-excluded
// pair in every force evaluation (every stage of every step) since the previous row, so that the
// paper's "never closer than 6 h s_α" is checked every step, not at the rows. The running minimum
// is checkpointed, so a restarted run reports the same rows.
class STRAND_API ContactTerm final : public ForceTerm {
 public:
  std::string name() const override { return "contact"; }
  void declare(ConfigSpec& spec) const override;
  void configure(const Config& config) override;
  bool active() const override { return contact_ != nullptr; }
  void declare_diagnostics(DiagnosticTable& table) override;
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

  // SelfContact::force of the configured law (active() only); folds its closest pair into the
  // running minimum.
  const Eigen::Matrix3Xd& force(const Eigen::Matrix3Xd& points, double ds);
  // Sets the columns from the force at `points` and returns the contact energy (0 when off);
  // contact_distance_min is the running minimum including `points`, which then restarts.
  double measure(const Eigen::Matrix3Xd& points, double ds, Measurement& m);
  // The running minimum since the last measure (+infinity when no pair came in range).
  double distance_min() const { return distance_min_; }

 private:
  std::unique_ptr<SelfContact> contact_;
  DiagnosticId energy_, distance_, distance_min_id_;
  double distance_min_ = std::numeric_limits<double>::infinity();
};

}  // namespace strand
