#include "strand/state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace strand {

namespace {
int index_of(const std::vector<std::string>& names, std::string_view name, const char* what) {
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range(fmt::format("state has no {} named '{}'", what, name));
  return static_cast<int>(it - names.begin());
}
}  // namespace

FieldId StateLayout::field(std::string_view name) const { return {index_of(fields, name, "field")}; }
ScalarId StateLayout::scalar(std::string_view name) const { return {index_of(scalars, name, "scalar")}; }

namespace {
int append(std::vector<std::string>& names, std::string name, const char* what) {
  if (std::find(names.begin(), names.end(), name) != names.end())
    throw std::logic_error(fmt::format("state layout: a second {} named '{}'", what, name));
  names.push_back(std::move(name));
  return static_cast<int>(names.size()) - 1;
}
}  // namespace

FieldId StateLayout::add_field(std::string name) { return {append(fields, std::move(name), "field")}; }
ScalarId StateLayout::add_scalar(std::string name) { return {append(scalars, std::move(name), "scalar")}; }

State::State(std::shared_ptr<const StateLayout> layout, int n) : layout_(std::move(layout)), n_(n) {
  data = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(layout_->fields.size()) * n + layout_->scalars.size());
}

}  // namespace strand
