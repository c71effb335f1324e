#include "strand/plugin/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "strand/io/curve_keys.hpp"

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

DiagnosticId DiagnosticTable::add(Diagnostic d) {
  for (const Diagnostic& c : columns_)
    if (c.name == d.name) throw std::logic_error(fmt::format("diagnostics: a second column named '{}'", d.name));
  if (d.role == Role::closure && d.watch_every == 0) d.watch_every = default_closure_watch;
  if (d.jump_limit && d.watch_every == 0)
    throw std::logic_error(fmt::format("diagnostics: '{}' must not jump, so it must be watched", d.name));
  columns_.push_back(std::move(d));
  return {static_cast<int>(columns_.size()) - 1};
}

Measurement::Measurement(std::size_t columns) : values_(columns, NAN), wanted_(columns, false), set_(columns, false) {}

void Measurement::set(DiagnosticId d, double value) {
  const auto i = static_cast<std::size_t>(d.index);
  values_.at(i) = value;
  set_[i] = true;
}

void Measurement::want(std::size_t column, bool wanted) {
  wanted_.at(column) = wanted;
  set_[column] = false;
  values_[column] = NAN;
}

bool Measurement::anything_wanted() const { return std::find(wanted_.begin(), wanted_.end(), true) != wanted_.end(); }

std::optional<std::size_t> Measurement::first_unset() const {
  for (std::size_t i = 0; i < wanted_.size(); ++i)
    if (wanted_[i] && !set_[i]) return i;
  return std::nullopt;
}

std::vector<Diagnostic> declared_diagnostics(Model& model) {
  DiagnosticTable table;
  model.declare_diagnostics(table);
  return table.columns();
}

double Model::period(const Config& config) const { return curve_period(config); }

}  // namespace strand
