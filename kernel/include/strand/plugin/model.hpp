// The interface a physics model implements. A model states its configuration keys, its
// state, its *full* right-hand side and the symbol of its stiff linear part per Fourier mode;
// the kernel forms the explicit remainder, runs the scheme, writes output and detects blow-up.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/io/config.hpp"
#include "strand/spectral/grid.hpp"
#include "strand/state.hpp"

namespace strand {

struct ImexScheme;  // strand/time/scheme.hpp: the contract sits below the schemes

// Up to four fields coupled by the stiff part, e.g. (kappa, gamma) for the vortex sheet.
struct StiffBlock {
  std::vector<FieldId> fields;  // 1 to 4 of them
  // Whether the model's right-hand side keeps the Nyquist mode of these fields' stiff term (a
  // second derivative taken at once, as the plane flows' U_aa). Most take first derivatives
  // twice, which drop it: the kernel then leaves the Nyquist mode out of the symbol (a -q^2
  // there would leave +q^2 in the explicit part, which SBDF4 amplifies whatever dt).
  bool keeps_nyquist = false;
};
using StiffMatrix = Eigen::Matrix4cd;

// A physical end of a run that the model declares (the pair's filaments meeting): not a
// failure. The run stops with the state that reached it, status "event", exit 0.
struct StopEvent {
  std::string name;     // a word for run.json and scripts: "filaments_met"
  std::string message;  // one line for people, with the time: "filaments 1 and 2 met at t = 0.78875 (z = 3.14)"
};                      // the top-left m x m corner is used for an m-field block

// One curve of a snapshot: its name ("curve", or "filament_1", "filament_2", ...), points
// (3 x N; z = 0 in 2-D), named scalar point data and named vector point data (3 x N each,
// e.g. the frame vectors N1, N2 for ribbon or tube rendering in ParaView).
struct CurveGeometry {
  std::string name = "curve";
  Eigen::Matrix3Xd points;
  bool closed = true;
  std::vector<std::pair<std::string, Eigen::ArrayXd>> point_data;
  std::vector<std::pair<std::string, Eigen::Matrix3Xd>> vector_data;
};

// What a diagnostic column is for. The driver and scan-dt act on roles, never on names:
//   closure    a reconstruction residual; the run stops when it grows by run.closure_limit
//   accuracy   compared with a reference run by scan-dt (relative to the largest reference
//              magnitude among the columns that share its `scale` group, or its own)
//   invariant  conserved by the exact dynamics; its drift (relative to the largest initial
//              magnitude among the invariants of its `scale` group, or its own) is reported in
//              run.json and the run stops when it exceeds run.invariant_limit (if set)
//   info       everything else
enum class Role { info, closure, accuracy, invariant };
// One diagnostic column, declared once by the model (DiagnosticTable::add) with everything the
// kernel, the output and the reports need to know about it.
struct Diagnostic {
  Diagnostic(std::string name_, Role role_ = Role::info, std::string scale_ = {})
      : name(std::move(name_)), role(role_), scale(std::move(scale_)) {}
  std::string name;
  Role role = Role::info;
  std::string scale;    // accuracy, invariant: a group sharing one reference magnitude (kappa_max with kappa_min)
  std::string meaning;  // one line, for run.json, HDF5 attributes and --print-config
  std::string unit;     // "length", "1/length", ..., empty when dimensionless
  // Watched columns are measured every `watch_every` steps (0: on diagnostics rows only), and
  // their limits checked on that cadence only, so a run stops at the same step whatever the
  // output cadence. Closure columns default to every step; a model whose reconstruction is
  // costly watches it less often (curvature3d every 10 steps, the rod every 50).
  int watch_every = 0;
  // An invariant that must not jump: the run stops when |value - initial| exceeds this (a link
  // number, say), with `violation` saying what that means and what to do.
  std::optional<double> jump_limit;
  std::string violation;

  Diagnostic& means(std::string m, std::string u = {}) {
    meaning = std::move(m);
    unit = std::move(u);
    return *this;
  }
  Diagnostic& watched(int every_steps) {
    watch_every = every_steps;
    return *this;
  }
  Diagnostic& must_not_jump(double limit, std::string what) {
    jump_limit = limit;
    violation = std::move(what);
    return *this;
  }
};

// The handle of a declared diagnostic, for Measurement::set.
struct DiagnosticId {
  int index = -1;
};

// The model's diagnostics, declared once (Model::declare_diagnostics), in column order.
class STRAND_API DiagnosticTable {
 public:
  static constexpr int default_closure_watch = 1;
  DiagnosticId add(Diagnostic d);
  const std::vector<Diagnostic>& columns() const { return columns_; }

 private:
  std::vector<Diagnostic> columns_;
};

// What Model::measure fills: the values of the wanted columns (all on a diagnostics row, the
// watched ones between rows). A model may skip the work behind a column nobody wants; the
// kernel checks that every wanted column was set.
class STRAND_API Measurement {
 public:
  explicit Measurement(std::size_t columns = 0);
  bool wanted(DiagnosticId d) const { return wanted_[static_cast<std::size_t>(d.index)]; }
  void set(DiagnosticId d, double value);

  // The kernel's side.
  void want(std::size_t column, bool wanted);
  bool anything_wanted() const;
  const std::vector<double>& values() const { return values_; }
  // The name of a wanted column left unset, or nothing.
  std::optional<std::size_t> first_unset() const;

 private:
  std::vector<double> values_;
  std::vector<bool> wanted_, set_;
};

STRAND_API std::vector<std::string> names_of(const std::vector<Diagnostic>& columns);
// The error of a run against a reference run, as scan-dt and the work-precision benchmark
// measure it: the largest |q - q_ref| / S over the accuracy columns q of the two rows at the
// same time, S the largest |reference value| among the columns of q's scale group (its own
// when it has none). NaN if no column is an accuracy column or a row is short.
STRAND_API double accuracy_error(const std::vector<Diagnostic>& columns, const std::vector<double>& row,
                                 const std::vector<double>& reference);

// Which kind of scheme suits a model's configured formulation; Simulation refuses the others at
// time.scheme (an explicit scheme is one whose ImexScheme::explicit_rk() holds):
//   imex              the stiff blocks need an IMEX scheme (an explicit one would step them
//                     explicitly); the default for a model with stiff blocks
//   imex_or_explicit  as imex, but a fully explicit run is allowed knowingly (stiff part
//                     included, at dt ~ h^2)
//   explicit_only     an explicit reference formulation with no stiff part: an IMEX scheme
//                     would have nothing to treat implicitly
//   any               no constraint; the default for a model without stiff blocks
enum class SchemeRequirement { any, imex, imex_or_explicit, explicit_only };

class STRAND_API Model {
 public:
  virtual ~Model() = default;

  // Declares every key the model reads ([model], and defaults of kernel keys it wants).
  virtual void declare(ConfigSpec& spec) const = 0;
  // The period P of the parameter alpha, from the validated config (default: grid.period, or
  // the period of the [curve] / every [[filament]], which must agree).
  virtual double period(const Config& config) const;
  // Reads the validated configuration; throws InputError (via Config::fail) on bad values.
  virtual void configure(const Config& config, const SpectralGrid& grid) = 0;
  virtual std::shared_ptr<const StateLayout> layout() const = 0;
  virtual State initial_state() = 0;

  // The full time derivative of every field and scalar.
  virtual void rhs(double t, const State& u, State& dudt) = 0;

  // The stiff part, a linear operator block-diagonal in Fourier space. The kernel treats the
  // blocks implicitly and every other field explicitly; blocks must not share a field (checked
  // when the simulation is set up). The symbol is a pure function of the stiff parameters (each
  // curve's L, a frozen coefficient): before it needs the symbol the kernel asks for them from
  // the predicted state, whose scalars are the new ones and whose fields are the last level's
  // (for a multistep scheme: u^n's fields, u^{n+1}'s scalars; for a stage of an additive
  // Runge-Kutta pair: the stage's scalars, the previous stage's fields), compares them with the
  // last ones and tabulates the symbols again only when one changed. A linear damping term
  // -eta u belongs on a block's diagonal: treated explicitly it is unstable with CNLF, whose
  // explicit leapfrog part amplifies any real negative eigenvalue.
  virtual std::vector<StiffBlock> stiff_blocks() const { return {}; }
  virtual void stiff_parameters(const State& /*predicted*/, std::vector<double>& /*parameters*/) const {}
  // The symbol A_k of block b at stored mode k, into the top-left m x m corner (zeroed before);
  // not asked at the Nyquist mode unless the block keeps it.
  virtual void stiff_symbol(std::size_t /*block*/, int /*k*/, const std::vector<double>& /*parameters*/,
                            StiffMatrix& /*a*/) const {}
  // Asked after configure: whether a scheme suits this model's stiff part at this dt and grid
  // (a dispersive block refuses SBDF3/4, which amplify on the imaginary axis). Returns the
  // reason for a refusal; the caller reports it (a query logs nothing).
  virtual std::optional<std::string> refuse_scheme(const ImexScheme& /*scheme*/, double /*dt*/,
                                                   const SpectralGrid& /*grid*/) const {
    return std::nullopt;
  }
  // Asked after configure (the formulation is known); the default is imex when the model has
  // stiff blocks, any otherwise.
  virtual SchemeRequirement scheme_requirement() const {
    return stiff_blocks().empty() ? SchemeRequirement::any : SchemeRequirement::imex;
  }
  // Post-step projection (filters, redistribution, re-orthonormalising a frame): called once per
  // step on its result, before that result is evaluated as the next step's first level.
  virtual void project(State& /*u*/) {}
  // Model-specific breakdown (e.g. a torsion singularity); a message stops the run.
  virtual std::optional<std::string> breakdown(const State& /*u*/) const { return std::nullopt; }
  // A physical stop event, asked after every step that passed the blow-up checks (and breakdown).
  virtual std::optional<StopEvent> event(double /*t*/, const State& /*u*/) const { return std::nullopt; }

  // The model's own state beyond the State vector (caches, baselines, winding numbers), saved
  // in every checkpoint (its section "model") and restored before a restarted run continues;
  // load_state reads the records save_state wrote, in order (the kernel refuses any left over).
  virtual void save_state(CheckpointWriter& /*out*/) const {}
  virtual void load_state(CheckpointReader& /*in*/) {}

  // Declares every diagnostic column once, after configure (default: none).
  virtual void declare_diagnostics(DiagnosticTable& /*table*/) {}
  // Sets the wanted columns of the state u at time t.
  virtual void measure(double /*t*/, const State& /*u*/, Measurement& /*m*/) {}
  virtual std::vector<CurveGeometry> geometry(const State& u) = 0;
};

// The diagnostic columns a configured model declares (a fresh table each call).
STRAND_API std::vector<Diagnostic> declared_diagnostics(Model& model);

}  // namespace strand
