#include "strand/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "strand/scheme.hpp"

namespace strand {

KeySpec& ConfigSpec::add(std::string key, ValueType type, std::optional<Value> fallback, std::string doc) {
  KeySpec spec;
  spec.key = std::move(key);
  spec.type = type;
  spec.fallback = std::move(fallback);
  spec.doc = std::move(doc);
  for (auto& k : keys_)
    if (k.key == spec.key) return k = std::move(spec);
  return keys_.emplace_back(std::move(spec));
}

const KeySpec* ConfigSpec::find(std::string_view key) const {
  for (const auto& k : keys_)
    if (k.key == key) return &k;
  return nullptr;
}

std::vector<std::string> ConfigSpec::sections() const {
  std::vector<std::string> out;
  for (const auto& k : keys_) {
    std::string s = k.key.substr(0, k.key.find('.'));
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string nearest(std::string_view word, const std::vector<std::string>& options) {
  std::string best;
  std::size_t best_d = std::string::npos;
  auto lower = [](std::string_view w) {
    std::string out(w);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  for (const auto& o : options) {
    const std::size_t d = edit_distance(lower(word), lower(o));
    if (d < best_d) best_d = d, best = o;
  }
  // A suggestion that needs more edits than a third of the word is no suggestion.
  return best_d <= std::max<std::size_t>(2, word.size() / 3) ? best : std::string();
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& options, std::string_view open,
                         std::string_view close) {
  const std::string n = nearest(word, options);
  return n.empty() ? std::string() : fmt::format(" (did you mean {}{}{}?)", open, n, close);
}

namespace {

std::pair<std::string, std::string> split_key(std::string_view key) {
  const auto dot = key.find('.');
  if (dot == std::string_view::npos) return {"", std::string(key)};
  return {std::string(key.substr(0, dot)), std::string(key.substr(dot + 1))};
}

const char* type_name(ValueType t) {
  switch (t) {
    case ValueType::integer:
      return "an integer";
    case ValueType::real:
      return "a number";
    case ValueType::string:
      return "a string";
    case ValueType::boolean:
      return "a boolean";
    case ValueType::real_array:
      return "an array of numbers";
  }
  return "?";
}

std::string format_real(double v) {
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  if (s == "inf" || s == "-inf" || s == "nan") s = (v < 0 ? "-inf" : (std::isnan(v) ? "nan" : "inf"));
  return s;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string format_node(const toml::node& n) {
  if (auto v = n.as_integer()) return fmt::format("{}", v->get());
  if (auto v = n.as_floating_point()) return format_real(v->get());
  if (auto v = n.as_boolean()) return v->get() ? "true" : "false";
  if (auto v = n.as_string()) return quote(v->get());
  if (auto a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + format_node(*a->get(i));
    return out + "]";
  }
  return "(a table)";
}

void insert_value(toml::table& section, const std::string& name, const Value& v) {
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          toml::array arr;
          for (double d : x) arr.push_back(d);
          section.insert_or_assign(name, std::move(arr));
        } else if constexpr (std::is_same_v<T, long long>) {
          section.insert_or_assign(name, static_cast<int64_t>(x));
        } else {
          section.insert_or_assign(name, x);
        }
      },
      v);
}

}  // namespace

Config::Config() : table_(std::make_unique<toml::table>()) {}
Config::~Config() = default;
Config::Config(const Config& o)
    : table_(std::make_unique<toml::table>(*o.table_)), source_(o.source_), overrides_(o.overrides_) {}
Config& Config::operator=(const Config& o) {
  table_ = std::make_unique<toml::table>(*o.table_);
  source_ = o.source_;
  overrides_ = o.overrides_;
  return *this;
}

Config Config::from_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(fmt::format("{}: config file not found", path));
  std::ifstream in(path);
  if (!in) throw InputError(fmt::format("{}: cannot read config file", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return from_string(ss.str(), path);
}

Config Config::from_string(std::string_view text, std::string source_name) {
  Config c;
  c.source_ = std::move(source_name);
  try {
    *c.table_ = toml::parse(text, c.source_);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: malformed TOML: {}", c.source_, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
  return c;
}

void Config::set(std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected section.key=value", assignment));
  std::string key(assignment.substr(0, eq));
  std::string value(assignment.substr(eq + 1));
  key.erase(key.find_last_not_of(" \t") + 1);
  auto [section, name] = split_key(key);
  if (section.empty() || name.empty() || name.find('.') != std::string::npos)
    throw InputError(fmt::format("--set '{}': the key must be section.key, e.g. time.dt", assignment));
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);  // a bare word: a string
  }
  if (!table_->contains(section)) table_->insert_or_assign(section, toml::table{});
  toml::table* sec = (*table_)[section].as_table();
  if (!sec) throw InputError(fmt::format("--set '{}': '{}' is not a section", assignment, section));
  sec->insert_or_assign(name, *parsed.get("v"));
  overrides_[section + "." + name] = std::string(assignment);
}

void Config::validate(const ConfigSpec& spec) {
  std::vector<std::string> names, sections = spec.sections();
  for (const auto& k : spec.keys()) names.push_back(k.key);
  for (auto&& [sec_key, sec_node] : *table_) {
    const std::string sec(sec_key.str());
    const auto line = sec_node.source().begin.line;
    if (!sec_node.is_table())
      throw InputError(fmt::format("{}: '{}' must be a [section]; valid sections: {}", where_line(line), sec,
                                   fmt::join(sections, ", ")));
    if (std::find(sections.begin(), sections.end(), sec) == sections.end())
      throw InputError(fmt::format("{}: unknown section [{}]{}; valid sections: {}", where_line(line), sec,
                                   did_you_mean(sec, sections, "[", "]"), fmt::join(sections, ", ")));
    for (auto&& [key, node] : *sec_node.as_table()) {
      const std::string full = sec + "." + std::string(key.str());
      const KeySpec* k = spec.find(full);
      if (!k)
        throw InputError(fmt::format("{}: unknown key '{}'{}", where(full), full, did_you_mean(full, names, "'", "'")));
      bool ok = false;
      switch (k->type) {
        case ValueType::integer:
          ok = node.is_integer();
          break;
        case ValueType::real:
          ok = node.is_number();
          break;
        case ValueType::string:
          ok = node.is_string();
          break;
        case ValueType::boolean:
          ok = node.is_boolean();
          break;
        case ValueType::real_array:
          ok = node.is_array() && std::all_of(node.as_array()->begin(), node.as_array()->end(),
                                              [](const toml::node& e) { return e.is_number(); });
          break;
      }
      if (!ok)
        throw InputError(
            fmt::format("{}: {} = {}: must be {}", where(full), full, format_node(node), type_name(k->type)));
    }
  }
  for (const auto& k : spec.keys()) {
    auto [sec, name] = split_key(k.key);
    if (!has(k.key)) {
      if (k.fallback) {
        if (!table_->contains(sec)) table_->insert_or_assign(sec, toml::table{});
        insert_value(*(*table_)[sec].as_table(), name, *k.fallback);
      } else if (!k.optional) {
        throw InputError(fmt::format("{}: missing required key '{}' ({})", source_, k.key, k.doc));
      }
      continue;
    }
    auto check = [&](double v, const char* what) {
      if (k.min && (v < *k.min || (k.min_exclusive && v == *k.min)))
        fail(k.key, fmt::format("{} must be {} {}", what, k.min_exclusive ? ">" : ">=", *k.min));
      if (k.max && v > *k.max) fail(k.key, fmt::format("{} must be <= {}", what, *k.max));
    };
    switch (k.type) {
      case ValueType::integer:
        check(static_cast<double>(integer(k.key)), "value");
        break;
      case ValueType::real: {
        const double v = real(k.key);
        if (!std::isfinite(v)) fail(k.key, "must be a finite number");
        check(v, "value");
        break;
      }
      case ValueType::real_array:
        check(static_cast<double>(reals(k.key).size()), "array length");
        break;
      case ValueType::string:
        if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), string(k.key)) == k.choices.end())
          fail(k.key, fmt::format("must be one of {}{}", fmt::join(k.choices, ", "),
                                  did_you_mean(string(k.key), k.choices, "\"", "\"")));
        break;
      case ValueType::boolean:
        break;
    }
  }
}

namespace {
const toml::node* lookup(const toml::table& t, std::string_view key) {
  auto [sec, name] = split_key(key);
  const toml::table* s = t[sec].as_table();
  return s ? s->get(name) : nullptr;
}
}  // namespace

bool Config::has(std::string_view key) const { return lookup(*table_, key) != nullptr; }

long long Config::integer(std::string_view key) const {
  const toml::node* n = lookup(*table_, key);
  if (!n || !n->is_integer()) fail(key, "must be an integer");
  return n->as_integer()->get();
}

double Config::real(std::string_view key) const {
  const toml::node* n = lookup(*table_, key);
  if (!n || !n->is_number()) fail(key, "must be a number");
  return n->value<double>().value();
}

std::string Config::string(std::string_view key) const {
  const toml::node* n = lookup(*table_, key);
  if (!n || !n->is_string()) fail(key, "must be a string");
  return n->as_string()->get();
}

bool Config::boolean(std::string_view key) const {
  const toml::node* n = lookup(*table_, key);
  if (!n || !n->is_boolean()) fail(key, "must be a boolean");
  return n->as_boolean()->get();
}

std::vector<double> Config::reals(std::string_view key) const {
  const toml::node* n = lookup(*table_, key);
  if (!n || !n->is_array()) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const auto& e : *n->as_array()) {
    if (!e.is_number()) fail(key, "must be an array of numbers");
    out.push_back(e.value<double>().value());
  }
  return out;
}

std::string Config::where_line(std::size_t line) const { return fmt::format("{}:{}", source_, line); }

std::string Config::where(std::string_view key) const {
  if (auto it = overrides_.find(std::string(key)); it != overrides_.end()) return fmt::format("--set {}", it->second);
  const toml::node* n = lookup(*table_, key);
  if (n && n->source().begin.line > 0) {
    const auto& path = n->source().path;
    return fmt::format("{}:{}", path && *path != source_ && !path->empty() ? *path : source_, n->source().begin.line);
  }
  return source_;
}

void Config::fail(std::string_view key, std::string_view message) const {
  const toml::node* n = lookup(*table_, key);
  if (n) throw InputError(fmt::format("{}: {} = {}: {}", where(key), key, format_node(*n), message));
  throw InputError(fmt::format("{}: {}: {}", where(key), key, message));
}

std::string Config::to_toml(const ConfigSpec* spec) const {
  std::string out;
  std::vector<std::string> sections;
  if (spec) sections = spec->sections();
  for (auto&& [k, v] : *table_)
    if (std::find(sections.begin(), sections.end(), std::string(k.str())) == sections.end())
      sections.emplace_back(k.str());
  for (const auto& sec : sections) {
    const toml::table* t = (*table_)[sec].as_table();
    std::string body;
    auto emit = [&](const std::string& name, const toml::node* node, const KeySpec* k) {
      std::string line = node ? fmt::format("{} = {}", name, format_node(*node)) : fmt::format("# {} =", name);
      if (k) {
        line = fmt::format("{:<40} # {}", line, k->doc);
        if (!k->choices.empty()) line += fmt::format(" ({})", fmt::join(k->choices, " | "));
        if (!node) line += " (optional)";
      }
      body += line + "\n";
    };
    if (spec) {
      for (const auto& k : spec->keys()) {
        auto [s, name] = split_key(k.key);
        if (s == sec) emit(name, t ? t->get(name) : nullptr, &k);
      }
    }
    if (t)
      for (auto&& [name, node] : *t)
        if (!spec || !spec->find(sec + "." + std::string(name.str()))) emit(std::string(name.str()), &node, nullptr);
    if (!body.empty()) out += (out.empty() ? "" : "\n") + fmt::format("[{}]\n", sec) + body;
  }
  return out;
}

void declare_kernel_keys(ConfigSpec& spec) {
  spec.add("grid.N", ValueType::integer, 128LL, "number of grid points per period (even)").at_least(8).at_most(1 << 20);
  spec.add("time.dt", ValueType::real, 1e-3, "fixed time step").greater_than(0.0);
  spec.add("time.t_end", ValueType::real, 1.0, "end time of the run").greater_than(0.0);
  std::vector<std::string> names;
  for (const auto& s : schemes()) names.emplace_back(s.name);
  spec.add("time.scheme", ValueType::string, std::string("sbdf4"), "time-stepping scheme").one_of(names);
  spec.add("output.every", ValueType::real, 0.1, "simulated time between snapshots and diagnostics rows")
      .greater_than(0.0);
  spec.add("run.tail_limit", ValueType::real, 0.05,
           "blow-up when a field's spectral tail (k > 3N/8) exceeds this fraction of its amplitude (or twice its "
           "initial value)")
      .greater_than(0.0);
  spec.add("run.closure_limit", ValueType::real, 1e-3,
           "blow-up when the reconstruction's closure residual grows by more than this")
      .greater_than(0.0);
  spec.add("filter.kind", ValueType::string, std::string("none"),
           "Fourier filter applied to every field after each step")
      .one_of({"none", "krasny", "exponential"});
  spec.add("filter.threshold", ValueType::real, 1e-13, "krasny: Fourier modes with |fhat_k| below this are zeroed")
      .greater_than(0.0);
  spec.add("filter.strength", ValueType::real, 10.0, "exponential: rho(k) = exp(-strength (2|k|/N)^order)")
      .greater_than(0.0);
  spec.add("filter.order", ValueType::integer, 25LL, "exponential: the filter's order").at_least(2).at_most(200);
}

void declare_curve_keys(ConfigSpec& spec, int dimension) {
  const char* axes[] = {"x", "y", "z"};
  for (int d = 0; d < dimension; ++d)
    spec.add(fmt::format("curve.{}", axes[d]), ValueType::string, std::nullopt,
             fmt::format("{}(a) of the initial curve, a formula in a over [0, period) (pi available)", axes[d]));
  spec.add("curve.period", ValueType::real, 1.0, "period P of the parameter a (and of alpha)").greater_than(0.0);
  spec.add("curve.shift", ValueType::real_array, std::nullopt,
           "period vector p with X(a + P) = X(a) + p; absent for a closed curve")
      .at_least(dimension)
      .at_most(dimension)
      .may_be_absent();
}

}  // namespace strand
