// Filaments: the curves of a 3-D model, as a kernel concept. A FilamentSet reads the initial
// curves from the config ([curve], the one-curve form, or one [[filament]] table per curve),
// lays out every filament's slots in the State and answers where they live, so a model states
// its physics and never an offset:
//
//   space::FilamentSet set(config, grid, {.fields = {"U", "V"}});   // kappa1, kappa2, omega + U, V
//   const space::FilamentField U = set.field("U"), V = set.field("V");  // once, at configure
//   for (const space::Filament& f : set) {
//     const space::Rates r = space::kinematics(grid, f.kappa1(u), f.kappa2(u), f.omega(u), f.length(u),
//                                              f.field(u, U), f.field(u, V), lambda3, f.anchor(u));
//     f.store(r, dudt);   // kappa1_t, kappa2_t, omega_t, L_t and the anchor's motion
//   }
//
// Per filament the set owns: the fields kappa1, kappa2, omega (or x, y, z for a Cartesian
// formulation) and the model's own per-filament fields; the scalars L and the anchor (x0, y0,
// z0 and the frame's T, N1 at alpha = 0, 9 scalars, re-orthonormalised by project()) and the
// model's own per-filament scalars; its formula and shift (closed, or periodic with
// X(a + P) = X(a) + shift); its reconstruction; and its stiff wavenumber 2 pi k / L_i.
// Names: with one filament every slot and diagnostic keeps its plain name (kappa1, L, closure);
// with several, filament i's carry the suffix _i (kappa1_2, L_2, closure_2) and its snapshot
// curve is named filament_i.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "strand/api.hpp"
#include "strand/geometry/curve.hpp"
#include "strand/geometry/frame3d.hpp"
#include "strand/io/config.hpp"
#include "strand/plugin/model.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand::space {

// What each filament carries in the state.
struct FilamentFields {
  enum class Kind {
    frame,     // kappa1, kappa2, omega fields; L and anchor scalars (the paper's method)
    cartesian  // x, y, z fields: the periodic part X - shift alpha / P of the points
  };
  Kind kind = Kind::frame;
  // frame: names of the curvature and twist fields; an empty kappa2 is a field held at zero
  // (the Frenet form kappa, tau has kappa1 = kappa, no kappa2, omega = tau).
  std::string kappa1 = "kappa1", kappa2 = "kappa2", omega = "omega";
  std::vector<std::string> fields;   // the model's own per-filament fields (U, V, lambda3)
  std::vector<std::string> scalars;  // the model's own per-filament scalars (W-bar)
};

// One of the model's own per-filament fields or scalars (FilamentFields::fields / scalars), the
// same handle for every filament: FilamentSet::field("U"), at configure time.
struct FilamentField {
  int index = -1;
};
struct FilamentScalar {
  int index = -1;
};

class STRAND_API Filament {
 public:
  int index() const { return index_; }                   // 0-based
  const std::string& name() const { return name_; }      // "curve" or "filament_<i>"
  const std::string& suffix() const { return suffix_; }  // "" or "_<i>"
  // A per-filament diagnostic column of this filament (its name and scale group suffixed).
  Diagnostic column(Diagnostic d) const;
  // The config key of a per-filament key: "curve.<key>" or "filament.<i>.<key>".
  std::string key(std::string_view key) const;
  const CurveFormula& formula() const { return *formula_; }
  const Eigen::Vector3d& shift() const { return shift_; }
  bool closed() const { return shift_.norm() == 0.0; }

  // Where this filament's slots live. Frame kind: kappa1, kappa2 (invalid when held at zero),
  // omega and L; Cartesian kind: the points' axis d (0, 1, 2).
  FieldId kappa1_id() const { return kappa1_; }
  FieldId kappa2_id() const { return kappa2_; }
  FieldId omega_id() const { return omega_; }
  ScalarId length_id() const { return length_; }
  FieldId point_id(int axis) const { return {x_.slot + axis}; }
  FieldId id(FilamentField h) const { return fields_.at(static_cast<std::size_t>(h.index)); }
  ScalarId id(FilamentScalar h) const { return scalars_.at(static_cast<std::size_t>(h.index)); }
  auto field(const State& u, FilamentField h) const { return u[id(h)]; }
  auto field(State& u, FilamentField h) const { return u[id(h)]; }
  double scalar(const State& u, FilamentScalar h) const { return u[id(h)]; }
  double& scalar(State& u, FilamentScalar h) const { return u[id(h)]; }

  // Frame kind: the intrinsic variables (a copy; zero for a kappa2 held at zero), L, anchor.
  Field kappa1(const State& u) const;
  Field kappa2(const State& u) const;
  Field omega(const State& u) const;
  double length(const State& u) const;
  Anchor anchor(const State& u) const;
  // Writes the intrinsic variables (fields, L and anchor) into u.
  void write(const Intrinsic& in, State& u) const;
  void write_anchor(const Anchor& a, State& u) const;
  // Stores the rates of the frame's fields (kappa2_t dropped if kappa2 is held at zero), L_t and
  // the anchor's motion into dudt.
  void store(const Rates& r, State& dudt) const;
  // Gram-Schmidt on the anchor's T and N1 (N2 = T x N1), in place.
  void orthonormalise(State& u) const;
  // The arclength wavenumber 2 pi k / L of stored mode k for this filament's length.
  double wavenumber(const SpectralGrid& grid, int k, double length) const;

  // The curve this filament's state describes (frame: rebuilt by space::reconstruct from the
  // anchor; Cartesian: the stored points plus the shift, closure 0 and an empty frame).
  // refine: Magnus sub-cells per grid cell (0: automatic, near round-off; space::reconstruct).
  Reconstruction reconstruct(const SpectralGrid& grid, const State& u, int refine = 0) const;
  Eigen::Matrix3Xd points(const SpectralGrid& grid, const State& u) const;

 private:
  friend class FilamentSet;
  int index_ = 0;
  std::string name_, suffix_, key_prefix_;
  std::shared_ptr<const CurveFormula> formula_;
  Eigen::Vector3d shift_ = Eigen::Vector3d::Zero();
  FilamentFields::Kind kind_ = FilamentFields::Kind::frame;
  FieldId kappa1_, kappa2_, omega_, x_;
  ScalarId length_, anchor_;
  std::vector<FieldId> fields_;  // the model's own, in FilamentFields::fields order
  std::vector<ScalarId> scalars_;
};

class STRAND_API FilamentSet {
 public:
  // Declares [curve] and [[filament]] (x, y, z, period, shift) for 3-D curves.
  static void declare(ConfigSpec& spec);
  // Declares a per-filament key a model reads from every filament (curve.<name> and
  // filament.<name>), e.g. a vortex filament's circulation; `limits` sets its range or choices
  // on both forms: [](KeySpec& k) { k.greater_than(0.0); }. Without a fallback (std::nullopt)
  // the key is required in the [curve] and in every [[filament]] table (a located error names
  // the table that lacks it).
  static void declare_key(ConfigSpec& spec, const std::string& name, ValueType type, std::optional<Value> fallback,
                          const std::string& doc, const std::function<void(KeySpec&)>& limits = {});

  // Reads the filaments of a validated config; every filament's period must be the grid's.
  // global_fields / global_scalars are the model's slots that belong to no filament.
  FilamentSet(const Config& config, const SpectralGrid& grid, FilamentFields fields,
              std::vector<std::string> global_fields = {}, std::vector<std::string> global_scalars = {});

  std::size_t size() const { return filaments_.size(); }
  const Filament& operator[](std::size_t i) const { return filaments_[i]; }
  auto begin() const { return filaments_.begin(); }
  auto end() const { return filaments_.end(); }
  std::shared_ptr<const StateLayout> layout() const { return layout_; }
  // Handles of the model's own per-filament slots, by their declared names; throws
  // std::logic_error for a name the FilamentFields did not declare.
  FilamentField field(std::string_view name) const;
  FilamentScalar scalar(std::string_view name) const;
  // The model's slots that belong to no filament.
  FieldId global_field(std::string_view name) const { return layout_->field(name); }
  ScalarId global_scalar(std::string_view name) const { return layout_->scalar(name); }

  // The initial state: each filament's curve reparametrised to equal arclength at the grid's
  // N points, and its intrinsic variables (frame kind, space::intrinsic: constant twist that
  // closes the frame) or its periodic part (Cartesian kind); the model's own slots are zero.
  State initial_state(const SpectralGrid& grid) const;
  // Re-orthonormalises every filament's anchor (frame kind); the Cartesian kind has none.
  void project(State& u) const;

 private:
  FilamentFields fields_;
  std::vector<Filament> filaments_;
  std::shared_ptr<const StateLayout> layout_;
};

}  // namespace strand::space
