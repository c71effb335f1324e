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

int StateLayout::field(std::string_view name) const { return index_of(fields, name, "field"); }
int StateLayout::scalar(std::string_view name) const { return index_of(scalars, name, "scalar"); }

State::State(std::shared_ptr<const StateLayout> layout, int n) : layout_(std::move(layout)), n_(n) {
  data = Eigen::ArrayXd::Zero(static_cast<Eigen::Index>(layout_->fields.size()) * n + layout_->scalars.size());
}

}  // namespace strand
