#include "strand/model.hpp"

#include <algorithm>
#include <cmath>

#include "strand/curve.hpp"

namespace strand {

std::vector<std::string> names_of(const std::vector<Diagnostic>& columns) {
  std::vector<std::string> out;
  out.reserve(columns.size());
  for (const auto& c : columns) out.push_back(c.name);
  return out;
}

double accuracy_error(const std::vector<Diagnostic>& columns, const std::vector<double>& row,
                      const std::vector<double>& reference) {
  double worst = NAN;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].role != Role::accuracy) continue;
    if (i >= row.size() || i >= reference.size()) return NAN;
    double scale = std::abs(reference[i]);
    if (!columns[i].scale.empty())
      for (std::size_t j = 0; j < columns.size() && j < reference.size(); ++j)
        if (columns[j].scale == columns[i].scale) scale = std::max(scale, std::abs(reference[j]));
    const double e = std::abs(row[i] - reference[i]) / scale;
    worst = std::isnan(worst) ? e : std::max(worst, e);
  }
  return worst;
}

double Model::period(const Config& config) const { return curve_period(config); }

}  // namespace strand
