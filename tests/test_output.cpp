// The output folder: several named curves per snapshot (.vtp and .csv), appended
// diagnostics.csv and snapshots.pvd, resume() after a restart, and the snapshot checks.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "strand/run/checkpoint.hpp"
#include "strand/run/output.hpp"
#include "strand/run/simulation.hpp"

using namespace strand;
namespace fs = std::filesystem;

namespace {

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

std::vector<std::string> split(const std::string& s, char sep = ' ') {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; std::getline(in, w, sep);)
    if (!w.empty()) out.push_back(w);
  return out;
}

// The values of an appended, zlib-compressed array (VTK's layout, UInt64 headers: block count,
// block size, last block size, compressed sizes, then the blocks) at offset in the data after
// "<AppendedData encoding="raw">\n_".
std::string inflate_array(const std::string& vtp, std::size_t offset) {
  const std::string mark = "<AppendedData encoding=\"raw\">\n_";
  const auto base = vtp.find(mark);
  REQUIRE(base != std::string::npos);
  const char* p = vtp.data() + base + mark.size() + offset;
  auto word = [&](std::size_t i) {
    std::uint64_t w;
    std::memcpy(&w, p + 8 * i, 8);
    return w;
  };
  const std::uint64_t blocks = word(0), block = word(1), last = word(2);
  std::string raw;
  const char* z = p + 8 * (3 + blocks);
  for (std::uint64_t b = 0; b < blocks; ++b) {
    uLongf size = static_cast<uLongf>(b + 1 == blocks ? last : block);
    const std::size_t at = raw.size();
    raw.resize(at + size);
    REQUIRE(uncompress(reinterpret_cast<Bytef*>(raw.data() + at), &size, reinterpret_cast<const Bytef*>(z),
                       static_cast<uLong>(word(3 + b))) == Z_OK);
    z += word(3 + b);
  }
  return raw;
}

template <class T>
std::string as_text(const std::string& raw, const char* form) {
  std::string out;
  for (std::size_t i = 0; i + sizeof(T) <= raw.size(); i += sizeof(T)) {
    T v;
    std::memcpy(&v, raw.data() + i, sizeof(T));
    out += fmt::format(fmt::runtime(form), v);
  }
  return out;
}

// The values of <DataArray ... Name="name" ...> after the first occurrence of after (e.g.
// "<CellData>") as ASCII VTK would write them: the text between the tags of an ASCII array, the
// decoded values of an appended one ("{:.17g} " or "{} " each).
std::string array_text(const std::string& vtp, const std::string& name, const std::string& after = "") {
  const auto from = after.empty() ? 0 : vtp.find(after);
  REQUIRE(from != std::string::npos);
  const auto a = vtp.find("Name=\"" + name + "\"", from);
  REQUIRE(a != std::string::npos);
  const auto open = vtp.find('>', a) + 1;
  const std::string tag = vtp.substr(vtp.rfind('<', a), open - vtp.rfind('<', a));
  if (tag.find("format=\"appended\"") == std::string::npos)
    return vtp.substr(open, vtp.find("</DataArray>", open) - open);
  const auto o = tag.find("offset=\"");
  REQUIRE(o != std::string::npos);
  const std::string raw = inflate_array(vtp, std::stoul(tag.substr(o + 8)));
  if (tag.find("type=\"Float64\"") != std::string::npos) return as_text<double>(raw, "{:.17g} ");
  if (tag.find("type=\"Float32\"") != std::string::npos) return as_text<float>(raw, "{:.9g} ");
  if (tag.find("type=\"Int64\"") != std::string::npos) return as_text<std::int64_t>(raw, "{} ");
  if (tag.find("type=\"Int32\"") != std::string::npos) return as_text<std::int32_t>(raw, "{} ");
  REQUIRE(tag.find("type=\"UInt8\"") != std::string::npos);
  return as_text<std::uint8_t>(raw, "{} ");
}

std::string array_tag(const std::string& vtp, const std::string& name) {
  const auto a = vtp.find("Name=\"" + name + "\"");
  REQUIRE(a != std::string::npos);
  const auto open = vtp.rfind('<', a);
  return vtp.substr(open, vtp.find('>', a) - open + 1);
}

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("strand-output-" + name);
  fs::remove_all(dir);
  return dir;
}

CurveGeometry curve(std::string name, int n, bool closed) {
  CurveGeometry g;
  g.name = std::move(name);
  g.closed = closed;
  g.points = Eigen::Matrix3Xd::Zero(3, n);
  for (int j = 0; j < n; ++j) g.points.col(j) << j, 2.0 * j, closed ? 1.0 : -1.0;
  g.point_data = {{"alpha", Eigen::ArrayXd::LinSpaced(n, 0.0, 1.0)}, {"kappa", Eigen::ArrayXd::Constant(n, 2.5)}};
  Eigen::Matrix3Xd n1 = Eigen::Matrix3Xd::Zero(3, n), n2 = Eigen::Matrix3Xd::Zero(3, n);
  n1.row(0).setOnes();
  n2.row(2).setConstant(-1.0);
  g.vector_data = {{"N1", n1}, {"N2", n2}};
  return g;
}

// The DataSet entries of a .pvd that must be a complete document.
std::vector<std::string> pvd_entries(const std::string& pvd) {
  CHECK(pvd.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\"", 0) == 0);
  const std::string tail = "</Collection>\n</VTKFile>\n";
  REQUIRE(pvd.size() >= tail.size());
  CHECK(pvd.compare(pvd.size() - tail.size(), tail.size(), tail) == 0);
  CHECK(count(pvd, "<Collection>") == 1);
  CHECK(count(pvd, "</Collection>") == 1);
  CHECK(count(pvd, "</VTKFile>") == 1);
  std::vector<std::string> out;
  for (const auto& l : lines(pvd))
    if (l.rfind("<DataSet ", 0) == 0) {
      CHECK(l.size() > 2);
      CHECK(l.compare(l.size() - 2, 2, "/>") == 0);
      out.push_back(l);
    }
  CHECK(count(pvd, "<DataSet") == out.size());
  return out;
}

}  // namespace

// The metadata every snapshot carries.
const RunInfo test_run{"test_model", 64, "sbdf2", 0.001, false};

TEST_SUITE("output_folder") {
  TEST_CASE("a two-curve snapshot: two polylines with their own point counts, names, 3-component vectors") {
    const fs::path dir = fresh("two-curves");
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    folder.write_snapshot(0.25, {curve("filament_1", 5, true), curve("filament_2", 3, false)});
    folder.flush();
    const std::string vtp = read(dir / "snapshots" / "snap_000000.vtp");
    CHECK(vtp.find("NumberOfPoints=\"8\"") != std::string::npos);
    CHECK(vtp.find("NumberOfLines=\"2\"") != std::string::npos);
    // The closed curve repeats its first point; the open one does not.
    CHECK(split(array_text(vtp, "connectivity")) ==
          std::vector<std::string>{"0", "1", "2", "3", "4", "0", "5", "6", "7"});
    CHECK(split(array_text(vtp, "offsets")) == std::vector<std::string>{"6", "9"});
    CHECK(split(array_text(vtp, "curve", "<PointData>")) ==
          std::vector<std::string>{"0", "0", "0", "0", "0", "1", "1", "1"});
    CHECK(split(array_text(vtp, "curve", "<CellData>")) == std::vector<std::string>{"0", "1"});
    CHECK(split(array_text(vtp, "closed", "<CellData>")) == std::vector<std::string>{"1", "0"});
    // Names: a VTK ASCII string array (character codes, each name ended by 0) and a comment.
    std::string codes;
    for (const char* name : {"filament_1", "filament_2"}) {
      for (const char* c = name; *c; ++c) codes += fmt::format("{} ", static_cast<int>(*c));
      codes += "0 ";
    }
    CHECK(array_text(vtp, "curve_name") == codes);
    CHECK(array_tag(vtp, "curve_name").find("type=\"String\"") != std::string::npos);
    CHECK(array_tag(vtp, "curve_name").find("NumberOfTuples=\"2\"") != std::string::npos);
    CHECK(vtp.find("curve 0 filament_1: 5 points, closed") != std::string::npos);
    CHECK(vtp.find("curve 1 filament_2: 3 points, open") != std::string::npos);
    CHECK(split(array_text(vtp, "TimeValue")) == std::vector<std::string>{"0.25"});
    // The run's metadata in FieldData, strings as character codes.
    auto codes_of = [](const std::string& text) {
      std::string out;
      for (unsigned char c : text) out += fmt::format("{} ", static_cast<int>(c));
      return out + "0 ";
    };
    CHECK(array_text(vtp, "model") == codes_of("test_model"));
    CHECK(array_text(vtp, "scheme") == codes_of("sbdf2"));
    CHECK(array_text(vtp, "strand_version") == codes_of(version));
    CHECK(array_text(vtp, "commit") == codes_of(commit()));
    CHECK(split(array_text(vtp, "N")) == std::vector<std::string>{"64"});
    CHECK(split(array_text(vtp, "dt")) == std::vector<std::string>{"0.001"});
    CHECK(vtp.find("Name=\"dt\"") < vtp.find("</FieldData>"));
    CHECK(vtp.find("<FieldData>") < vtp.find("<Piece"));
    // Vector point data: 3 components, one triple per point, single precision.
    for (const char* v : {"N1", "N2"}) {
      CHECK(array_tag(vtp, v).find("NumberOfComponents=\"3\"") != std::string::npos);
      CHECK(array_tag(vtp, v).find("type=\"Float32\"") != std::string::npos);
      CHECK(split(array_text(vtp, v)).size() == 3 * 8);
    }
    CHECK(split(array_text(vtp, "N2")).at(2) == "-1");
    CHECK(split(array_text(vtp, "kappa")).size() == 8);
    // Balanced, complete document.
    CHECK(count(vtp, "<DataArray") == count(vtp, "</DataArray>") + count(vtp, "format=\"appended\""));
    CHECK(count(vtp, "format=\"appended\"") == 10);  // curve, alpha, kappa, N1, N2, cells' 2, points, lines' 2
    CHECK(vtp.find("header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
    CHECK(!fs::exists(dir / "snapshots" / "snap_000000.csv"));  // the CSV twin only with [output] csv
    CHECK(vtp.substr(vtp.size() - 11) == "</VTKFile>\n");
  }

  TEST_CASE("the snapshot csv: curve id, x, y, z, scalars, vector components, t") {
    const fs::path dir = fresh("csv");
    OutputFolder folder(dir, OutputFormat::vtp, true);
    folder.set_run_info(test_run);
    folder.write_snapshot(0.5, {curve("a", 4, true), curve("b", 2, false)});
    folder.flush();
    auto csv = lines(read(dir / "snapshots" / "snap_000000.csv"));
    REQUIRE(csv.size() == 3 + 1 + 4 + 2);  // a closed curve's first point is not repeated here
    // '#' lines first: the run's metadata with the time, then one line per curve.
    CHECK(csv[0] ==
          fmt::format("# strand {} commit {} model=test_model N=64 scheme=sbdf2 dt=0.001 adaptive=false t=0.5", version,
                      commit()));
    CHECK(csv[1] == "# curve 0 closed name=a");
    CHECK(csv[2] == "# curve 1 open name=b");
    csv.erase(csv.begin(), csv.begin() + 3);
    CHECK(csv[0] == "curve,x,y,z,alpha,kappa,N1_x,N1_y,N1_z,N2_x,N2_y,N2_z,t");
    CHECK(csv[1] == "0,0,0,1,0,2.5,1,0,0,0,0,-1,0.5");
    CHECK(csv[4] == "0,3,6,1,1,2.5,1,0,0,0,0,-1,0.5");
    CHECK(csv[5] == "1,0,0,-1,0,2.5,1,0,0,0,0,-1,0.5");
    CHECK(csv[6] == "1,1,2,-1,1,2.5,1,0,0,0,0,-1,0.5");
    for (const auto& l : csv) CHECK(split(l, ',').size() == 13);
  }

  TEST_CASE("1000 diagnostics rows are appended, each written once: linear size, exact content") {
    const fs::path dir = fresh("diagnostics");
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    folder.set_diagnostic_names({"L", "kappa_max"});
    const fs::path csv = dir / "diagnostics.csv";
    std::string expected = "t,L,kappa_max\n";
    CHECK(read(csv) == expected);  // the header is written at once
    for (int i = 0; i < 1000; ++i) {
      const double t = 0.001 * i;
      folder.add_diagnostics(t, {1.0 + i, -0.5});
      expected += fmt::format("{:.17g},{:.17g},{:.17g}\n", t, 1.0 + i, -0.5);
      // The file is exactly what was written so far: it grows by one row per call.
      REQUIRE(fs::file_size(csv) == expected.size());
    }
    CHECK(read(csv) == expected);
    CHECK(lines(expected).size() == 1001);
    CHECK_THROWS_AS(folder.add_diagnostics(1.0, {1.0}), std::logic_error);  // 1 value for 2 names
  }

  TEST_CASE("snapshots.pvd is a complete document after every append; numbering counts up") {
    const fs::path dir = fresh("pvd");
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    std::uintmax_t size = 0;
    for (int i = 0; i < 50; ++i) {
      folder.write_snapshot(0.1 * i, {curve("curve", 3, true)});
      folder.flush();
      const std::string pvd = read(dir / "snapshots.pvd");
      const auto entries = pvd_entries(pvd);
      REQUIRE(entries.size() == static_cast<std::size_t>(i + 1));
      CHECK(entries.back() ==
            fmt::format("<DataSet timestep=\"{:.17g}\" part=\"0\" file=\"snapshots/snap_{:06d}.vtp\"/>", 0.1 * i, i));
      CHECK(fs::exists(dir / "snapshots" / fmt::format("snap_{:06d}.vtp", i)));
      if (i > 0) CHECK(fs::file_size(dir / "snapshots.pvd") == size + entries.back().size() + 1);
      size = fs::file_size(dir / "snapshots.pvd");
    }
    for (const auto& e : fs::recursive_directory_iterator(dir))
      CHECK(e.path().string().find(".tmp") == std::string::npos);
  }

  TEST_CASE("resume(t) truncates diagnostics.csv and snapshots.pvd to t and continues both") {
    const fs::path dir = fresh("resume");
    {
      OutputFolder folder(dir);
      folder.set_run_info(test_run);
      folder.set_diagnostic_names({"L"});
      for (int i = 0; i <= 10; ++i) {
        folder.add_diagnostics(0.1 * i, {1.0 * i});
        if (i % 2 == 0) folder.write_snapshot(0.1 * i, {curve("c", 3, false)});  // snap 0..5 at t = 0, 0.2, ... 1
      }
    }
    // The runner's order on a restart: the names first, then resume.
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    folder.set_diagnostic_names({"L"});
    CHECK(lines(read(dir / "diagnostics.csv")).size() == 12);  // kept until resume() or the first row
    folder.resume(0.4);
    auto diag = lines(read(dir / "diagnostics.csv"));
    REQUIRE(diag.size() == 1 + 5);  // header and t = 0, 0.1, 0.2, 0.3, 0.4
    CHECK(diag[0] == "t,L");
    CHECK(std::stod(diag.back()) == doctest::Approx(0.4));
    auto entries = pvd_entries(read(dir / "snapshots.pvd"));
    REQUIRE(entries.size() == 3);  // t = 0, 0.2, 0.4
    CHECK(entries.back().find("snap_000002.vtp") != std::string::npos);

    folder.add_diagnostics(0.5, {5.0});
    folder.write_snapshot(0.6, {curve("c", 3, false)});
    folder.flush();
    diag = lines(read(dir / "diagnostics.csv"));
    REQUIRE(diag.size() == 7);
    CHECK(diag.back() == "0.5,5");
    entries = pvd_entries(read(dir / "snapshots.pvd"));
    REQUIRE(entries.size() == 4);
    CHECK(entries.back().find("timestep=\"0.59999999999999998\"") != std::string::npos);
    CHECK(entries.back().find("snap_000003.vtp") != std::string::npos);  // numbering continues

    // A folder without diagnostics.csv cannot be resumed.
    OutputFolder empty(fresh("resume-empty"));
    CHECK_THROWS_AS(empty.resume(0.0), std::runtime_error);
  }

  TEST_CASE("a fresh run into an old folder replaces its diagnostics at the first row") {
    const fs::path dir = fresh("reuse");
    {
      OutputFolder folder(dir);
      folder.set_run_info(test_run);
      folder.set_diagnostic_names({"a", "b"});
      folder.add_diagnostics(0.0, {1.0, 2.0});
      folder.add_diagnostics(1.0, {1.0, 2.0});
      folder.write_snapshot(0.0, {curve("c", 3, true)});
      folder.write_snapshot(1.0, {curve("c", 3, true)});
    }
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    folder.set_diagnostic_names({"L"});
    folder.add_diagnostics(0.0, {3.0});
    CHECK(read(dir / "diagnostics.csv") == "t,L\n0,3\n");
    folder.write_snapshot(0.0, {curve("c", 3, true)});
    folder.flush();
    CHECK(pvd_entries(read(dir / "snapshots.pvd")).size() == 1);
  }

  TEST_CASE("vectors are single precision, the same value in the .vtp and the .csv; points and scalars doubles") {
    const fs::path dir = fresh("single");
    OutputFolder folder(dir, OutputFormat::vtp, true);
    folder.set_run_info(test_run);
    CurveGeometry g = curve("c", 2, false);
    g.vector_data[0].second(0, 0) = 0.1;  // N1_x of the first point: not a float
    g.points(0, 0) = 0.1;
    folder.write_snapshot(0.0, {g});
    folder.flush();
    const std::string vtp = read(dir / "snapshots" / "snap_000000.vtp");
    CHECK(split(array_text(vtp, "N1")).at(0) == fmt::format("{:.9g}", 0.1f));
    const auto csv = lines(read(dir / "snapshots" / "snap_000000.csv"));
    REQUIRE(csv.size() == 2 + 1 + 2);
    CHECK(csv[2] == "curve,x,y,z,alpha,kappa,N1_x,N1_y,N1_z,N2_x,N2_y,N2_z,t");
    CHECK(split(csv[3], ',').at(1) == "0.10000000000000001");                              // x, a double
    CHECK(split(csv[3], ',').at(6) == fmt::format("{:.17g}", static_cast<double>(0.1f)));  // N1_x, the float
  }

  TEST_CASE("the writer thread: files in the order asked; a failed write is thrown and nothing after it is written") {
    const fs::path dir = fresh("writer");
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    Checkpoint c;
    c.t = 0.1;
    for (int i = 0; i < 20; ++i) folder.write_snapshot(0.1 * i, {curve("c", 3, true)});
    folder.write_checkpoint("test_model", c);
    folder.flush();
    // Every snapshot, in order, and the checkpoint after them (each file complete: no temporaries).
    const auto entries = pvd_entries(read(dir / "snapshots.pvd"));
    REQUIRE(entries.size() == 20);
    for (int i = 0; i < 20; ++i) CHECK(entries[i].find(fmt::format("snap_{:06d}.vtp", i)) != std::string::npos);
    std::string model;
    CHECK(read_checkpoint(dir / "checkpoint.bin", model).t == 0.1);
    fs::remove(dir / "checkpoint.bin");

    // A folder where snap_000020.vtp cannot be renamed into place (a folder holds its name).
    fs::create_directories(dir / "snapshots" / "snap_000020.vtp");
    folder.write_snapshot(2.0, {curve("c", 3, true)});
    try {
      folder.write_snapshot(2.1, {curve("c", 3, true)});
      folder.write_checkpoint("test_model", c);
    } catch (const std::exception&) {
      // the writer may have failed already: then these are refused at once
    }
    CHECK_THROWS_WITH_AS(folder.flush(), doctest::Contains("snap_000020.vtp"), std::exception);
    CHECK_THROWS_AS(folder.write_snapshot(2.2, {curve("c", 3, true)}), std::exception);  // the folder stays failed
    CHECK(pvd_entries(read(dir / "snapshots.pvd")).size() == 20);
    CHECK_FALSE(fs::exists(dir / "snapshots" / "snap_000021.vtp"));
    CHECK_FALSE(fs::exists(dir / "checkpoint.bin"));
  }

  TEST_CASE("run.json is a JSON object of the run's metadata, counts and end, and keeps any message") {
    const fs::path dir = fresh("run_json");
    OutputFolder folder(dir);
    RunResult result;
    CHECK_THROWS_AS(folder.write_run_json("(default)", result), std::logic_error);  // before set_run_info
    folder.set_run_info(test_run);
    result.blew_up = true;
    result.message = "curve \"a\\b\"\tat\nline 2\x01, byte \xff";
    result.t = 0.125;
    result.steps = 125;
    result.rhs_evaluations = 500;
    result.invariant_drift = {{"area", 2.5e-9}, {"length", 0.0}};
    folder.write_run_json("share/configs/fig06.toml", result);
    const std::string text = read(dir / "run.json");
    CHECK(text.ends_with("}\n"));
    const auto run = nlohmann::ordered_json::parse(text);
    std::vector<std::string> keys;
    for (const auto& [k, v] : run.items()) keys.push_back(k);
    CHECK(keys == std::vector<std::string>{"strand_version", "commit", "model", "config", "status", "event", "message",
                                           "t_reached", "steps", "rejected_steps", "rhs_evaluations", "N", "dt",
                                           "adaptive", "scheme", "invariant_drift", "wall_seconds"});
    CHECK(run["model"] == test_run.model);
    CHECK(run["N"] == test_run.n);
    CHECK(run["dt"] == test_run.dt);
    CHECK(run["scheme"] == test_run.scheme);
    CHECK(run["adaptive"] == test_run.adaptive);
    CHECK(run["config"] == "share/configs/fig06.toml");
    CHECK(run["status"] == "blew_up");
    CHECK(run["event"].is_null());  // only a model's stop event names one
    // Every character but the byte that is not UTF-8, which becomes U+FFFD.
    CHECK(run["message"] == "curve \"a\\b\"\tat\nline 2\x01, byte \xef\xbf\xbd");
    CHECK(run["t_reached"] == result.t);
    CHECK(run["steps"] == result.steps);
    CHECK(run["rhs_evaluations"] == result.rhs_evaluations);
    CHECK(run["invariant_drift"]["area"] == 2.5e-9);
    CHECK(run["invariant_drift"]["length"] == 0.0);
    for (const auto& [flag, status] :
         {std::pair{&RunResult::failed, "failed"}, {&RunResult::interrupted, "interrupted"}}) {
      RunResult r;
      r.*flag = true;
      folder.write_run_json("(default)", r);
      CHECK(nlohmann::json::parse(read(dir / "run.json"))["status"] == status);
    }
    folder.write_run_json("(default)", RunResult{});
    CHECK(nlohmann::json::parse(read(dir / "run.json"))["status"] == "completed");
  }

  TEST_CASE("mismatched point data throws std::logic_error naming the curve and the array") {
    const fs::path dir = fresh("mismatch");
    OutputFolder folder(dir);
    folder.set_run_info(test_run);
    auto message = [&](const std::vector<CurveGeometry>& curves) {
      try {
        folder.write_snapshot(0.0, curves);
      } catch (const std::logic_error& e) {
        return std::string(e.what());
      }
      return std::string("no exception");
    };
    auto b = curve("filament_2", 4, true);
    b.point_data[1].second = Eigen::ArrayXd::Zero(3);  // 3 values for 4 points
    std::string m = message({curve("filament_1", 4, true), b});
    CHECK(m.find("filament_2") != std::string::npos);
    CHECK(m.find("\"kappa\" has 3 values") != std::string::npos);

    b = curve("filament_2", 4, true);
    b.point_data[1].first = "tau";  // another name
    m = message({curve("filament_1", 4, true), b});
    CHECK(m.find("filament_2") != std::string::npos);
    CHECK(m.find("\"tau\"") != std::string::npos);
    CHECK(m.find("\"kappa\"") != std::string::npos);

    b = curve("filament_2", 4, true);
    b.point_data.pop_back();  // one array fewer
    m = message({curve("filament_1", 4, true), b});
    CHECK(m.find("lacks point data \"kappa\"") != std::string::npos);

    b = curve("filament_2", 4, true);
    std::swap(b.point_data[0], b.point_data[1]);  // another order
    CHECK(message({curve("filament_1", 4, true), b}).find("filament_2") != std::string::npos);

    b = curve("filament_2", 4, true);
    b.vector_data[0].second = Eigen::Matrix3Xd::Zero(3, 5);
    m = message({curve("filament_1", 4, true), b});
    CHECK(m.find("vector data \"N1\" has 5 columns") != std::string::npos);

    auto c = curve("one", 4, true);
    c.point_data.emplace_back("t", Eigen::ArrayXd::Zero(4));  // the csv's time column
    CHECK(message({c}).find("\"t\"") != std::string::npos);
    c = curve("one", 4, true);
    c.point_data[0].first = "a,b";
    CHECK(message({c}).find("\"a,b\"") != std::string::npos);
    CHECK(message({curve("none", 0, true)}).find("no points") != std::string::npos);
    // Nothing was written by the refused snapshots.
    CHECK_FALSE(fs::exists(dir / "snapshots.pvd"));
    CHECK(fs::is_empty(dir / "snapshots"));
  }
}
