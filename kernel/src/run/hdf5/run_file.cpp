// run.h5 through HDF5's C API (Debian libhdf5-dev), in netCDF-4's conventions: every netCDF
// dimension is an HDF5 dimension scale (its coordinate variable), attached to every variable
// along it (H5DS, the high-level library). Every variable over time is extendible along its
// first axis (one row per diagnostics row or snapshot), chunked by rows.
#include "../run_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace strand {

namespace fs = std::filesystem;

namespace {

// An HDF5 handle closed by the function that fits its kind.
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) reset(), id_ = o.id_, close_ = o.close_, o.id_ = H5I_INVALID_HID;
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  void reset() {
    if (id_ >= 0 && close_ != nullptr) close_(id_);
    id_ = H5I_INVALID_HID;
  }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

// The library's own error printing is off: every failure becomes one exception naming the file.
struct QuietErrors {
  QuietErrors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
};

class Failure {
 public:
  explicit Failure(fs::path path) : path_(std::move(path)) {}
  hid_t operator()(hid_t id, std::string_view what) const {
    if (id < 0) throw std::runtime_error(fmt::format("{}: HDF5 {} failed", path_.string(), what));
    return id;
  }
  void operator()(herr_t status, std::string_view what, int) const {
    if (status < 0) throw std::runtime_error(fmt::format("{}: HDF5 {} failed", path_.string(), what));
  }

 private:
  fs::path path_;
};

Handle string_type() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return {t, H5Tclose};
}

}  // namespace

// The variable of a diagnostics column: t is the group's coordinate variable time.
std::string diagnostics_variable(const std::string& column) { return column == "t" ? "time" : column; }

struct RunFile::Impl {
  fs::path path;
  Failure check;
  Handle file, diagnostics;               // the root holds the snapshots, /diagnostics the rows
  std::vector<std::string> diag_columns;  // t first
  std::vector<Handle> diag_sets;          // one per column
  Handle snap_t, snap_index;              // one value per snapshot
  std::vector<std::string> snap_columns;  // curve (point), position (time, point, component), then the
                                          // point data (time, point) and vectors (time, point, component)
  std::vector<Handle> snap_sets;          // one per column after curve
  std::vector<int> snap_ranks;            // their ranks (2 or 3)
  hsize_t points = 0;                     // per snapshot (0: no snapshot yet)
  std::vector<std::string> curve_names;
  std::vector<unsigned char> curve_closed;

  explicit Impl(fs::path p) : path(std::move(p)), check(path) {}

  // --- attributes ---
  void write_string(hid_t obj, const char* name, const std::string& value) const {
    Handle type = string_type(), space(check(H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
    Handle a(check(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
    const char* p = value.c_str();
    check(H5Awrite(a.get(), type.get(), &p), name, 0);
  }
  void write_strings(hid_t obj, const char* name, const std::vector<std::string>& values) const {
    const hsize_t n = values.size();
    Handle type = string_type(), space(check(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"), H5Sclose);
    Handle a(check(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
    std::vector<const char*> p;
    for (const auto& v : values) p.push_back(v.c_str());
    check(H5Awrite(a.get(), type.get(), p.data()), name, 0);
  }
  // One value (scalar) or n values (a 1-D array, also for n = 1).
  void write_number(hid_t obj, const char* name, hid_t type, const void* values, std::optional<hsize_t> n) const {
    Handle space(check(n ? H5Screate_simple(1, &*n, nullptr) : H5Screate(H5S_SCALAR), "H5Screate"), H5Sclose);
    Handle a(check(H5Acreate2(obj, name, type, space.get(), H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
    check(H5Awrite(a.get(), type, values), name, 0);
  }
  std::vector<std::string> read_strings(hid_t obj, const char* name) const {
    Handle a(check(H5Aopen(obj, name, H5P_DEFAULT), name), H5Aclose);
    Handle space(check(H5Aget_space(a.get()), name), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space.get());
    std::vector<char*> p(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
    Handle type = string_type();
    check(H5Aread(a.get(), type.get(), p.data()), name, 0);
    std::vector<std::string> out(p.begin(), p.end());
    H5Dvlen_reclaim(type.get(), space.get(), H5P_DEFAULT, p.data());
    return out;
  }

  // --- extendible datasets: rows along the first axis, each `width` values (0: 1-D), or `width`
  // x 3 (components: a rank-3 dataset) ---
  Handle create_rows(hid_t group, const std::string& name, hid_t type, hsize_t width, hsize_t chunk_rows,
                     bool vectors = false) const {
    const int rank = width == 0 ? 1 : vectors ? 3 : 2;
    const hsize_t dims[3] = {0, width, 3}, max[3] = {H5S_UNLIMITED, width, 3}, chunk[3] = {chunk_rows, width, 3};
    Handle space(check(H5Screate_simple(rank, dims, max), "H5Screate_simple"), H5Sclose);
    Handle plist(check(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"), H5Pclose);
    check(H5Pset_chunk(plist.get(), rank, chunk), "H5Pset_chunk", 0);
    return {check(H5Dcreate2(group, name.c_str(), type, space.get(), H5P_DEFAULT, plist.get(), H5P_DEFAULT),
                  "create dataset " + name),
            H5Dclose};
  }
  Handle open_set(hid_t group, const std::string& name) const {
    return {check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose};
  }
  hsize_t rows(hid_t set) const {
    Handle space(check(H5Dget_space(set), "H5Dget_space"), H5Sclose);
    hsize_t dims[3] = {0, 0, 0};
    check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "H5Sget_simple_extent_dims");
    return dims[0];
  }
  void resize(hid_t set, hsize_t n, hsize_t width) const {
    const hsize_t dims[3] = {n, width, 3};
    check(H5Dset_extent(set, dims), "H5Dset_extent", 0);
  }
  // Appends one row (width values, width x 3 with vectors; 1 for a 1-D dataset).
  void append(hid_t set, hid_t type, const void* data, hsize_t width, bool vectors = false) const {
    const int rank = width == 0 ? 1 : vectors ? 3 : 2;
    const hsize_t n = rows(set), w = std::max<hsize_t>(width, 1);
    resize(set, n + 1, width);
    Handle file_space(check(H5Dget_space(set), "H5Dget_space"), H5Sclose);
    const hsize_t start[3] = {n, 0, 0}, count[3] = {1, w, 3};
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), "select", 0);
    Handle mem(check(H5Screate_simple(rank, count, nullptr), "H5Screate_simple"), H5Sclose);
    check(H5Dwrite(set, type, mem.get(), file_space.get(), H5P_DEFAULT, data), "H5Dwrite", 0);
  }
  std::vector<double> read_column(hid_t set) const {
    std::vector<double> out(rows(set));
    if (!out.empty()) check(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), "H5Dread", 0);
    return out;
  }
  void flush() const { check(H5Fflush(file.get(), H5F_SCOPE_GLOBAL), "H5Fflush", 0); }

  // --- netCDF-4: dimensions are dimension scales, attached along each axis of a variable ---
  void make_dimension(hid_t set, const char* name) const { check(H5DSset_scale(set, name), "H5DSset_scale", 0); }
  void attach(hid_t set, std::initializer_list<hid_t> scales) const {
    unsigned axis = 0;
    for (hid_t scale : scales) check(H5DSattach_scale(set, scale, axis++), "H5DSattach_scale", 0);
  }
  void describe(hid_t set, const std::string& long_name, const std::string& units) const {
    if (!long_name.empty()) write_string(set, "long_name", long_name);
    if (!units.empty()) write_string(set, "units", units);
  }

  void open_groups() {
    diagnostics = Handle(check(H5Gopen2(file.get(), "diagnostics", H5P_DEFAULT), "open /diagnostics"), H5Gclose);
    diag_columns = read_strings(diagnostics.get(), "columns");
    diag_sets.clear();
    for (const auto& c : diag_columns) diag_sets.push_back(open_set(diagnostics.get(), diagnostics_variable(c)));
    snap_t = open_set(file.get(), "time");
    snap_index = open_set(file.get(), "index");
    if (H5Aexists(file.get(), "columns") > 0) {
      snap_columns = read_strings(file.get(), "columns");
      curve_names = read_strings(file.get(), "curve_names");
      snap_sets.clear();
      snap_ranks.clear();
      for (std::size_t i = 1; i < snap_columns.size(); ++i) {
        snap_sets.push_back(open_set(file.get(), snap_columns[i]));
        Handle space(check(H5Dget_space(snap_sets.back().get()), "H5Dget_space"), H5Sclose);
        snap_ranks.push_back(H5Sget_simple_extent_ndims(space.get()));
      }
      points = rows(open_set(file.get(), "point").get());
      Handle a(check(H5Aopen(file.get(), "curve_closed", H5P_DEFAULT), "curve_closed"), H5Aclose);
      curve_closed.assign(curve_names.size(), 0);
      check(H5Aread(a.get(), H5T_NATIVE_UCHAR, curve_closed.data()), "curve_closed", 0);
    }
  }

  // Every number of the configuration's tables as a root attribute "section.key" (the
  // physical parameters with the numerical ones; arrays and arrays of tables are in config).
  void write_parameters(hid_t root, const std::string& config_toml) const {
    toml::table t;
    try {
      t = toml::parse(config_toml);
    } catch (const toml::parse_error&) {
      return;  // not reached: the text is the validated config's own
    }
    for (const auto& [section, value] : t) {
      const toml::table* keys = value.as_table();
      if (!keys) continue;
      for (const auto& [key, v] : *keys) {
        const std::string name = fmt::format("{}.{}", section.str(), key.str());
        if (const auto* i = v.as_integer()) {
          const long long x = i->get();
          write_number(root, name.c_str(), H5T_NATIVE_LLONG, &x, std::nullopt);
        } else if (const auto* d = v.as_floating_point()) {
          const double x = d->get();
          write_number(root, name.c_str(), H5T_NATIVE_DOUBLE, &x, std::nullopt);
        } else if (const auto* b = v.as_boolean()) {
          const long long x = b->get() ? 1 : 0;
          write_number(root, name.c_str(), H5T_NATIVE_LLONG, &x, std::nullopt);
        }
      }
    }
  }
};

RunFile::RunFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunFile::~RunFile() = default;

std::unique_ptr<RunFile> RunFile::create(const fs::path& path, const RunInfo& info,
                                         const std::vector<std::string>& diagnostic_columns, const RunFileText& text) {
  static const QuietErrors quiet;
  const fs::path tmp = path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
  {
    Impl w(tmp);
    w.file = Handle(w.check(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create"), H5Fclose);
    const hid_t root = w.file.get();
    w.write_string(root, "strand_version", version);
    w.write_string(root, "commit", commit());
    w.write_string(root, "model", info.model);
    w.write_string(root, "scheme", info.scheme);
    const long long n = info.n, adaptive = info.adaptive ? 1 : 0;
    w.write_number(root, "N", H5T_NATIVE_LLONG, &n, std::nullopt);
    w.write_number(root, "dt", H5T_NATIVE_DOUBLE, &info.dt, std::nullopt);
    w.write_number(root, "adaptive", H5T_NATIVE_LLONG, &adaptive, std::nullopt);
    w.write_string(root, "title",
                   fmt::format("strand run of model {}: snapshots (diagnostics in group diagnostics)", info.model));
    w.write_string(root, "config", text.config_toml);
    w.write_parameters(root, text.config_toml);
    // /diagnostics: one variable per column over its own dimension time (the rows' times).
    Handle diag(w.check(H5Gcreate2(root, "diagnostics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "/diagnostics"),
                H5Gclose);
    w.write_strings(diag.get(), "columns", diagnostic_columns);
    std::vector<Handle> sets;
    for (const auto& c : diagnostic_columns)
      sets.push_back(w.create_rows(diag.get(), diagnostics_variable(c), H5T_NATIVE_DOUBLE, 0, 256));
    w.make_dimension(sets[0].get(), "time");
    w.describe(sets[0].get(), "time of the diagnostics row", "time");
    for (std::size_t i = 1; i < sets.size(); ++i) {
      w.attach(sets[i].get(), {sets[0].get()});
      if (i - 1 < text.long_names.size()) w.describe(sets[i].get(), text.long_names[i - 1], text.units[i - 1]);
    }
    // The root: the snapshots over time (their times); point and component come with the first.
    Handle t = w.create_rows(root, "time", H5T_NATIVE_DOUBLE, 0, 64);
    w.make_dimension(t.get(), "time");
    w.describe(t.get(), "time of the snapshot", "time");
    Handle index = w.create_rows(root, "index", H5T_NATIVE_LLONG, 0, 64);
    w.attach(index.get(), {t.get()});
    w.describe(index.get(), "the snapshot's number (snapshots/snap_NNNNNN.vtp)", "");
  }  // closed: complete on disk before it gets its name
  fs::rename(tmp, path);
  return open(path);
}

std::unique_ptr<RunFile> RunFile::open(const fs::path& path) {
  static const QuietErrors quiet;
  auto impl = std::make_unique<Impl>(path);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0)
    throw std::runtime_error(fmt::format(
        "{}: cannot open it as HDF5 (missing, or left unreadable by a kill during a write)", path.string()));
  impl->file = Handle(f, H5Fclose);
  impl->open_groups();
  return std::unique_ptr<RunFile>(new RunFile(std::move(impl)));
}

std::vector<std::string> RunFile::diagnostic_names() const {
  return {impl_->diag_columns.begin() + 1, impl_->diag_columns.end()};
}

void RunFile::add_diagnostics(double t, const std::vector<double>& values) {
  Impl& w = *impl_;
  if (values.size() + 1 != w.diag_sets.size())
    throw std::logic_error(
        fmt::format("{}: a row of {} values for {} columns", w.path.string(), values.size() + 1, w.diag_sets.size()));
  for (std::size_t i = 0; i < values.size(); ++i) w.append(w.diag_sets[i + 1].get(), H5T_NATIVE_DOUBLE, &values[i], 0);
  w.append(w.diag_sets[0].get(), H5T_NATIVE_DOUBLE, &t, 0);  // last: a row counts once its time is there
  w.flush();
}

void RunFile::add_snapshot(std::size_t index, double t, const std::vector<CurveGeometry>& curves) {
  Impl& w = *impl_;
  if (curves.empty())
    throw std::logic_error(fmt::format("{}: a snapshot at t = {} without curves", w.path.string(), t));
  // Every curve's points one after the other along the dimension point.
  std::vector<std::string> columns{"curve", "position"};
  std::vector<std::string> names;
  std::vector<unsigned char> closed;
  hsize_t points = 0;
  for (const auto& c : curves) {
    points += static_cast<hsize_t>(c.points.cols());
    names.push_back(c.name);
    closed.push_back(c.closed ? 1 : 0);
  }
  const std::size_t scalars = curves.front().point_data.size();
  for (const auto& [name, v] : curves.front().point_data) columns.push_back(name);
  for (const auto& [name, v] : curves.front().vector_data) columns.push_back(name);
  std::vector<int> ids;
  std::vector<std::vector<double>> values(columns.size() - 1);  // position, scalars, vectors
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const CurveGeometry& g = curves[c];
    ids.insert(ids.end(), static_cast<std::size_t>(g.points.cols()), static_cast<int>(c));
    values[0].insert(values[0].end(), g.points.data(), g.points.data() + g.points.size());
    std::size_t k = 1;
    for (const auto& [name, v] : g.point_data) {
      values[k].insert(values[k].end(), v.begin(), v.end());
      ++k;
    }
    for (const auto& [name, v] : g.vector_data) {
      values[k].insert(values[k].end(), v.data(), v.data() + v.size());
      ++k;
    }
  }
  const hid_t root = w.file.get();
  if (w.points == 0) {  // the first snapshot fixes the layout
    for (std::size_t i = 2; i < columns.size(); ++i)
      for (const char* taken : {"time", "index", "point", "component", "curve", "position", "diagnostics"})
        if (columns[i] == taken)
          throw std::logic_error(
              fmt::format("{}: a snapshot array named \"{}\", a name run.h5 has for its own", w.path.string(), taken));
    w.write_strings(root, "columns", columns);
    w.write_strings(root, "curve_names", names);
    w.write_number(root, "curve_closed", H5T_NATIVE_UCHAR, closed.data(), closed.size());
    // The dimensions point (0 .. points - 1) and component (x, y, z), with curve over point.
    Handle point, component, curve;
    {
      Handle space(w.check(H5Screate_simple(1, &points, nullptr), "H5Screate_simple"), H5Sclose);
      point = Handle(
          w.check(H5Dcreate2(root, "point", H5T_NATIVE_LLONG, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset point"),
          H5Dclose);
      std::vector<long long> numbers(points);
      for (hsize_t j = 0; j < points; ++j) numbers[j] = static_cast<long long>(j);
      w.check(H5Dwrite(point.get(), H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, numbers.data()), "H5Dwrite", 0);
      w.make_dimension(point.get(), "point");
      w.describe(point.get(), "point number, every curve's points one after the other", "");
      curve =
          Handle(w.check(H5Dcreate2(root, "curve", H5T_NATIVE_INT, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         "create dataset curve"),
                 H5Dclose);
      w.check(H5Dwrite(curve.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, ids.data()), "H5Dwrite", 0);
      w.attach(curve.get(), {point.get()});
      w.describe(curve.get(), "the point's curve (its name: the attribute curve_names)", "");
      const hsize_t three = 3;
      Handle space3(w.check(H5Screate_simple(1, &three, nullptr), "H5Screate_simple"), H5Sclose);
      Handle type = string_type();
      component =
          Handle(w.check(H5Dcreate2(root, "component", type.get(), space3.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                         "create dataset component"),
                 H5Dclose);
      const char* xyz[3] = {"x", "y", "z"};
      w.check(H5Dwrite(component.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, xyz), "H5Dwrite", 0);
      w.make_dimension(component.get(), "component");
    }
    w.snap_sets.clear();
    w.snap_ranks.clear();
    for (std::size_t i = 1; i < columns.size(); ++i) {
      const bool vectors = i == 1 || i >= 2 + scalars;
      w.snap_sets.push_back(w.create_rows(root, columns[i], H5T_NATIVE_DOUBLE, points, 1, vectors));
      w.snap_ranks.push_back(vectors ? 3 : 2);
      const hid_t set = w.snap_sets.back().get();
      if (vectors)
        w.attach(set, {w.snap_t.get(), point.get(), component.get()});
      else
        w.attach(set, {w.snap_t.get(), point.get()});
      w.write_string(set, "coordinates", "curve");
      if (i == 1) w.describe(set, "centreline point", "length");
    }
    w.snap_columns = columns, w.curve_names = names, w.curve_closed = closed, w.points = points;
  } else if (columns != w.snap_columns || names != w.curve_names || closed != w.curve_closed || points != w.points) {
    throw std::logic_error(
        fmt::format("{}: snapshot at t = {} has other curves, points or arrays than the first", w.path.string(), t));
  }
  for (std::size_t i = 0; i < w.snap_sets.size(); ++i)
    w.append(w.snap_sets[i].get(), H5T_NATIVE_DOUBLE, values[i].data(), points, w.snap_ranks[i] == 3);
  const long long idx = static_cast<long long>(index);
  w.append(w.snap_index.get(), H5T_NATIVE_LLONG, &idx, 0);
  w.append(w.snap_t.get(), H5T_NATIVE_DOUBLE, &t, 0);  // last: a snapshot counts once its time is there
  w.flush();
}

std::size_t RunFile::cut(double t) {
  Impl& w = *impl_;
  auto kept = [&](const std::vector<double>& times) {
    return static_cast<hsize_t>(std::find_if(times.begin(), times.end(), [&](double x) { return !keep_time(x, t); }) -
                                times.begin());
  };
  const hsize_t rows = kept(w.read_column(w.diag_sets[0].get()));
  for (auto& s : w.diag_sets) w.resize(s.get(), rows, 0);
  const hsize_t snaps = kept(w.read_column(w.snap_t.get()));
  w.resize(w.snap_t.get(), snaps, 0);
  w.resize(w.snap_index.get(), snaps, 0);
  for (auto& s : w.snap_sets) w.resize(s.get(), snaps, w.points);
  std::size_t next = 0;
  if (snaps > 0) {
    long long last = 0;
    Handle space(w.check(H5Dget_space(w.snap_index.get()), "H5Dget_space"), H5Sclose);
    const hsize_t start = snaps - 1, count = 1;
    w.check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, &start, nullptr, &count, nullptr), "select", 0);
    Handle mem(w.check(H5Screate_simple(1, &count, nullptr), "H5Screate_simple"), H5Sclose);
    w.check(H5Dread(w.snap_index.get(), H5T_NATIVE_LLONG, mem.get(), space.get(), H5P_DEFAULT, &last), "H5Dread", 0);
    next = static_cast<std::size_t>(last) + 1;
  }
  w.flush();
  return next;
}

bool has_hdf5() { return true; }

}  // namespace strand
