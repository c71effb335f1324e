#include "strand/output.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace strand {

namespace fs = std::filesystem;

void write_atomically(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + fmt::format(".tmp{}", ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(fmt::format("cannot write {}", tmp.string()));
    out << content;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("write to {} failed", tmp.string()));
  }
  fs::rename(tmp, path);
}

OutputFolder::OutputFolder(fs::path dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_ / "snapshots", ec);
  if (ec) throw std::runtime_error(fmt::format("cannot create output folder {}: {}", dir_.string(), ec.message()));
}

void OutputFolder::write_config(const std::string& toml) { write_atomically(dir_ / "config.toml", toml); }
void OutputFolder::write_run_json(const std::string& json) { write_atomically(dir_ / "run.json", json); }

void OutputFolder::set_diagnostic_names(std::vector<std::string> names) {
  names_ = std::move(names);
  csv_ = fmt::format("t,{}\n", fmt::join(names_, ","));
}

void OutputFolder::add_diagnostics(double t, const std::vector<double>& values) {
  csv_ += fmt::format("{:.17g}", t);
  for (double v : values) csv_ += fmt::format(",{:.17g}", v);
  csv_ += '\n';
  write_atomically(dir_ / "diagnostics.csv", csv_);
}

namespace {
template <class Range>
void append_values(std::string& out, const Range& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) out += fmt::format("{:.17g} ", values[i]);
}
}  // namespace

void OutputFolder::write_snapshot(double t, const std::vector<CurveGeometry>& curves) {
  const std::string stem = fmt::format("snap_{:06d}", snapshots_.size());
  Eigen::Index points = 0;
  for (const auto& c : curves) points += c.points.cols();

  // VTK PolyData: one polyline per curve (closed curves repeat their first point).
  std::string vtp =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  vtp += fmt::format(
      "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" "
      "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<PointData>\n",
      points, curves.size());
  vtp += "<DataArray type=\"Int32\" Name=\"curve\" format=\"ascii\">";
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (Eigen::Index j = 0; j < curves[c].points.cols(); ++j) vtp += fmt::format("{} ", c);
  vtp += "</DataArray>\n";
  if (!curves.empty())
    for (std::size_t f = 0; f < curves[0].point_data.size(); ++f) {
      vtp += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">", curves[0].point_data[f].first);
      for (const auto& c : curves) append_values(vtp, c.point_data[f].second);
      vtp += "</DataArray>\n";
    }
  vtp += "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">";
  for (const auto& c : curves)
    for (Eigen::Index j = 0; j < c.points.cols(); ++j)
      vtp += fmt::format("{:.17g} {:.17g} {:.17g} ", c.points(0, j), c.points(1, j), c.points(2, j));
  vtp += "</DataArray>\n</Points>\n<Lines>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">";
  std::string offsets;
  Eigen::Index base = 0, offset = 0;
  for (const auto& c : curves) {
    for (Eigen::Index j = 0; j < c.points.cols(); ++j) vtp += fmt::format("{} ", base + j);
    offset += c.points.cols();
    if (c.closed) vtp += fmt::format("{} ", base), ++offset;
    offsets += fmt::format("{} ", offset);
    base += c.points.cols();
  }
  vtp += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" + offsets +
         "</DataArray>\n</Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_atomically(dir_ / "snapshots" / (stem + ".vtp"), vtp);

  std::string csv = "curve,x,y,z";
  if (!curves.empty())
    for (const auto& [name, values] : curves[0].point_data) csv += "," + name;
  csv += '\n';
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (Eigen::Index j = 0; j < curves[c].points.cols(); ++j) {
      csv += fmt::format("{},{:.17g},{:.17g},{:.17g}", c, curves[c].points(0, j), curves[c].points(1, j),
                         curves[c].points(2, j));
      for (const auto& [name, values] : curves[c].point_data) csv += fmt::format(",{:.17g}", values[j]);
      csv += '\n';
    }
  write_atomically(dir_ / "snapshots" / (stem + ".csv"), csv);

  snapshots_.emplace_back(t, stem);
  std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [time, name] : snapshots_)
    pvd += fmt::format("<DataSet timestep=\"{:.17g}\" part=\"0\" file=\"snapshots/{}.vtp\"/>\n", time, name);
  pvd += "</Collection>\n</VTKFile>\n";
  write_atomically(dir_ / "snapshots.pvd", pvd);
}

void OutputFolder::resume(double t) {
  auto keep = [&](double time) { return time <= t * (1 + 1e-12) + 1e-300; };
  std::ifstream csv(dir_ / "diagnostics.csv");
  std::string line;
  if (!std::getline(csv, line)) throw std::runtime_error(fmt::format("{}: no diagnostics.csv", dir_.string()));
  csv_ = line + '\n';
  while (std::getline(csv, line))
    if (!line.empty() && keep(std::stod(line))) csv_ += line + '\n';
  write_atomically(dir_ / "diagnostics.csv", csv_);
  std::ifstream pvd(dir_ / "snapshots.pvd");
  snapshots_.clear();
  const std::string ts = "timestep=\"", file = "file=\"snapshots/";
  while (std::getline(pvd, line)) {
    const auto a = line.find(ts), b = line.find(file);
    if (a == std::string::npos || b == std::string::npos) continue;
    const double time = std::stod(line.substr(a + ts.size()));
    const std::string name = line.substr(b + file.size(), line.find(".vtp", b) - b - file.size());
    if (keep(time)) snapshots_.emplace_back(time, name);
  }
}

}  // namespace strand
