// The interface a physics model implements. A model states its configuration keys, its
// state, its *full* right-hand side and the symbol of its stiff linear part per Fourier mode;
// the kernel forms the explicit remainder, runs the scheme, writes output and detects blow-up.
#pragma once

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/config.hpp"
#include "strand/scheme.hpp"
#include "strand/spectral.hpp"
#include "strand/state.hpp"

namespace strand {

// Up to three fields coupled by the stiff part, e.g. (kappa, gamma) for the vortex sheet.
struct StiffBlock {
  std::vector<int> fields;  // state field indices, 1 to 3 of them
};
using StiffMatrix = Eigen::Matrix3cd;  // the top-left m x m corner is used for an m-field block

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

class STRAND_API Model {
 public:
  virtual ~Model() = default;

  // Declares every key the model reads ([model], and defaults of kernel keys it wants).
  virtual void declare(ConfigSpec& spec) const = 0;
  // Reads the validated configuration; throws InputError (via Config::fail) on bad values.
  virtual void configure(const Config& config, const SpectralGrid& grid) = 0;
  virtual std::shared_ptr<const StateLayout> layout() const = 0;
  virtual State initial_state() = 0;

  // The full time derivative of every field and scalar.
  virtual void rhs(double t, const State& u, State& dudt) = 0;
  // The stiff blocks; fields in no block are treated explicitly.
  virtual std::vector<StiffBlock> stiff_blocks() const { return {}; }
  // The stiff symbol A_k of block b at stored mode k (0..N/2). It may depend on the state's
  // scalars (such as L) only: the kernel evaluates it with the new scalars before the solve.
  virtual void stiff_symbol(std::size_t /*block*/, int /*k*/, const State& /*u*/, StiffMatrix& /*a*/) const {}
  // Whether a scheme suits this model's stiff part (dispersive models refuse SBDF3/4, for
  // example); returns the reason when it does not.
  virtual std::optional<std::string> refuse_scheme(const ImexScheme& /*scheme*/) const { return std::nullopt; }
  // Post-step projection (filters, redistribution, re-orthonormalising a frame).
  virtual void project(State& /*u*/) {}
  // Model-specific breakdown (e.g. a torsion singularity); a message stops the run.
  virtual std::optional<std::string> breakdown(const State& /*u*/) const { return std::nullopt; }

  virtual std::vector<std::string> diagnostic_names() const = 0;
  virtual std::vector<double> diagnostics(double t, const State& u) = 0;
  virtual std::vector<CurveGeometry> geometry(const State& u) = 0;
};

}  // namespace strand
