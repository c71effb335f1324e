#include "sweep_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "strand/error.hpp"

namespace strand::runner {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  return std::string(s.substr(b, s.find_last_not_of(" \t") - b + 1));
}

std::optional<double> number(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Items separated by commas outside brackets, braces and quotes (a TOML array or a formula
// string may hold commas).
std::vector<std::string> split_items(const std::string& list) {
  std::vector<std::string> items(1);
  int depth = 0;
  char quote = 0;
  for (char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{' || c == '(') {
      ++depth;
    } else if (c == ']' || c == '}' || c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      items.emplace_back();
      continue;
    }
    items.back() += c;
  }
  for (auto& i : items) i = trim(i);
  return items;
}

// 15 significant digits: a range's values as a user would write them (0.3, not
// 0.30000000000000004), and the same text on every machine.
std::string range_value(double v) { return fmt::format("{:.15g}", v == 0.0 ? 0.0 : v); }

}  // namespace

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out(1);
  for (char c : text)
    if (c == separator)
      out.emplace_back();
    else
      out.back().push_back(c);
  return out;
}

Vary parse_vary(const std::string& option) {
  const auto eq = option.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(
        fmt::format("--vary '{}': expected KEY=LIST (v1,v2,..., start:stop:count or "
                    "log:start:stop:count)",
                    option));
  Vary v;
  v.option = option;
  v.key = trim(std::string_view(option).substr(0, eq));
  const std::string list = trim(std::string_view(option).substr(eq + 1));
  if (v.key.find('.') == std::string::npos || v.key.front() == '.' || v.key.back() == '.')
    throw InputError(fmt::format("--vary {}: the key must be section.key, e.g. time.dt", option));
  if (list.empty()) throw InputError(fmt::format("--vary {}: empty list of values", option));
  const std::vector<std::string> parts = split(list, ':');
  const bool log = parts.size() == 4 && trim(parts[0]) == "log";
  const std::size_t first = log ? 1 : 0;
  // A range when the fields are start:stop:count with numbers for start and stop (a formula
  // such as "a < 1 ? 0 : 1" is a value, not a range).
  if (log || (parts.size() == 3 && number(trim(parts[0])) && number(trim(parts[1])))) {
    const auto start = number(trim(parts[first])), stop = number(trim(parts[first + 1]));
    const std::string count_text = trim(parts[first + 2]);
    const auto count = number(count_text);
    if (!start || !stop) throw InputError(fmt::format("--vary {}: start and stop of a range must be numbers", option));
    if (!count || count_text.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("--vary {}: the count '{}' must be a whole number", option, count_text));
    if (*count < 1) throw InputError(fmt::format("--vary {}: count 0: a range needs at least 1 value", option));
    if (*count > 1e6) throw InputError(fmt::format("--vary {}: count {} is more than 10^6 values", option, *count));
    if (log && !(*start > 0 && *stop > 0))
      throw InputError(fmt::format("--vary {}: a log range needs start > 0 and stop > 0", option));
    const long n = static_cast<long>(*count);
    for (long i = 0; i < n; ++i) {
      const double f = n == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(n - 1);
      const double x = i == n - 1 && n > 1 ? *stop
                       : log               ? *start * std::pow(*stop / *start, f)
                                           : *start + (*stop - *start) * f;
      v.values.push_back(range_value(x));
    }
    return v;
  }
  v.values = split_items(list);
  for (std::size_t i = 0; i < v.values.size(); ++i)
    if (v.values[i].empty()) throw InputError(fmt::format("--vary {}: value {} of the list is empty", option, i + 1));
  return v;
}

std::vector<Point> make_points(const std::vector<Vary>& varies, bool zip) {
  std::size_t n = varies.empty() ? 0 : 1;
  for (const auto& v : varies) {
    if (zip && v.values.size() != varies[0].values.size())
      throw InputError(
          fmt::format("--zip: --vary {} has {} values but --vary {} has {}; zipped lists must be "
                      "equally long",
                      v.key, v.values.size(), varies[0].key, varies[0].values.size()));
    if (!zip) n *= v.values.size();
    if (n > 10'000'000) throw InputError("sweep: more than 10^7 points");
  }
  if (zip) n = varies[0].values.size();
  const int width = std::max<int>(4, static_cast<int>(std::to_string(n).size()));
  std::vector<Point> points(n);
  for (std::size_t p = 0; p < n; ++p) {
    points[p].name = fmt::format("p{:0{}}", p + 1, width);
    // The Cartesian product in the order of the --vary options, the last varying fastest.
    std::size_t rest = p;
    std::vector<std::size_t> index(varies.size());
    for (std::size_t k = varies.size(); k-- > 0;) {
      index[k] = zip ? p : rest % varies[k].values.size();
      rest /= varies[k].values.size();
    }
    for (std::size_t k = 0; k < varies.size(); ++k) {
      points[p].values.push_back(varies[k].values[index[k]]);
      points[p].assignments.push_back(varies[k].key + "=" + varies[k].values[index[k]]);
    }
  }
  return points;
}

}  // namespace strand::runner
