#include "strand/geometry/filament.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace strand::space {

namespace {
constexpr const char* anchor_names[] = {"x0", "y0", "z0", "tx0", "ty0", "tz0", "n1x0", "n1y0", "n1z0"};

int find(const std::vector<std::string>& names, std::string_view name, const char* what) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  throw std::logic_error(fmt::format("the filaments have no {} '{}' (FilamentFields)", what, name));
}
}  // namespace

FilamentField FilamentSet::field(std::string_view name) const { return {find(fields_.fields, name, "field")}; }
FilamentScalar FilamentSet::scalar(std::string_view name) const { return {find(fields_.scalars, name, "scalar")}; }

Diagnostic Filament::column(Diagnostic d) const {
  d.name += suffix_;
  if (!d.scale.empty()) d.scale += suffix_;
  return d;
}

std::string Filament::key(std::string_view key) const { return fmt::format("{}.{}", key_prefix_, key); }

Field Filament::kappa1(const State& u) const { return u[kappa1_]; }
Field Filament::kappa2(const State& u) const {
  return kappa2_.valid() ? Field(u[kappa2_]) : Field(Field::Zero(u.size()));
}
Field Filament::omega(const State& u) const { return u[omega_]; }
double Filament::length(const State& u) const { return u[length_]; }

Anchor Filament::anchor(const State& u) const {
  Anchor a;
  for (int d = 0; d < 3; ++d) {
    a.x[d] = u.scalar(anchor_.slot + d);
    a.frame(d, 0) = u.scalar(anchor_.slot + 3 + d);
    a.frame(d, 1) = u.scalar(anchor_.slot + 6 + d);
  }
  a.frame.col(2) = a.frame.col(0).cross(a.frame.col(1));
  return a;
}

void Filament::write_anchor(const Anchor& a, State& u) const {
  for (int d = 0; d < 3; ++d) {
    u.scalar(anchor_.slot + d) = a.x[d];
    u.scalar(anchor_.slot + 3 + d) = a.frame(d, 0);
    u.scalar(anchor_.slot + 6 + d) = a.frame(d, 1);
  }
}

void Filament::write(const Intrinsic& in, State& u) const {
  u[kappa1_] = in.kappa1;
  if (kappa2_.valid()) u[kappa2_] = in.kappa2;
  u[omega_] = in.omega;
  u[length_] = in.length;
  write_anchor(in.anchor, u);
}

void Filament::store(const Rates& r, State& dudt) const {
  dudt[kappa1_] = r.kappa1_t;
  if (kappa2_.valid()) dudt[kappa2_] = r.kappa2_t;
  dudt[omega_] = r.omega_t;
  dudt[length_] = r.length_t;
  for (int d = 0; d < 3; ++d) {
    dudt.scalar(anchor_.slot + d) = r.anchor_x_t[d];
    dudt.scalar(anchor_.slot + 3 + d) = r.anchor_frame_t(d, 0);
    dudt.scalar(anchor_.slot + 6 + d) = r.anchor_frame_t(d, 1);
  }
}

void Filament::orthonormalise(State& u) const {
  if (kind_ != FilamentFields::Kind::frame) return;
  Anchor a = anchor(u);
  const Eigen::Vector3d t = a.frame.col(0).normalized();
  const Eigen::Vector3d n1 = (a.frame.col(1) - a.frame.col(1).dot(t) * t).normalized();
  a.frame.col(0) = t;
  a.frame.col(1) = n1;
  write_anchor(a, u);
}

double Filament::wavenumber(const SpectralGrid& grid, int k, double length) const {
  return grid.wavenumber(k) * grid.period() / length;
}

Reconstruction Filament::reconstruct(const SpectralGrid& grid, const State& u, int refine) const {
  if (kind_ == FilamentFields::Kind::frame)
    return space::reconstruct(grid, kappa1(u), kappa2(u), omega(u), length(u), anchor(u), shift_, refine);
  Reconstruction rec;
  rec.points = points(grid, u);
  return rec;
}

Eigen::Matrix3Xd Filament::points(const SpectralGrid& grid, const State& u) const {
  if (kind_ == FilamentFields::Kind::frame) return reconstruct(grid, u).points;
  const Field alpha = grid.nodes() / grid.period();
  Eigen::Matrix3Xd x(3, grid.size());
  for (int d = 0; d < 3; ++d) x.row(d) = (u[point_id(d)] + shift_[d] * alpha).matrix().transpose();
  return x;
}

void FilamentSet::declare(ConfigSpec& spec) { declare_curve_keys(spec, 3); }

void FilamentSet::declare_key(ConfigSpec& spec, const std::string& name, ValueType type, std::optional<Value> fallback,
                              const std::string& doc, const std::function<void(KeySpec&)>& limits) {
  for (const std::string table : {"curve", "filament"}) {
    KeySpec& k = spec.add(table + "." + name, type, fallback, doc);
    if (limits) limits(k);
    // Without a default, validate() demands filament.<name> in every [[filament]] table; the
    // [curve] form's key may be absent from a [[filament]] run, so it is checked below.
    if (!fallback && table == "curve") k.may_be_absent();
  }
  if (fallback) return;
  spec.add_check("required curve." + name, [name, doc](const Config& config) {
    if (config.count("filament") == 0 && !config.has("curve." + name))
      throw InputError(fmt::format("{}: missing required key 'curve.{}' ({})", config.where("curve.x"), name, doc));
  });
}

FilamentSet::FilamentSet(const Config& config, const SpectralGrid& grid, FilamentFields fields,
                         std::vector<std::string> global_fields, std::vector<std::string> global_scalars)
    : fields_(std::move(fields)) {
  require_curves(config, 3);
  const std::vector<std::string> tables = curve_tables(config);
  const bool several = tables.size() > 1;
  StateLayout layout;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    Filament f;
    f.index_ = static_cast<int>(i);
    f.suffix_ = several ? fmt::format("_{}", i + 1) : "";
    f.name_ = several ? fmt::format("filament_{}", i + 1) : "curve";
    f.key_prefix_ = tables[i];
    f.formula_ = std::make_shared<const CurveFormula>(read_curve(config, 3, tables[i]));
    if (f.formula_->period != grid.period())
      throw std::logic_error(
          fmt::format("{}: the curve's period {} is not the grid's {}", tables[i], f.formula_->period, grid.period()));
    f.shift_ = f.formula_->shift;
    f.kind_ = fields_.kind;
    auto add_field = [&](const std::string& name) { return layout.add_field(name + f.suffix_); };
    auto add_scalar = [&](const std::string& name) { return layout.add_scalar(name + f.suffix_); };
    if (fields_.kind == FilamentFields::Kind::frame) {
      f.kappa1_ = add_field(fields_.kappa1);
      if (!fields_.kappa2.empty()) f.kappa2_ = add_field(fields_.kappa2);
      f.omega_ = add_field(fields_.omega);
      f.length_ = add_scalar("L");
      f.anchor_ = add_scalar(anchor_names[0]);
      for (int a = 1; a < 9; ++a) add_scalar(anchor_names[a]);
    } else {
      f.x_ = add_field("x");
      add_field("y");
      add_field("z");
    }
    for (const auto& name : fields_.fields) f.fields_.push_back(add_field(name));
    for (const auto& name : fields_.scalars) f.scalars_.push_back(add_scalar(name));
    filaments_.push_back(std::move(f));
  }
  for (auto& name : global_fields) layout.add_field(std::move(name));
  for (auto& name : global_scalars) layout.add_scalar(std::move(name));
  layout_ = std::make_shared<const StateLayout>(std::move(layout));
}

State FilamentSet::initial_state(const SpectralGrid& grid) const {
  State u(layout_, grid.size());
  u.data.setZero();
  for (const Filament& f : filaments_) {
    const EqualArclengthCurve c = equal_arclength(f.formula(), grid.size());
    if (fields_.kind == FilamentFields::Kind::frame) {
      f.write(intrinsic(grid, c), u);
    } else {
      const Eigen::MatrixXd y = periodic_part(c.points, f.shift());
      for (int d = 0; d < 3; ++d) u[f.point_id(d)] = y.row(d).transpose().array();
    }
  }
  return u;
}

void FilamentSet::project(State& u) const {
  for (const Filament& f : filaments_) f.orthonormalise(u);
}

}  // namespace strand::space
