#include "strand/run/record.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace strand {

std::vector<double> Record::column(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range(fmt::format("no diagnostic '{}'", name));
  const auto col = static_cast<std::size_t>(it - names.begin());
  std::vector<double> out;
  for (const auto& r : rows) out.push_back(r.at(col));
  return out;
}

double Record::at(double time, std::string_view name) const {
  const std::vector<double> values = column(name);
  for (std::size_t i = 0; i < t.size(); ++i)
    if (std::abs(t[i] - time) < 1e-9) return values[i];
  throw std::out_of_range(fmt::format("no diagnostics row at t = {}", time));
}

ModelPtr make_model(const strand_plugin_descriptor* descriptor) {
  return ModelPtr(descriptor->create(), descriptor->destroy);
}

Record record(Model& model, std::string_view toml, const std::vector<std::string>& sets) {
  Config config = Config::from_string(toml, "record.toml");
  for (const auto& s : sets) config.set(s);
  validated_spec(model, config);
  Simulation sim(model, config);
  Record r;
  r.names = sim.diagnostic_names();
  Observer obs;
  obs.diagnostics = [&](double t, const State&, const std::vector<double>& row) {
    r.t.push_back(t);
    r.rows.push_back(row);
  };
  r.result = sim.run(obs);
  return r;
}

}  // namespace strand
