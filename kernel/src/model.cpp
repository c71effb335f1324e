#include "strand/model.hpp"

#include <fmt/format.h>

#include "strand/curve.hpp"

namespace strand {

std::vector<std::string> names_of(const std::vector<Diagnostic>& columns) {
  std::vector<std::string> out;
  out.reserve(columns.size());
  for (const auto& c : columns) out.push_back(c.name);
  return out;
}

double Model::period(const Config& config) const { return curve_period(config); }

void require_matching_scheme(const Config& config, bool explicit_formulation, std::string_view imex) {
  const std::string formulation = config.string("model.formulation"), scheme = config.string("time.scheme");
  if (explicit_formulation && scheme != "rk4")
    config.fail("time.scheme", fmt::format("model.formulation = \"{}\" is explicit: set time.scheme = \"rk4\" (got "
                                           "\"{}\")",
                                           formulation, scheme));
  if (!explicit_formulation && scheme == "rk4")
    config.fail("time.scheme", fmt::format("model.formulation = \"{}\" treats its stiff part implicitly: choose an "
                                           "IMEX scheme such as \"{}\" (\"rk4\" is for the explicit cartesian-rk4)",
                                           formulation, imex));
}

}  // namespace strand
