#include "strand/io/curve_keys.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "strand/error.hpp"
#include "strand/io/config.hpp"

namespace strand {

namespace {

std::string curve_doc(const char* axis) {
  return fmt::format("{}(a) of the initial curve, a formula in a over [0, period) (pi available)", axis);
}

}  // namespace

void declare_curve_keys(ConfigSpec& spec, int dimension) {
  const char* axes[] = {"x", "y", "z"};
  const char* period_doc = "period P of the parameter a (and of alpha); default grid.period, else 1";
  const char* shift_doc = "period vector p with X(a + P) = X(a) + p; absent for a closed curve";
  const std::string points_doc = fmt::format(
      "the curve as M points instead of formulas: {} of X(a_j), a_j = j P / M (M even, >= 4; "
      "equally spaced in a, not necessarily in arclength), trigonometrically interpolated",
      dimension == 3 ? "x0, y0, z0, x1, ..." : "x0, y0, x1, y1, ...");
  // The formulas and points of both forms are may_be_absent: require_curves (run as the spec's
  // check) demands one form, and in it either every formula or the points.
  for (const char* table : {"curve", "filament"}) {
    if (std::string_view(table) == "filament")
      spec.add_table_array("filament", "one initial curve per [[filament]] table (instead of [curve])");
    for (int d = 0; d < dimension; ++d)
      spec.add(fmt::format("{}.{}", table, axes[d]), ValueType::string, std::nullopt, curve_doc(axes[d]))
          .may_be_absent();
    spec.add(fmt::format("{}.points", table), ValueType::real_array, std::nullopt, points_doc)
        .at_least(4 * dimension)
        .may_be_absent();
    spec.add(fmt::format("{}.file", table), ValueType::string, std::nullopt,
             fmt::format("the curve's points from a text file instead (path relative to this config file): one "
                         "point {} a line, separated by commas or blanks, '#' comments; read as points",
                         dimension == 3 ? "x, y, z" : "x, y"))
        .file_path()
        .may_be_absent();
    spec.add(fmt::format("{}.period", table), ValueType::real, std::nullopt, period_doc)
        .greater_than(0.0)
        .may_be_absent();
    spec.add(fmt::format("{}.shift", table), ValueType::real_array, std::nullopt, shift_doc)
        .at_least(dimension)
        .at_most(dimension)
        .may_be_absent();
  }
  spec.add_check("curves", [dimension](const Config& config) { require_curves(config, dimension); });
}

void require_curves(const Config& config, int dimension) {
  const char* axes[] = {"x", "y", "z"};
  const int dims = std::clamp(dimension, 1, 3);
  auto given = [&](const std::string& table) {
    std::vector<std::string> keys;
    for (int d = 0; d < dims; ++d)
      if (config.has(fmt::format("{}.{}", table, axes[d]))) keys.push_back(fmt::format("{}.{}", table, axes[d]));
    for (const char* form : {".points", ".file"})
      if (config.has(table + form)) keys.push_back(table + form);
    return keys;
  };
  // One curve's table: every formula, or the points (a missing formula of a [[filament]] table
  // is located at the table's header, one of [curve] at the file).
  auto complete = [&](const std::string& table, bool element) {
    const std::vector<std::string> keys = given(table);
    if (config.has(table + ".points") || config.has(table + ".file")) {
      if (keys.size() > 1)
        throw InputError(fmt::format("{}: {} and {} both given; give the curve's formulas, its points or its file",
                                     config.where(keys[0]), Config::shown(keys[0]), Config::shown(keys.back())));
      return;
    }
    for (int d = 0; d < dims; ++d)
      if (const std::string key = fmt::format("{}.{}", table, axes[d]); !config.has(key))
        throw InputError(fmt::format("{}: missing required key '{}' ({})",
                                     element ? config.where(key) : config.source(), Config::shown(key),
                                     curve_doc(axes[d])));
  };
  const std::size_t tables = config.count("filament");
  if (tables > 0) {
    if (const auto keys = given("curve"); !keys.empty())
      throw InputError(fmt::format("{}: [curve] and [[filament]] both given; use one form", config.where(keys[0])));
    for (std::size_t i = 1; i <= tables; ++i) complete(fmt::format("filament.{}", i), true);
    return;
  }
  if (given("curve").empty() && !config.written("curve"))
    throw InputError(
        fmt::format("{}: give the initial curve as [curve] ({}, points or file) or as one or more [[filament]] tables",
                    config.source(), dims == 3 ? "x, y, z" : "x, y"));
  complete("curve", false);
}

std::vector<std::string> curve_tables(const Config& config) {
  const std::size_t n = config.count("filament");
  if (n == 0) return {"curve"};
  std::vector<std::string> out;
  for (std::size_t i = 1; i <= n; ++i) out.push_back(fmt::format("filament.{}", i));
  return out;
}

double curve_period(const Config& config) {
  // Every period given must agree; the first one found is the grid's.
  std::optional<double> period;
  std::string first;
  auto take = [&](const std::string& key) {
    if (!config.has(key)) return;
    const double p = config.real(key);
    if (!period) {
      period = p, first = key;
    } else if (p != *period) {
      config.fail(key, fmt::format("every curve shares the grid's period: {} = {:.17g} ({})", first, *period,
                                   config.where(first)));
    }
  };
  take("grid.period");
  for (const auto& table : curve_tables(config)) take(table + ".period");
  return period.value_or(1.0);
}

}  // namespace strand
