// strand::test_support: what a plugin's doctest suite links (in tree and out of tree, where
// find_package(strand) exports it as strand::test_support): doctest's main, strand::record
// (strand/run/record.hpp) to run a model as the runner does, and the checks below.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "strand/run/record.hpp"

namespace strand::testing {

// How far a model's declared stiff symbol is from its linearised full right-hand side at one
// mode: the initial state of `toml` (with `sets`) is perturbed by eps cos(2 pi K alpha / P) in
// each field of each stiff block in turn, and the mode-K response of every field of that block
// in rhs() (a difference quotient) is compared with the symbol the stepper would use there
// (strand::stiff_symbols at the initial state).
struct SymbolMisfit {
  std::size_t block = 0;
  int mode = 0, field = 0;  // the perturbed field (state index)
  double measured = 0.0;    // largest |response - symbol| over the block's fields
  double relative = 0.0;    // measured / largest |symbol entry| of the perturbed field's column
};
std::vector<SymbolMisfit> stiff_symbol_misfits(Model& model, std::string_view toml, const std::vector<int>& modes,
                                               const std::vector<std::string>& sets = {});
// The largest relative misfit over every block, field and mode: the one-line check of a plugin,
//   CHECK(strand::testing::stiff_symbol_misfit(model, toml, {32, 48, 64}) < 1e-2);
// The lower-order terms of the right-hand side make it fall like 1/K or 1/K^2 for a correct
// symbol; a wrong leading coefficient leaves it O(1) at every K. Modes must be below N/2.
double stiff_symbol_misfit(Model& model, std::string_view toml, const std::vector<int>& modes,
                           const std::vector<std::string>& sets = {});

}  // namespace strand::testing
