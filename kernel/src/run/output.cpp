#include "strand/run/output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "run_file.hpp"
#include "strand/error.hpp"
#include "strand/run/checkpoint.hpp"
#include "strand/run/simulation.hpp"

namespace strand {

namespace fs = std::filesystem;

namespace {
// A file being written: hidden, beside its final name (a rename within one folder is atomic).
fs::path temporary_name(const fs::path& path) {
  return path.parent_path() / fmt::format(".{}.tmp{}", path.filename().string(), ::getpid());
}
bool is_temporary_name(const std::string& name) {
  const std::size_t tmp = name.rfind(".tmp");
  return name.size() > 1 && name[0] == '.' && tmp != std::string::npos && tmp > 1 && tmp + 4 < name.size() &&
         std::all_of(name.begin() + static_cast<std::ptrdiff_t>(tmp + 4), name.end(),
                     [](unsigned char c) { return std::isdigit(c) != 0; });
}
// snap_<digits>.vtp or .csv
bool is_snapshot_name(const std::string& name) {
  return name.size() > 9 && name.starts_with("snap_") && (name.ends_with(".vtp") || name.ends_with(".csv")) &&
         std::all_of(name.begin() + 5, name.end() - 4, [](unsigned char c) { return std::isdigit(c) != 0; });
}
// What a killed writer left: its temporary files (never read by anyone).
void remove_temporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (is_temporary_name(e.path().filename().string())) fs::remove(e.path(), ec);
}
}  // namespace

void write_atomically(const fs::path& path, const std::string& content) {
  const fs::path tmp = temporary_name(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("write to {} failed", tmp.string()));
  }
  fs::rename(tmp, path);
}

namespace {

constexpr const char* pvd_head =
    "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
constexpr const char* pvd_tail = "</Collection>\n</VTKFile>\n";

// Writes all of data at offset (append mode when offset < 0), retrying short writes.
void write_fd(int fd, const std::string& data, std::int64_t offset, const fs::path& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = offset < 0 ? ::write(fd, data.data() + done, data.size() - done)
                                 : ::pwrite(fd, data.data() + done, data.size() - done,
                                            static_cast<off_t>(offset + static_cast<std::int64_t>(done)));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(fmt::format("write to {} failed: {}", path.string(), std::strerror(errno)));
    done += static_cast<std::size_t>(n);
  }
}

int open_fd(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_WRONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot open {}: {}", path.string(), std::strerror(errno)));
  return fd;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The complete lines of text (a last line without its newline, e.g. cut by a crash, is dropped).
std::vector<std::string> complete_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
    out.push_back(text.substr(begin, end - begin));
  return out;
}

std::string diagnostics_header(const std::vector<std::string>& names) {
  std::string h = "t";
  for (const auto& n : names) h += "," + n;
  return h + '\n';
}

// A point-data name becomes a CSV column and an XML attribute: no separators, quotes, markup,
// comment marks or white space.
void check_array_name(std::size_t c, const CurveGeometry& g, const char* kind, const std::string& name) {
  bool ok = !name.empty();
  for (unsigned char ch : name)
    if (ch <= ' ' || ch == 127 || std::strchr(",\"'<>&#", ch) != nullptr) ok = false;
  if (!ok)
    throw std::logic_error(
        fmt::format("snapshot curve {} (\"{}\"): {} name \"{}\" is empty or has a character "
                    "that a CSV column or XML attribute cannot hold",
                    c, g.name, kind, name));
}

template <class Pairs>
void check_same_names(std::size_t c, const CurveGeometry& g, const CurveGeometry& first, const Pairs& mine,
                      const Pairs& theirs, const char* kind) {
  for (std::size_t i = 0; i < std::max(mine.size(), theirs.size()); ++i) {
    if (i >= mine.size())
      throw std::logic_error(
          fmt::format("snapshot curve {} (\"{}\") lacks {} \"{}\" of curve 0 (\"{}\"): every "
                      "curve needs the same {} names in the same order",
                      c, g.name, kind, theirs[i].first, first.name, kind));
    if (i >= theirs.size())
      throw std::logic_error(
          fmt::format("snapshot curve {} (\"{}\") has {} \"{}\" that curve 0 (\"{}\") lacks: "
                      "every curve needs the same {} names in the same order",
                      c, g.name, kind, mine[i].first, first.name, kind));
    if (mine[i].first != theirs[i].first)
      throw std::logic_error(
          fmt::format("snapshot curve {} (\"{}\") has {} \"{}\" where curve 0 (\"{}\") has \"{}\": "
                      "every curve needs the same {} names in the same order",
                      c, g.name, kind, mine[i].first, first.name, theirs[i].first, kind));
  }
}

std::string comment_safe(std::string s) {
  for (std::size_t p; (p = s.find("--")) != std::string::npos;) s.replace(p, 2, "- -");
  if (!s.empty() && s.back() == '-') s += ' ';
  return s;
}

// VTK's ASCII encoding of a string array: the character codes, each string ended by 0.
template <class Out>
void append_strings(Out out, const char* name, const std::vector<std::string>& values) {
  fmt::format_to(out, "<DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"{}\" format=\"ascii\">", name,
                 values.size());
  for (const auto& v : values) {
    for (unsigned char ch : v) fmt::format_to(out, "{} ", static_cast<int>(ch));
    fmt::format_to(out, "0 ");
  }
  fmt::format_to(out, "</DataArray>\n");
}

// The appended data block of a .vtp: each array is VTK's zlib-compressed layout with UInt64
// headers (number of blocks, block size, size of the last block, each block's compressed size),
// then the blocks. The <DataArray> tag names its offset in the block.
class Appended {
 public:
  // Appends the bytes of values as one array; returns its tag's attributes after the name.
  template <class T>
  std::string add(const std::vector<T>& values) {
    const std::size_t offset = data_.size();
    const auto* bytes = reinterpret_cast<const Bytef*>(values.data());
    const std::size_t size = values.size() * sizeof(T);
    std::vector<std::uint64_t> header{0, block, 0};
    std::string blocks;
    for (std::size_t at = 0; at < size; at += block) {
      const std::size_t n = std::min(block, size - at);
      uLongf packed = compressBound(static_cast<uLong>(n));
      const std::size_t before = blocks.size();
      blocks.resize(before + packed);
      if (compress2(reinterpret_cast<Bytef*>(blocks.data() + before), &packed, bytes + at, static_cast<uLong>(n),
                    level) != Z_OK)
        throw std::runtime_error("zlib could not compress a snapshot array");
      blocks.resize(before + packed);
      header.push_back(packed);
      ++header[0];
      header[2] = n;  // the last block's size: equal to block when it is full
    }
    data_.append(reinterpret_cast<const char*>(header.data()), header.size() * sizeof(std::uint64_t));
    data_ += blocks;
    return fmt::format("format=\"appended\" offset=\"{}\"/>\n", offset);
  }
  const std::string& data() const { return data_; }

 private:
  // VTK's own block size; level 1 (zlib's fastest): on float64 data the higher levels save a
  // few per cent at several times the cost (share/bench/bench_output.cpp).
  static constexpr std::size_t block = 32768;
  static constexpr int level = 1;
  std::string data_;
};

std::vector<double> flat(const Eigen::Matrix3Xd& v) { return {v.data(), v.data() + v.size()}; }

std::string snapshot_vtp(double t, const RunInfo& info, const std::vector<CurveGeometry>& curves) {
  Eigen::Index points = 0;
  for (const auto& c : curves) points += c.points.cols();
  std::string vtp;
  Appended data;
  auto out = std::back_inserter(vtp);
  vtp +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n";
  fmt::format_to(out, "<!-- t = {:.17g}", t);
  for (std::size_t c = 0; c < curves.size(); ++c)
    fmt::format_to(out, "\n     curve {} {}: {} points, {}", c, comment_safe(curves[c].name), curves[c].points.cols(),
                   curves[c].closed ? "closed" : "open");
  vtp += " -->\n<PolyData>\n<FieldData>\n";
  fmt::format_to(
      out, "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n",
      t);
  std::vector<std::string> names;
  for (const auto& c : curves) names.push_back(c.name);
  append_strings(out, "curve_name", names);
  append_strings(out, "model", {info.model});
  append_strings(out, "scheme", {info.scheme});
  append_strings(out, "strand_version", {version});
  append_strings(out, "commit", {commit()});
  fmt::format_to(out, "<DataArray type=\"Int32\" Name=\"N\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n",
                 info.n);
  fmt::format_to(out,
                 "<DataArray type=\"Float64\" Name=\"dt\" NumberOfTuples=\"1\" format=\"ascii\">{:.17g}</DataArray>\n",
                 info.dt);
  vtp += "</FieldData>\n";
  fmt::format_to(out,
                 "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
                 "NumberOfPolys=\"0\">\n<PointData>\n",
                 points, curves.size());
  std::vector<std::int32_t> ids;
  for (std::size_t c = 0; c < curves.size(); ++c) ids.insert(ids.end(), curves[c].points.cols(), std::int32_t(c));
  vtp += "<DataArray type=\"Int32\" Name=\"curve\" " + data.add(ids);
  if (!curves.empty()) {
    for (std::size_t f = 0; f < curves[0].point_data.size(); ++f) {
      std::vector<double> values;
      for (const auto& c : curves)
        values.insert(values.end(), c.point_data[f].second.begin(), c.point_data[f].second.end());
      fmt::format_to(out, "<DataArray type=\"Float64\" Name=\"{}\" ", curves[0].point_data[f].first);
      vtp += data.add(values);
    }
    for (std::size_t f = 0; f < curves[0].vector_data.size(); ++f) {
      std::vector<float> values;  // exact: write_snapshot rounded them to single precision
      for (const auto& c : curves) {
        const auto v = flat(c.vector_data[f].second);
        values.insert(values.end(), v.begin(), v.end());
      }
      fmt::format_to(out, "<DataArray type=\"Float32\" Name=\"{}\" NumberOfComponents=\"3\" ",
                     curves[0].vector_data[f].first);
      vtp += data.add(values);
    }
  }
  std::vector<std::int32_t> cells;
  std::vector<std::uint8_t> closed;
  std::vector<double> xyz;
  std::vector<std::int64_t> connectivity, offsets;
  std::int64_t base = 0;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const CurveGeometry& g = curves[c];
    cells.push_back(std::int32_t(c));
    closed.push_back(g.closed ? 1 : 0);
    const auto v = flat(g.points);
    xyz.insert(xyz.end(), v.begin(), v.end());
    for (Eigen::Index j = 0; j < g.points.cols(); ++j) connectivity.push_back(base + j);
    if (g.closed) connectivity.push_back(base);  // a closed polyline repeats its first point
    offsets.push_back(std::int64_t(connectivity.size()));
    base += g.points.cols();
  }
  vtp += "</PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"curve\" " + data.add(cells);
  vtp += "<DataArray type=\"UInt8\" Name=\"closed\" " + data.add(closed);
  vtp += "</CellData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" " + data.add(xyz);
  vtp += "</Points>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" " + data.add(connectivity);
  vtp += "<DataArray type=\"Int64\" Name=\"offsets\" " + data.add(offsets);
  vtp += "</Lines>\n</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_";
  vtp += data.data();
  vtp += "\n</AppendedData>\n</VTKFile>\n";
  return vtp;
}

std::string snapshot_csv(double t, const RunInfo& info, const std::vector<CurveGeometry>& curves) {
  std::string csv = fmt::format("# strand {} commit {} model={} N={} scheme={} dt={} adaptive={} t={}\n", version,
                                commit(), info.model, info.n, info.scheme, info.dt, info.adaptive, t);
  for (std::size_t c = 0; c < curves.size(); ++c)
    csv += fmt::format("# curve {} {} name={}\n", c, curves[c].closed ? "closed" : "open", curves[c].name);
  csv += "curve,x,y,z";
  if (!curves.empty()) {
    for (const auto& [name, values] : curves[0].point_data) csv += "," + name;
    for (const auto& [name, values] : curves[0].vector_data) csv += fmt::format(",{0}_x,{0}_y,{0}_z", name);
  }
  csv += ",t\n";
  const std::string time = fmt::format(",{:.17g}\n", t);
  auto out = std::back_inserter(csv);
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const CurveGeometry& g = curves[c];
    for (Eigen::Index j = 0; j < g.points.cols(); ++j) {
      fmt::format_to(out, "{},{:.17g},{:.17g},{:.17g}", c, g.points(0, j), g.points(1, j), g.points(2, j));
      for (const auto& [name, values] : g.point_data) fmt::format_to(out, ",{:.17g}", values[j]);
      for (const auto& [name, v] : g.vector_data)
        fmt::format_to(out, ",{:.17g},{:.17g},{:.17g}", v(0, j), v(1, j), v(2, j));
      csv += time;
    }
  }
  return csv;
}

}  // namespace

void validate_snapshot(const std::vector<CurveGeometry>& curves) {
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const CurveGeometry& g = curves[c];
    for (unsigned char ch : g.name)
      if (ch < ' ' || ch == 127)
        throw std::logic_error(fmt::format("snapshot curve {}: its name has a control character", c));
    if (g.name.empty()) throw std::logic_error(fmt::format("snapshot curve {} has an empty name", c));
    const Eigen::Index n = g.points.cols();
    if (n == 0) throw std::logic_error(fmt::format("snapshot curve {} (\"{}\") has no points", c, g.name));
    if (c > 0) {
      check_same_names(c, g, curves[0], g.point_data, curves[0].point_data, "point data");
      check_same_names(c, g, curves[0], g.vector_data, curves[0].vector_data, "vector data");
    }
    for (const auto& [name, values] : g.point_data)
      if (values.size() != n)
        throw std::logic_error(
            fmt::format("snapshot curve {} (\"{}\"): point data \"{}\" has {} values, the curve "
                        "has {} points",
                        c, g.name, name, values.size(), n));
    for (const auto& [name, v] : g.vector_data)
      if (v.cols() != n)
        throw std::logic_error(
            fmt::format("snapshot curve {} (\"{}\"): vector data \"{}\" has {} columns, the curve "
                        "has {} points",
                        c, g.name, name, v.cols(), n));
  }
  if (curves.empty()) return;
  // Names: the first curve's stand for all (they are checked equal above).
  const CurveGeometry& g = curves[0];
  std::set<std::string> columns{"curve", "x", "y", "z", "t"}, arrays{"curve"};
  auto add = [&](std::set<std::string>& set, const std::string& name, const char* kind, const std::string& array) {
    if (!set.insert(name).second)
      throw std::logic_error(
          fmt::format("snapshot curve 0 (\"{}\"): {} \"{}\" gives a second array or column "
                      "named \"{}\"",
                      g.name, kind, array, name));
  };
  for (const auto& [name, values] : g.point_data) {
    check_array_name(0, g, "point data", name);
    add(columns, name, "point data", name);
    add(arrays, name, "point data", name);
  }
  for (const auto& [name, v] : g.vector_data) {
    check_array_name(0, g, "vector data", name);
    for (const char* axis : {"_x", "_y", "_z"}) add(columns, name + axis, "vector data", name);
    add(arrays, name, "vector data", name);
  }
}

namespace {
// The checkpoint first: a folder cleared only in part (a kill) is then never taken for a
// restartable run.
constexpr const char* run_files[] = {"checkpoint.bin",  "config.toml",   "run.json",
                                     "diagnostics.csv", "snapshots.pvd", "run.h5"};

void require_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(dir, ec)) && !fs::exists(dir, ec))
    throw InputError(fmt::format("output folder {}: is a symbolic link to nothing ({})", dir.string(),
                                 fs::read_symlink(dir, ec).string()));
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(fmt::format("output folder {}: exists and is not a folder", dir.string()));
}

// The entries of dir that a run (or a plot script, figures/) wrote.
std::vector<fs::path> run_entries(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const char* f : run_files)
    if (fs::exists(dir / f, ec)) out.push_back(dir / f);
  if (fs::exists(dir / "figures", ec)) out.push_back(dir / "figures");
  for (const auto& e : fs::directory_iterator(dir / "snapshots", ec))
    if (is_snapshot_name(e.path().filename().string())) out.push_back(e.path());
  return out;
}

constexpr const char* previous_folder = ".strand-previous";

// Moves the entries (paths under from) to the same relative paths under to; a failure moves back
// the ones moved, so nothing is left half-moved, and throws.
void move_entries(const fs::path& from, const fs::path& to, const std::vector<fs::path>& entries) {
  std::vector<std::pair<fs::path, fs::path>> moved;
  for (const auto& e : entries) {
    const fs::path target = to / e.lexically_relative(from);
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (!ec) fs::rename(e, target, ec);
    if (ec) {
      const std::string why = fmt::format("cannot move {} to {}: {}", e.string(), target.string(), ec.message());
      for (auto it = moved.rbegin(); it != moved.rend(); ++it) fs::rename(it->second, it->first, ec);
      throw std::runtime_error(why);
    }
    moved.emplace_back(e, target);
  }
}

// Puts back the run set aside in dir/.strand-previous: the files a failed new run wrote go.
void restore_previous(const fs::path& dir) {
  const fs::path aside = dir / previous_folder;
  std::error_code ec;
  if (!fs::exists(aside, ec)) return;
  for (const auto& e : run_entries(dir)) fs::remove_all(e, ec);
  move_entries(aside, dir, run_entries(aside));
  fs::remove_all(aside, ec);
}
}  // namespace

FolderLock::FolderLock(const fs::path& dir) {
  require_folder(dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(fmt::format("cannot create output folder {}: {}", dir.string(), ec.message()));
  const fs::path file = dir / ".strand.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(fmt::format("cannot open {}: {}", file.string(), std::strerror(errno)));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char pid[32] = {};
    const ssize_t n = ::pread(fd_, pid, sizeof pid - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) throw InputError(fmt::format("cannot lock {}: {}", file.string(), std::strerror(error)));
    throw InputError(
        fmt::format("output folder {} is in use by another run (process {}): wait for it to end, or "
                    "choose another folder",
                    dir.string(), n > 0 ? std::string(pid, static_cast<std::size_t>(n)) : "unknown"));
  }
  const std::string mine = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, mine.data(), mine.size(), 0) != static_cast<ssize_t>(mine.size()))
    throw InputError(fmt::format("cannot write {}: {}", file.string(), std::strerror(errno)));
}

FolderLock::~FolderLock() {
  // The file stays: removing it would let a run that opened it lock a file no one else sees.
  if (fd_ >= 0) ::close(fd_);
}

PreviousRun::~PreviousRun() {
  if (dir_.empty()) return;
  try {
    restore_previous(dir_);
  } catch (const std::exception&) {
    // Left in dir/.strand-previous: the next prepare_run_folder puts it back.
  }
}

void PreviousRun::discard() {
  if (dir_.empty()) return;
  std::error_code ec;
  fs::remove_all(dir_ / previous_folder, ec);
  dir_.clear();
}

PreviousRun prepare_run_folder(const fs::path& dir, const std::string& model, std::uint64_t config_hash,
                               bool overwrite) {
  require_folder(dir);
  restore_previous(dir);
  const std::vector<fs::path> entries = run_entries(dir);
  if (entries.empty()) return {};
  // A folder whose run never wrote a checkpoint (killed or failed in its set-up) holds no run.
  std::error_code ec;
  if (!overwrite && fs::exists(dir / "checkpoint.bin", ec)) {
    std::string other, saved_model;
    try {
      const Checkpoint c = read_checkpoint(dir / "checkpoint.bin", saved_model);
      if (saved_model != model)
        other = fmt::format("a run of model '{}'", saved_model);
      else if (c.config_hash != config_hash)
        other = "a run of another configuration";
    } catch (const InputError&) {
      other = "a run whose checkpoint.bin is unreadable";
    }
    if (!other.empty())
      throw InputError(
          fmt::format("output folder {} holds {}: --overwrite replaces it, --restart {} continues it, or choose "
                      "another folder",
                      dir.string(), other, dir.string()));
  }
  // The same computation again (or --overwrite): the earlier output goes aside, so no snapshot
  // of it is left beside the new ones, and comes back if the new run fails before its first
  // checkpoint.
  move_entries(dir, dir / previous_folder, entries);
  return PreviousRun(dir);
}

// One thread running the folder's file jobs in the order they were handed in. At most `depth`
// wait, so a writer slower than the computation holds it back instead of piling up copies of
// the state. After a job throws, the rest are dropped and its error is kept for the caller.
class OutputFolder::Writer {
 public:
  Writer() : thread_([this] { loop(); }) {}
  ~Writer() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    thread_.join();  // after the jobs still waiting: they are the run's files
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void submit(std::function<void()> job) {
    std::unique_lock lock(mutex_);
    throw_error();
    changed_.wait(lock, [&] { return jobs_.size() < depth || error_; });
    throw_error();
    jobs_.push_back(std::move(job));
    changed_.notify_all();
  }
  void flush() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return (jobs_.empty() && !busy_) || error_; });
    throw_error();
  }

 private:
  static constexpr std::size_t depth = 2;

  void throw_error() const {
    if (error_) std::rethrow_exception(error_);
  }
  void loop() {
    // The run's stop signals go to the thread that steps it, as without a writer.
    sigset_t all;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, nullptr);
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, with nothing left
      std::function<void()> job = std::move(jobs_.front());
      jobs_.pop_front();
      if (error_) continue;  // a write failed: nothing after it is written
      busy_ = true;
      changed_.notify_all();
      lock.unlock();
      std::exception_ptr error;
      try {
        job();
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      busy_ = false;
      error_ = error;
      changed_.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;  // a job handed in or done, the error set, or stopping
  std::deque<std::function<void()>> jobs_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr error_;
  std::thread thread_;  // last: started once the rest is ready
};

OutputFolder::OutputFolder(fs::path dir, OutputFormat format, bool csv)
    : dir_(std::move(dir)), format_(format), csv_(csv) {
  require_folder(dir_);
  std::error_code ec;
  fs::create_directories(writes_vtp() ? dir_ / "snapshots" : dir_, ec);
  if (ec) throw InputError(fmt::format("cannot create output folder {}: {}", dir_.string(), ec.message()));
  remove_temporaries(dir_);
  remove_temporaries(dir_ / "snapshots");
}

OutputFolder::~OutputFolder() {
  writer_.reset();  // its jobs write through pvd_fd_
  close_fd(diag_fd_);
  close_fd(pvd_fd_);
}

void OutputFolder::set_run_info(RunInfo info) {
  info_ = std::move(info);
  info_set_ = true;
}

RunFile& OutputFolder::run_file() {
  if (!h5_) {
    if (!info_set_ || !names_set_)
      throw std::logic_error("OutputFolder: run.h5 needs set_run_info and set_diagnostic_names first");
    std::vector<std::string> columns{"t"};
    columns.insert(columns.end(), names_.begin(), names_.end());
    h5_ = RunFile::create(dir_ / "run.h5", info_, columns, {config_toml_, long_names_, units_});
  }
  return *h5_;
}

void OutputFolder::write_config(const std::string& toml) {
  write_atomically(dir_ / "config.toml", toml);
  config_toml_ = toml;
}

void OutputFolder::write_run_json(const std::string& config_source, const RunResult& result) {
  if (!info_set_) throw std::logic_error("OutputFolder::write_run_json before set_run_info");
  flush();  // run.json describes files that are all there
  nlohmann::ordered_json drift = nlohmann::ordered_json::object();
  for (const auto& [name, value] : result.invariant_drift) drift[name] = value;
  const nlohmann::ordered_json run = {
      {"strand_version", version},
      {"commit", commit()},
      {"model", info_.model},
      {"config", config_source},
      {"status", result.blew_up       ? "blew_up"
                 : result.failed      ? "failed"
                 : result.interrupted ? "interrupted"
                 : result.event       ? "event"
                                      : "completed"},
      {"event", result.event ? nlohmann::ordered_json(result.event->name) : nlohmann::ordered_json(nullptr)},
      {"message", result.message},
      {"t_reached", result.t},
      {"steps", result.steps},
      {"rejected_steps", result.rejected_steps},
      {"rhs_evaluations", result.rhs_evaluations},
      {"N", info_.n},
      {"dt", info_.dt},
      {"adaptive", info_.adaptive},
      {"scheme", info_.scheme},
      {"invariant_drift", drift},
      {"wall_seconds", result.wall_seconds}};
  // A message may quote a config's bytes: invalid UTF-8 is replaced rather than refused.
  write_atomically(dir_ / "run.json", run.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n");
}

void OutputFolder::start_diagnostics(const std::string& content) {
  const fs::path path = dir_ / "diagnostics.csv";
  close_fd(diag_fd_);
  write_atomically(path, content);
  diag_fd_ = open_fd(path, O_APPEND);
  header_pending_ = false;
}

void OutputFolder::start_pvd(const std::string& datasets) {
  const fs::path path = dir_ / "snapshots.pvd";
  close_fd(pvd_fd_);
  const std::string head = pvd_head + datasets;
  write_atomically(path, head + pvd_tail);
  pvd_fd_ = open_fd(path, 0);
  pvd_tail_ = static_cast<std::int64_t>(head.size());
}

void OutputFolder::set_diagnostic_columns(const std::vector<Diagnostic>& columns) {
  std::vector<std::string> names, long_names, units;
  for (const auto& c : columns) names.push_back(c.name), long_names.push_back(c.meaning), units.push_back(c.unit);
  set_diagnostic_names(std::move(names));
  long_names_ = std::move(long_names), units_ = std::move(units);
}

void OutputFolder::set_diagnostic_names(std::vector<std::string> names) {
  names_ = std::move(names);
  names_set_ = true;
  if (resumed_) return;  // resume() kept the old file's header and rows
  if (fs::exists(dir_ / "diagnostics.csv"))
    header_pending_ = true;  // replaced at the first row, unless resume() keeps its rows first
  else
    start_diagnostics(diagnostics_header(names_));
}

void OutputFolder::add_diagnostics(double t, const std::vector<double>& values) {
  if (!names_set_) throw std::logic_error("OutputFolder::add_diagnostics before set_diagnostic_names");
  if (values.size() != names_.size())
    throw std::logic_error(
        fmt::format("diagnostics row at t = {} has {} values for {} names", t, values.size(), names_.size()));
  if (diag_fd_ < 0 || header_pending_) start_diagnostics(diagnostics_header(names_));
  std::string line = fmt::format("{:.17g}", t);
  for (double v : values) fmt::format_to(std::back_inserter(line), ",{:.17g}", v);
  line += '\n';
  write_fd(diag_fd_, line, -1, dir_ / "diagnostics.csv");  // one write of the whole line
  if (writes_hdf5()) run_file().add_diagnostics(t, values);
}

void OutputFolder::write_snapshot(double t, const std::vector<CurveGeometry>& given) {
  validate_snapshot(given);
  if (!info_set_) throw std::logic_error("OutputFolder::write_snapshot before set_run_info");
  // The vectors (frames, velocities: what ParaView's Tube, Ribbon and Glyph draw) at single
  // precision, in every form alike (.vtp Float32; the .csv and run.h5 the same values as
  // doubles), so all sources of a snapshot agree to the bit; points and scalars stay doubles.
  std::vector<CurveGeometry> curves = given;
  for (auto& c : curves)
    for (auto& [name, v] : c.vector_data) v = v.cast<float>().cast<double>();
  if (writes_hdf5()) run_file().add_snapshot(next_snapshot_, t, curves);
  if (!writes_vtp()) {
    ++next_snapshot_;
    return;
  }
  const std::string stem = fmt::format("snap_{:06d}", next_snapshot_);
  submit([this, t, stem, curves = std::move(curves), info = info_] {
    write_atomically(dir_ / "snapshots" / (stem + ".vtp"), snapshot_vtp(t, info, curves));
    if (csv_) write_atomically(dir_ / "snapshots" / (stem + ".csv"), snapshot_csv(t, info, curves));

    const std::string dataset =
        fmt::format("<DataSet timestep=\"{:.17g}\" part=\"0\" file=\"snapshots/{}.vtp\"/>\n", t, stem);
    if (pvd_fd_ < 0) {
      start_pvd(dataset);
    } else {
      // Over the closing tags, which follow again: the file stays a complete document.
      write_fd(pvd_fd_, dataset + pvd_tail, pvd_tail_, dir_ / "snapshots.pvd");
      pvd_tail_ += static_cast<std::int64_t>(dataset.size());
    }
  });
  ++next_snapshot_;
}

void OutputFolder::write_checkpoint(const std::string& model, const Checkpoint& c) {
  submit([this, model, c] { strand::write_checkpoint(dir_ / "checkpoint.bin", model, c); });
}

void OutputFolder::submit(std::function<void()> job) {
  if (!writer_) writer_ = std::make_unique<Writer>();
  writer_->submit(std::move(job));
}

void OutputFolder::flush() {
  if (writer_) writer_->flush();
}

void OutputFolder::resume(double t) {
  flush();
  const fs::path csv = dir_ / "diagnostics.csv";
  if (!fs::exists(csv)) throw std::runtime_error(fmt::format("{}: no diagnostics.csv", dir_.string()));
  const auto rows = complete_lines(read_file(csv));
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: no diagnostics.csv header", dir_.string()));
  if (names_set_ && rows[0] + '\n' != diagnostics_header(names_))
    throw std::runtime_error(fmt::format("{}: diagnostics.csv has the columns {}, the run writes {}", dir_.string(),
                                         rows[0],
                                         diagnostics_header(names_).substr(0, diagnostics_header(names_).size() - 1)));
  std::string kept = rows[0] + '\n';
  for (std::size_t i = 1; i < rows.size(); ++i)
    if (!rows[i].empty() && keep_time(std::stod(rows[i]), t)) kept += rows[i] + '\n';
  start_diagnostics(kept);

  next_snapshot_ = 0;
  if (writes_vtp()) resume_snapshots(t);
  if (writes_hdf5()) {
    h5_ = RunFile::open(dir_ / "run.h5");
    if (names_set_ && h5_->diagnostic_names() != names_)
      throw std::runtime_error(fmt::format("{}: run.h5 has the diagnostics {}, the run writes {}", dir_.string(),
                                           fmt::join(h5_->diagnostic_names(), ","), fmt::join(names_, ",")));
    const std::size_t next = h5_->cut(t);
    if (writes_vtp() && next != next_snapshot_)
      throw std::runtime_error(fmt::format("{}: run.h5 holds snapshots up to number {}, snapshots.pvd up to {}",
                                           dir_.string(), static_cast<long long>(next) - 1,
                                           static_cast<long long>(next_snapshot_) - 1));
    next_snapshot_ = next;
  }
  resumed_ = true;
}

void OutputFolder::resume_snapshots(double t) {
  std::string datasets;
  const fs::path pvd = dir_ / "snapshots.pvd";
  if (fs::exists(pvd)) {
    const std::string ts = "timestep=\"", file = "file=\"snapshots/snap_";
    for (const auto& line : complete_lines(read_file(pvd))) {
      const auto a = line.find(ts), b = line.find(file);
      if (a == std::string::npos || b == std::string::npos) continue;
      if (!keep_time(std::stod(line.substr(a + ts.size())), t)) continue;
      datasets += line + '\n';
      next_snapshot_ = std::max(next_snapshot_, static_cast<std::size_t>(std::stoul(line.substr(b + file.size()))) + 1);
    }
  }
  start_pvd(datasets);
  // Snapshots after t belong to the part of the run that is redone (written before a kill or
  // by a longer run): none may stay beside the new ones.
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_ / "snapshots", ec)) {
    const std::string name = e.path().filename().string();
    if (is_snapshot_name(name) && std::stoul(name.substr(5)) >= next_snapshot_) fs::remove(e.path(), ec);
  }
}

}  // namespace strand
