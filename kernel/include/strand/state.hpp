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

// Where a field or a scalar lives in a State: made once, when the layout is built (at configure
// time), and used in every right-hand side; typed, so a field's place cannot be mistaken for a
// scalar's, and never a literal slot number.
struct FieldId {
  int slot = -1;
  bool valid() const { return slot >= 0; }
  friend bool operator==(FieldId, FieldId) = default;
};
struct ScalarId {
  int slot = -1;
  bool valid() const { return slot >= 0; }
  friend bool operator==(ScalarId, ScalarId) = default;
};

struct STRAND_API StateLayout {
  std::vector<std::string> fields;
  std::vector<std::string> scalars;
  // Appends a field or a scalar; throws std::logic_error if the name is taken.
  FieldId add_field(std::string name);
  ScalarId add_scalar(std::string name);
  // The place of a named slot, for configure time; throws std::out_of_range naming it.
  FieldId field(std::string_view name) const;
  ScalarId scalar(std::string_view name) const;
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

  // Field i of field_count() (the kernel's loops over every field); a model uses its ids.
  auto field(int i) { return data.segment(static_cast<Eigen::Index>(i) * n_, n_); }
  auto field(int i) const { return data.segment(static_cast<Eigen::Index>(i) * n_, n_); }
  auto operator[](FieldId f) { return field(f.slot); }
  auto operator[](FieldId f) const { return field(f.slot); }
  double& operator[](ScalarId s) { return scalar(s.slot); }
  double operator[](ScalarId s) const { return scalar(s.slot); }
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
