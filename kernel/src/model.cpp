#include "strand/model.hpp"

#include "strand/curve.hpp"

namespace strand {

std::vector<std::string> names_of(const std::vector<Diagnostic>& columns) {
  std::vector<std::string> out;
  out.reserve(columns.size());
  for (const auto& c : columns) out.push_back(c.name);
  return out;
}

double Model::period(const Config& config) const { return curve_period(config); }

}  // namespace strand
