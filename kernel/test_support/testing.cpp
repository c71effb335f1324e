#include "strand/testing.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "strand/io/config.hpp"
#include "strand/run/simulation.hpp"

namespace strand::testing {

std::vector<SymbolMisfit> stiff_symbol_misfits(Model& model, std::string_view toml, const std::vector<int>& modes,
                                               const std::vector<std::string>& sets) {
  Config config = Config::from_string(toml, "stiff_symbol_misfits.toml");
  for (const auto& s : sets) config.set(s);
  validated_spec(model, config);
  Simulation sim(model, config);  // configures the model
  const SpectralGrid& grid = sim.grid();
  const State u0 = model.initial_state();
  State f0 = u0, f1 = u0;
  model.rhs(0.0, u0, f0);
  const auto symbols = stiff_symbols(model, grid, u0);
  const std::vector<StiffBlock> blocks = model.stiff_blocks();
  if (blocks.empty()) throw std::invalid_argument("stiff_symbol_misfits: the model has no stiff block");
  std::vector<SymbolMisfit> out;
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const std::vector<FieldId>& fields = blocks[b].fields;
    for (int k : modes) {
      if (k <= 0 || 2 * k >= grid.size())
        throw std::invalid_argument("stiff_symbol_misfits: modes must lie in 1 .. N/2 - 1");
      const StiffMatrix& a = symbols[b][static_cast<std::size_t>(k)];
      for (std::size_t src = 0; src < fields.size(); ++src) {
        const double eps = 1e-7 * std::max(1.0, u0[fields[src]].abs().maxCoeff());
        State u1 = u0;
        u1[fields[src]] += eps * (grid.wavenumber(k) * grid.nodes()).cos();
        model.rhs(0.0, u1, f1);
        SymbolMisfit m{b, k, fields[src].slot, 0.0, 0.0};
        double scale = 0.0;
        for (std::size_t dst = 0; dst < fields.size(); ++dst) {
          // Normalised coefficients: cos has 1/2 at mode k.
          const std::complex<double> response = grid.forward(f1[fields[dst]] - f0[fields[dst]])[k] / (0.5 * eps);
          const auto r = static_cast<Eigen::Index>(dst), c = static_cast<Eigen::Index>(src);
          m.measured = std::max(m.measured, std::abs(response - a(r, c)));
          scale = std::max(scale, std::abs(a(r, c)));
        }
        m.relative = scale > 0.0 ? m.measured / scale : INFINITY;
        out.push_back(m);
      }
    }
  }
  return out;
}

double stiff_symbol_misfit(Model& model, std::string_view toml, const std::vector<int>& modes,
                           const std::vector<std::string>& sets) {
  double worst = 0.0;
  for (const SymbolMisfit& m : stiff_symbol_misfits(model, toml, modes, sets)) worst = std::max(worst, m.relative);
  return worst;
}

}  // namespace strand::testing
