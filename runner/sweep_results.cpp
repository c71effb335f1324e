#include "sweep_results.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace strand::runner {

namespace fs = std::filesystem;

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? "\"\"" : c == '\n' ? " " : std::string(1, c);
  return out + "\"";
}

// run.json's numbers and booleans (null as an empty field), nested objects flattened as
// "object.key"; strings and arrays are left out.
void add_numbers(const nlohmann::ordered_json& value, const std::string& key,
                 std::vector<std::pair<std::string, std::string>>& out) {
  if (value.is_object()) {
    for (const auto& [k, v] : value.items()) add_numbers(v, key.empty() ? k : key + "." + k, out);
  } else if (value.is_number() || value.is_boolean()) {
    out.emplace_back(key, value.dump());
  } else if (value.is_null()) {
    out.emplace_back(key, "");
  }
}

}  // namespace

std::optional<std::string> read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

PointFolder read_point_folder(const fs::path& dir) {
  PointFolder f;
  f.checkpoint = fs::exists(dir / "checkpoint.bin");
  if (auto text = read_text(dir / "run.json")) {
    const auto run = nlohmann::ordered_json::parse(*text, nullptr, false);
    if (run.is_object()) {
      if (run.contains("status") && run["status"].is_string()) f.status = run["status"].get<std::string>();
      if (run.contains("message") && run["message"].is_string()) f.message = run["message"].get<std::string>();
      add_numbers(run, "", f.numbers);
    }
  }
  if (auto csv = read_text(dir / "diagnostics.csv")) {
    // Complete lines only: the header and the last row written.
    std::vector<std::string> lines;
    std::size_t b = 0;
    for (std::size_t e; (e = csv->find('\n', b)) != std::string::npos; b = e + 1)
      lines.push_back(csv->substr(b, e - b));
    if (lines.size() >= 2) {
      const auto names = split(lines.front(), ','), values = split(lines.back(), ',');
      for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
        if (names[i] != "t") f.final_row.emplace_back(names[i], values[i]);
    }
  }
  return f;
}

bool finished_status(const std::optional<std::string>& s) { return s && (*s == "completed" || *s == "event" || *s == "blew_up"); }

std::string status_of_exit(int code) {
  switch (code) {
    case 0:
      return "completed";
    case 2:
      return "bad_input";
    case 3:
      return "blew_up";
    case 4:
      return "plugin_failure";
    case 5:
      return "failed";
    case 130:
      return "interrupted";
  }
  return fmt::format("exit_{}", code);
}

std::string sweep_csv(const std::vector<Vary>& varies, const std::vector<Point>& points, const std::vector<Row>& rows) {
  std::vector<std::string> numbers, finals;
  auto add = [](std::vector<std::string>& names, const std::string& n) {
    if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n);
  };
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.folder.numbers) add(numbers, k);
    for (const auto& [k, v] : r.folder.final_row) add(finals, k);
  }
  auto lookup = [](const std::vector<std::pair<std::string, std::string>>& fields, const std::string& name) {
    for (const auto& [k, v] : fields)
      if (k == name) return v;
    return std::string();
  };
  std::string csv = "point";
  auto field = [&csv](const std::string& text) { (csv += ',') += text; };
  for (const auto& v : varies) field(csv_field(v.key));
  csv += ",status,exit_code";
  for (const auto& n : numbers) field(n);
  // A diagnostic named like a run.json field is written final_<name>.
  for (const auto& n : finals) field(std::find(numbers.begin(), numbers.end(), n) == numbers.end() ? n : "final_" + n);
  csv += ",message\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Row& r = rows[i];
    csv += points[i].name;
    for (const auto& v : points[i].values) field(csv_field(v));
    field(r.status);
    field(r.exit_code ? std::to_string(*r.exit_code) : "");
    for (const auto& n : numbers) field(lookup(r.folder.numbers, n));
    for (const auto& n : finals) field(lookup(r.folder.final_row, n));
    field(csv_field(r.message));
    csv += '\n';
  }
  return csv;
}

}  // namespace strand::runner
