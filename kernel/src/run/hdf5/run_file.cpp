// run.h5 through HDF5's C API (Debian libhdf5-dev). Every dataset is extendible along its first
// axis (one row per diagnostics row or snapshot), chunked by rows.
#include "../run_file.hpp"

#include <fmt/format.h>
#include <hdf5.h>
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

struct RunFile::Impl {
  fs::path path;
  Failure check;
  Handle file, diagnostics, snapshots;
  std::vector<std::string> diag_columns;  // t first
  std::vector<Handle> diag_sets;          // one per column
  Handle snap_t, snap_index;              // one value per snapshot
  std::vector<std::string> snap_columns;  // curve, x, y, z, ... (no t)
  std::vector<Handle> snap_sets;          // snapshots x points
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

  // --- extendible datasets: rows along the first axis, `width` values each (0: 1-D) ---
  Handle create_rows(hid_t group, const std::string& name, hid_t type, hsize_t width, hsize_t chunk_rows) const {
    const int rank = width == 0 ? 1 : 2;
    const hsize_t dims[2] = {0, width}, max[2] = {H5S_UNLIMITED, width}, chunk[2] = {chunk_rows, width};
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
    hsize_t dims[2] = {0, 0};
    check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "H5Sget_simple_extent_dims");
    return dims[0];
  }
  void resize(hid_t set, hsize_t n, hsize_t width) const {
    const hsize_t dims[2] = {n, width};
    check(H5Dset_extent(set, dims), "H5Dset_extent", 0);
  }
  // Appends one row (width values; 1 for a 1-D dataset).
  void append(hid_t set, hid_t type, const void* data, hsize_t width) const {
    const int rank = width == 0 ? 1 : 2;
    const hsize_t n = rows(set), w = std::max<hsize_t>(width, 1);
    resize(set, n + 1, width);
    Handle file_space(check(H5Dget_space(set), "H5Dget_space"), H5Sclose);
    const hsize_t start[2] = {n, 0}, count[2] = {1, w};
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

  void open_groups() {
    diagnostics = Handle(check(H5Gopen2(file.get(), "diagnostics", H5P_DEFAULT), "open /diagnostics"), H5Gclose);
    snapshots = Handle(check(H5Gopen2(file.get(), "snapshots", H5P_DEFAULT), "open /snapshots"), H5Gclose);
    diag_columns = read_strings(diagnostics.get(), "columns");
    diag_sets.clear();
    for (const auto& c : diag_columns) diag_sets.push_back(open_set(diagnostics.get(), c));
    snap_t = open_set(snapshots.get(), "t");
    snap_index = open_set(snapshots.get(), "index");
    if (H5Aexists(snapshots.get(), "columns") > 0) {
      snap_columns = read_strings(snapshots.get(), "columns");
      curve_names = read_strings(snapshots.get(), "curve_names");
      snap_sets.clear();
      for (const auto& c : snap_columns) snap_sets.push_back(open_set(snapshots.get(), c));
      Handle space(check(H5Dget_space(snap_sets.front().get()), "H5Dget_space"), H5Sclose);
      hsize_t dims[2] = {0, 0};
      check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), "H5Sget_simple_extent_dims");
      points = dims[1];
      Handle a(check(H5Aopen(snapshots.get(), "curve_closed", H5P_DEFAULT), "curve_closed"), H5Aclose);
      curve_closed.assign(curve_names.size(), 0);
      check(H5Aread(a.get(), H5T_NATIVE_UCHAR, curve_closed.data()), "curve_closed", 0);
    }
  }
};

RunFile::RunFile(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunFile::~RunFile() = default;

std::unique_ptr<RunFile> RunFile::create(const fs::path& path, const RunInfo& info,
                                         const std::vector<std::string>& diagnostic_columns) {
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
    Handle diag(w.check(H5Gcreate2(root, "diagnostics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "/diagnostics"),
                H5Gclose);
    w.write_strings(diag.get(), "columns", diagnostic_columns);
    for (const auto& c : diagnostic_columns) w.create_rows(diag.get(), c, H5T_NATIVE_DOUBLE, 0, 256);
    Handle snaps(w.check(H5Gcreate2(root, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "/snapshots"), H5Gclose);
    w.create_rows(snaps.get(), "t", H5T_NATIVE_DOUBLE, 0, 64);
    w.create_rows(snaps.get(), "index", H5T_NATIVE_LLONG, 0, 64);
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
  // The CSV's columns, every curve's points one after the other.
  std::vector<std::string> columns{"curve", "x", "y", "z"};
  std::vector<std::string> names;
  std::vector<unsigned char> closed;
  hsize_t points = 0;
  for (const auto& c : curves) {
    points += static_cast<hsize_t>(c.points.cols());
    names.push_back(c.name);
    closed.push_back(c.closed ? 1 : 0);
  }
  for (const auto& [name, v] : curves.front().point_data) columns.push_back(name);
  for (const auto& [name, v] : curves.front().vector_data)
    for (const char* axis : {"_x", "_y", "_z"}) columns.push_back(name + axis);
  std::vector<int> ids;
  std::vector<std::vector<double>> values(columns.size() - 1);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const CurveGeometry& g = curves[c];
    for (Eigen::Index j = 0; j < g.points.cols(); ++j) {
      ids.push_back(static_cast<int>(c));
      std::size_t k = 0;
      for (int d = 0; d < 3; ++d) values[k++].push_back(g.points(d, j));
      for (const auto& [name, v] : g.point_data) values[k++].push_back(v[j]);
      for (const auto& [name, v] : g.vector_data)
        for (int d = 0; d < 3; ++d) values[k++].push_back(v(d, j));
    }
  }
  if (w.points == 0) {  // the first snapshot fixes the layout
    w.write_strings(w.snapshots.get(), "columns", columns);
    w.write_strings(w.snapshots.get(), "curve_names", names);
    w.write_number(w.snapshots.get(), "curve_closed", H5T_NATIVE_UCHAR, closed.data(), closed.size());
    w.snap_sets.clear();
    for (std::size_t i = 0; i < columns.size(); ++i)
      w.snap_sets.push_back(
          w.create_rows(w.snapshots.get(), columns[i], i == 0 ? H5T_NATIVE_INT : H5T_NATIVE_DOUBLE, points, 1));
    w.snap_columns = columns, w.curve_names = names, w.curve_closed = closed, w.points = points;
  } else if (columns != w.snap_columns || names != w.curve_names || closed != w.curve_closed || points != w.points) {
    throw std::logic_error(
        fmt::format("{}: snapshot at t = {} has other curves, points or arrays than the first", w.path.string(), t));
  }
  w.append(w.snap_sets[0].get(), H5T_NATIVE_INT, ids.data(), points);
  for (std::size_t i = 1; i < columns.size(); ++i)
    w.append(w.snap_sets[i].get(), H5T_NATIVE_DOUBLE, values[i - 1].data(), points);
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
