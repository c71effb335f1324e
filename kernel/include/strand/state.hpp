// The state of a model: named periodic fields (N values each, possibly for several curves)
// and named scalars (L, anchor position, anchor frame, ...), stored contiguously so that a
// scheme does vector arithmetic on the whole state at once.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "strand/api.hpp"

namespace strand {

struct STRAND_API StateLayout {
  std::vector<std::string> fields;
  std::vector<std::string> scalars;
  int field(std::string_view name) const;  // throws std::out_of_range naming the field
  int scalar(std::string_view name) const;
};

class STRAND_API State {
 public:
  State() = default;
  State(std::shared_ptr<const StateLayout> layout, int n);

  const StateLayout& layout() const { return *layout_; }
  std::shared_ptr<const StateLayout> layout_ptr() const { return layout_; }
  int size() const { return n_; }
  int field_count() const { return static_cast<int>(layout_->fields.size()); }
  int scalar_count() const { return static_cast<int>(layout_->scalars.size()); }

  auto field(int i) { return data.segment(static_cast<Eigen::Index>(i) * n_, n_); }
  auto field(int i) const { return data.segment(static_cast<Eigen::Index>(i) * n_, n_); }
  auto fields() { return data.head(static_cast<Eigen::Index>(field_count()) * n_); }
  auto fields() const { return data.head(static_cast<Eigen::Index>(field_count()) * n_); }
  auto scalars() { return data.tail(scalar_count()); }
  auto scalars() const { return data.tail(scalar_count()); }
  double& scalar(int i) { return data[static_cast<Eigen::Index>(field_count()) * n_ + i]; }
  double scalar(int i) const { return data[static_cast<Eigen::Index>(field_count()) * n_ + i]; }

  bool all_finite() const { return data.allFinite(); }

  Eigen::ArrayXd data;  // fields (field-major), then scalars

 private:
  std::shared_ptr<const StateLayout> layout_;
  int n_ = 0;
};

}  // namespace strand
