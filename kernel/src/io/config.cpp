#include "strand/io/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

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

KeySpec& ConfigSpec::set_default(std::string_view key, Value value) {
  auto k = std::find_if(keys_.begin(), keys_.end(), [&](const KeySpec& spec) { return spec.key == key; });
  if (k == keys_.end())
    throw std::logic_error(fmt::format("set_default(\"{}\"): no such key is declared (declare it first)", key));
  static constexpr ValueType type_of[] = {ValueType::integer, ValueType::real, ValueType::string, ValueType::boolean,
                                          ValueType::real_array};
  if (type_of[value.index()] != k->type)
    throw std::logic_error(fmt::format("set_default(\"{}\"): the value is not of the key's type", key));
  if (const auto* s = std::get_if<std::string>(&value))
    if (!k->choices.empty() && std::find(k->choices.begin(), k->choices.end(), *s) == k->choices.end())
      throw std::logic_error(
          fmt::format("set_default(\"{}\", \"{}\"): not one of {}", key, *s, fmt::join(k->choices, ", ")));
  k->fallback = std::move(value);
  return *k;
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
  for (const auto& t : table_arrays_)
    if (std::find(out.begin(), out.end(), t.name) == out.end()) out.push_back(t.name);
  return out;
}

TableArraySpec& ConfigSpec::add_table_array(std::string name, std::string doc) {
  TableArraySpec spec;
  spec.name = std::move(name);
  spec.doc = std::move(doc);
  for (auto& t : table_arrays_)
    if (t.name == spec.name) return t = std::move(spec);
  return table_arrays_.emplace_back(std::move(spec));
}

const TableArraySpec* ConfigSpec::find_table_array(std::string_view name) const {
  for (const auto& t : table_arrays_)
    if (t.name == name) return &t;
  return nullptr;
}

void ConfigSpec::add_check(std::string name, Check check) {
  for (auto& c : checks_)
    if (c.first == name) return void(c.second = std::move(check));
  checks_.emplace_back(std::move(name), std::move(check));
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

std::string shortened(std::string_view text) {
  constexpr std::size_t shown = 200;
  if (text.size() <= shown) return std::string(text);
  return fmt::format("{}... ({} characters)", text.substr(0, shown), text.size());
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

// A key as the accessors take it: "section.name", or "section.N.name" / "section[N].name" for
// the N-th (1-based) table of the array of tables [[section]].
struct KeyRef {
  std::string section;
  bool element = false;
  std::size_t index = 0;
  std::string name;

  // The form of overrides_ and the accessors: "section.name" or "section.N.name".
  std::string canonical() const {
    if (element) return fmt::format("{}.{}.{}", section, index, name);
    return section.empty() ? name : section + "." + name;
  }
  // The form of messages: "section.name" or "section[N].name".
  std::string shown() const {
    if (element) return fmt::format("{}[{}].{}", section, index, name);
    return canonical();
  }
};

std::optional<std::size_t> table_index(std::string_view digits) {
  if (digits.empty() || digits.size() > 9) return std::nullopt;
  std::size_t n = 0;
  for (char c : digits) {
    if (c < '0' || c > '9') return std::nullopt;
    n = 10 * n + static_cast<std::size_t>(c - '0');
  }
  return n;
}

KeyRef parse_key(std::string_view key) {
  KeyRef r;
  const auto dot = key.find('.');
  const auto open = key.find('[');
  if (open != std::string_view::npos && open < dot) {  // "section[N].name"
    const auto close = key.find(']', open);
    if (close != std::string_view::npos && close + 1 < key.size() && key[close + 1] == '.')
      if (auto n = table_index(key.substr(open + 1, close - open - 1))) {
        r.section = std::string(key.substr(0, open));
        r.element = true;
        r.index = *n;
        r.name = std::string(key.substr(close + 2));
        return r;
      }
  }
  if (dot == std::string_view::npos) {
    r.name = std::string(key);
    return r;
  }
  r.section = std::string(key.substr(0, dot));
  const std::string_view rest = key.substr(dot + 1);
  const auto dot2 = rest.find('.');
  if (dot2 != std::string_view::npos)
    if (auto n = table_index(rest.substr(0, dot2))) {  // "section.N.name"
      r.element = true;
      r.index = *n;
      r.name = std::string(rest.substr(dot2 + 1));
      return r;
    }
  r.name = std::string(rest);
  return r;
}

bool all_tables(const toml::array& a) {
  return std::all_of(a.begin(), a.end(), [](const toml::node& e) { return e.is_table(); });
}

// The number of tables of an array of tables; 0 for anything else.
std::size_t table_count(const toml::node* n) {
  const toml::array* a = n ? n->as_array() : nullptr;
  return a && all_tables(*a) ? a->size() : 0;
}

// The table a key lives in: the section's table, or the N-th table of the section's array.
const toml::table* section_table(const toml::table& t, const KeyRef& r) {
  if (!r.element) return t[r.section].as_table();
  const toml::node* n = t.get(r.section);
  if (r.index == 0 || r.index > table_count(n)) return nullptr;
  return n->as_array()->get(r.index - 1)->as_table();
}

toml::table* section_table(toml::table& t, const KeyRef& r) {
  return const_cast<toml::table*>(section_table(static_cast<const toml::table&>(t), r));
}

const toml::node* lookup(const toml::table& t, const KeyRef& r) {
  const toml::table* s = section_table(t, r);
  return s ? s->get(r.name) : nullptr;
}

// "file:line" of a node read from the text, or "" for a node made by a default or --set.
std::string located(const toml::node& n, const std::string& source) {
  const auto line = n.source().begin.line;
  if (line == 0) return "";
  const auto& path = n.source().path;
  return fmt::format("{}:{}", path && *path != source && !path->empty() ? *path : source, line);
}

bool matches(ValueType type, const toml::node& node) {
  switch (type) {
    case ValueType::integer:
      return node.is_integer();
    case ValueType::real:
      return node.is_number();
    case ValueType::string:
      return node.is_string();
    case ValueType::boolean:
      return node.is_boolean();
    case ValueType::real_array:
      return node.is_array() && std::all_of(node.as_array()->begin(), node.as_array()->end(),
                                            [](const toml::node& e) { return e.is_number(); });
  }
  return false;
}

std::string tables_phrase(std::size_t n, const std::string& section) {
  if (n == 0) return fmt::format("there are no [[{}]] tables", section);
  if (n == 1) return fmt::format("there is only 1 [[{}]] table", section);
  return fmt::format("there are only {} [[{}]] tables", n, section);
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

// A TOML basic string: quotes, backslashes and control characters escaped (a string with a
// newline was written raw, and the resolved TOML did not parse back: fuzz_config's finding).
std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (u < 0x20 || u == 0x7f)
      out += fmt::format("\\u{:04X}", u);
    else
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

// A value as a message quotes it: a long array (the points of a curve) by its first values and
// its length, so that the message stays one readable line.
std::string format_quoted(const toml::node& n) {
  const toml::array* a = n.as_array();
  if (!a || a->size() <= 8) return shortened(format_node(n));
  std::string out = "[";
  for (std::size_t i = 0; i < 3; ++i) out += format_node(*a->get(i)) + ", ";
  return out + fmt::format("... ({} values)]", a->size());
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

std::string format_value(const Value& v) {
  toml::table t;
  insert_value(t, "v", v);
  return format_node(*t.get("v"));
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
Config::Config(Config&&) noexcept = default;
Config& Config::operator=(Config&&) noexcept = default;

std::optional<std::string> not_an_input_file(const std::string& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) return std::nullopt;  // the reader says it is missing
  if (std::filesystem::is_directory(status)) return "is a folder, not a file";
  if (!std::filesystem::is_regular_file(status)) return "is not a regular file (a device or a pipe?)";
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > max_input_bytes)
    return fmt::format("is {} bytes, more than the {} MiB an input file may be", size, max_input_bytes >> 20);
  return std::nullopt;
}

Config Config::from_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(fmt::format("{}: config file not found", path));
  if (auto why = not_an_input_file(path)) throw InputError(fmt::format("{}: the config file {}", path, *why));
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

Config Config::from_table(const toml::table& table, std::string source_name) {
  Config c;
  c.source_ = std::move(source_name);
  *c.table_ = table;
  return c;
}

void Config::set(std::string_view assignment, std::string_view origin) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw InputError(fmt::format("--set '{}': expected section.key=value", assignment));
  std::string key(assignment.substr(0, eq));
  std::string value(assignment.substr(eq + 1));
  key.erase(key.find_last_not_of(" \t") + 1);
  const KeyRef ref = parse_key(key);
  if (ref.section.empty() || ref.name.empty() || ref.name.find('.') != std::string::npos)
    throw InputError(fmt::format("--set '{}': the key must be section.key, e.g. time.dt", assignment));
  toml::table parsed;
  try {
    parsed = toml::parse(std::string_view("v = " + value), std::string_view("--set"));
  } catch (const toml::parse_error&) {
    parsed.insert_or_assign("v", value);  // a bare word: a string
  }
  toml::table* sec = nullptr;
  if (ref.element) {
    const std::size_t n = count(ref.section);
    if (ref.index == 0)
      throw InputError(fmt::format("--set {}: [[{}]] tables are numbered from 1", assignment, ref.section));
    if (ref.index > n)
      throw InputError(
          fmt::format("--set {}: {} (--set cannot add tables)", assignment, tables_phrase(n, ref.section)));
    sec = section_table(*table_, ref);
  } else {
    if (count(ref.section) > 0)
      throw InputError(fmt::format("--set '{}': [[{}]] is an array of tables; name one, e.g. {}.1.{}", assignment,
                                   ref.section, ref.section, ref.name));
    if (!table_->contains(ref.section)) table_->insert_or_assign(ref.section, toml::table{});
    sec = (*table_)[ref.section].as_table();
    if (!sec) throw InputError(fmt::format("--set '{}': '{}' is not a section", assignment, ref.section));
  }
  sec->insert_or_assign(ref.name, *parsed.get("v"));
  overrides_[ref.canonical()] = origin.empty() ? fmt::format("--set {}", assignment) : std::string(origin);
}

void Config::validate(const ConfigSpec& spec) {
  const std::vector<std::string> sections = spec.sections();
  std::vector<std::string> names, shown_sections;  // plain keys, for suggestions; sections as written
  for (const auto& k : spec.keys())
    if (!spec.find_table_array(split_key(k.key).first)) names.push_back(k.key);
  for (const auto& s : sections) shown_sections.push_back(spec.find_table_array(s) ? "[[" + s + "]]" : s);
  const std::string valid = fmt::format("{}", fmt::join(shown_sections, ", "));
  // Where a section is: its header's line, or the --set that made it.
  auto section_where = [&](const std::string& sec, const toml::node& node) {
    if (node.source().begin.line > 0) return where_line(node.source().begin.line);
    if (const toml::table* t = node.as_table())
      for (auto&& [k, v] : *t) return where(sec + "." + std::string(k.str()));
    return source_;
  };
  // The keys of one table: the section's (index 0) or the index-th of its array.
  auto check_keys = [&](const std::string& sec, std::size_t index, const toml::table& table) {
    for (auto&& [key, node] : table) {
      const KeyRef ref{sec, index > 0, index, std::string(key.str())};
      const KeySpec* k = spec.find(sec + "." + ref.name);
      if (!k) {
        if (index == 0)
          throw InputError(fmt::format("{}: unknown key '{}'{}", where(ref.canonical()), ref.shown(),
                                       did_you_mean(ref.shown(), names, "'", "'")));
        std::vector<std::string> options;
        for (const auto& o : spec.keys())
          if (auto [s, n] = split_key(o.key); s == sec) options.push_back(KeyRef{sec, true, index, n}.shown());
        throw InputError(fmt::format("{}: unknown key '{}'{}", where(ref.canonical()), ref.shown(),
                                     did_you_mean(ref.shown(), options, "'", "'")));
      }
      if (!matches(k->type, node))
        throw InputError(fmt::format("{}: {} = {}: must be {}", where(ref.canonical()), ref.shown(),
                                     format_quoted(node), type_name(k->type)));
    }
  };
  for (auto&& [sec_key, sec_node] : *table_) {
    const std::string sec(sec_key.str());
    const TableArraySpec* array_spec = spec.find_table_array(sec);
    const toml::array* arr = sec_node.as_array();
    const bool tables = arr && all_tables(*arr);
    const bool written_as_array = tables && !arr->empty();
    const toml::node& first = written_as_array ? *arr->get(0) : sec_node;
    if (!sec_node.is_table() && !written_as_array && !(array_spec && tables)) {
      if (array_spec)
        throw InputError(
            fmt::format("{}: '{}' must be written as [[{}]] tables", section_where(sec, sec_node), sec, sec));
      throw InputError(
          fmt::format("{}: '{}' must be a [section]; valid sections: {}", section_where(sec, sec_node), sec, valid));
    }
    if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
      const std::string n = nearest(sec, sections);
      const std::string hint =
          n.empty() ? std::string()
                    : fmt::format(" (did you mean {}?)", spec.find_table_array(n) ? "[[" + n + "]]" : "[" + n + "]");
      throw InputError(fmt::format("{}: unknown section {}{}; valid sections: {}", section_where(sec, first),
                                   written_as_array ? "[[" + sec + "]]" : "[" + sec + "]", hint, valid));
    }
    if (array_spec && sec_node.is_table())
      throw InputError(fmt::format("{}: [{}] is an array of tables: write each table as [[{}]]",
                                   section_where(sec, sec_node), sec, sec));
    if (!array_spec && !sec_node.is_table())
      throw InputError(fmt::format("{}: [[{}]] is a single table, not an array of tables: write it once, as [{}]",
                                   section_where(sec, first), sec, sec));
    if (array_spec) {
      for (std::size_t i = 0; i < arr->size(); ++i) check_keys(sec, i + 1, *arr->get(i)->as_table());
    } else {
      check_keys(sec, 0, *sec_node.as_table());
    }
  }
  for (const auto& a : spec.table_arrays()) {
    const std::size_t n = count(a.name);
    const bool too_many = a.max_count && n > *a.max_count;
    if (n >= a.min_count && !too_many) continue;
    std::string expected;
    if (a.max_count && *a.max_count == a.min_count)
      expected = fmt::format("exactly {}", a.min_count);
    else if (a.max_count && a.min_count > 0)
      expected = fmt::format("between {} and {}", a.min_count, *a.max_count);
    else if (a.max_count)
      expected = fmt::format("at most {}", *a.max_count);
    else
      expected = fmt::format("at least {}", a.min_count);
    // Too many: the first table too many; too few: the file.
    std::string at = source_;
    if (too_many)
      if (std::string line = located(*section_table(*table_, KeyRef{a.name, true, *a.max_count + 1, ""}), source_);
          !line.empty())
        at = line;
    throw InputError(fmt::format("{}: {} [[{}]] table{} given, expected {} ({})", at, n, a.name, n == 1 ? "" : "s",
                                 expected, a.doc));
  }
  auto check_value = [&](const KeySpec& k, const KeyRef& ref) {
    const std::string key = ref.canonical();
    if (!has(key)) {
      if (k.fallback) {
        if (!ref.element && !table_->contains(ref.section)) table_->insert_or_assign(ref.section, toml::table{});
        insert_value(*section_table(*table_, ref), ref.name, *k.fallback);
      } else if (!k.optional) {
        throw InputError(
            fmt::format("{}: missing required key '{}' ({})", ref.element ? where(key) : source_, ref.shown(), k.doc));
      }
      return;
    }
    auto check = [&](double v, const char* what) {
      if (k.min && (v < *k.min || (k.min_exclusive && v == *k.min)))
        fail(key, fmt::format("{} must be {} {}", what, k.min_exclusive ? ">" : ">=", *k.min));
      if (k.max && v > *k.max) fail(key, fmt::format("{} must be <= {}", what, *k.max));
    };
    switch (k.type) {
      case ValueType::integer:
        check(static_cast<double>(integer(key)), "value");
        break;
      case ValueType::real: {
        const double v = real(key);
        if (!std::isfinite(v)) fail(key, "must be a finite number");
        check(v, "value");
        break;
      }
      case ValueType::real_array:
        check(static_cast<double>(reals(key).size()), "array length");
        break;
      case ValueType::string:
        if (k.file) {
          const std::filesystem::path given = string(key);
          const bool from_file = !overrides_.contains(key) && std::filesystem::is_regular_file(source_);
          const std::filesystem::path base =
              from_file ? std::filesystem::absolute(source_).parent_path() : std::filesystem::current_path();
          const std::string at = where(key);
          section_table(*table_, ref)->insert_or_assign(ref.name, (base / given).lexically_normal().string());
          overrides_[key] = at;  // messages keep naming where the key was written
        }
        if (!k.choices.empty() && std::find(k.choices.begin(), k.choices.end(), string(key)) == k.choices.end())
          fail(key, fmt::format("must be one of {}{}", fmt::join(k.choices, ", "),
                                did_you_mean(string(key), k.choices, "\"", "\"")));
        break;
      case ValueType::boolean:
        break;
    }
  };
  for (const auto& k : spec.keys()) {
    auto [sec, name] = split_key(k.key);
    if (spec.find_table_array(sec)) {
      for (std::size_t i = 1, n = count(sec); i <= n; ++i) check_value(k, KeyRef{sec, true, i, name});
    } else {
      check_value(k, KeyRef{sec, false, 0, name});
    }
  }
  for (const auto& [name, check] : spec.checks()) check(*this);
}

bool Config::has(std::string_view key) const { return lookup(*table_, parse_key(key)) != nullptr; }

std::size_t Config::count(std::string_view section) const { return table_count(table_->get(section)); }

bool Config::written(std::string_view section) const {
  const toml::node* n = table_->get(section);
  if (!n) return false;
  if (n->source().begin.line > 0) return true;
  if (const toml::table* t = n->as_table())
    for (auto&& [k, v] : *t)
      if (v.source().begin.line > 0) return true;
  if (const toml::array* a = n->as_array())
    for (auto&& e : *a)
      if (e.source().begin.line > 0) return true;
  return false;
}

long long Config::integer(std::string_view key) const {
  const toml::node* n = lookup(*table_, parse_key(key));
  if (!n || !n->is_integer()) fail(key, "must be an integer");
  return n->as_integer()->get();
}

namespace {
// A TOML number as a double. (toml++'s value<double>() is empty for an integer beyond 2^53,
// which a double holds only rounded: fuzz_config found `shift = [62283185307179586, 0, 0]`.)
double as_double(const toml::node& n) {
  return n.is_integer() ? static_cast<double>(n.as_integer()->get()) : n.as_floating_point()->get();
}

// Whether a validated node holds the value v (an integer written for a real key is that real).
bool holds(const toml::node& n, const Value& v) {
  if (const auto* d = std::get_if<double>(&v)) return n.is_number() && as_double(n) == *d;
  if (const auto* a = std::get_if<std::vector<double>>(&v)) {
    const toml::array* arr = n.as_array();
    if (!arr || arr->size() != a->size()) return false;
    for (std::size_t i = 0; i < a->size(); ++i)
      if (!arr->get(i)->is_number() || as_double(*arr->get(i)) != (*a)[i]) return false;
    return true;
  }
  return format_node(n) == format_value(v);
}
}  // namespace

double Config::real(std::string_view key) const {
  const toml::node* n = lookup(*table_, parse_key(key));
  if (!n || !n->is_number()) fail(key, "must be a number");
  return as_double(*n);
}

std::string Config::string(std::string_view key) const {
  const toml::node* n = lookup(*table_, parse_key(key));
  if (!n || !n->is_string()) fail(key, "must be a string");
  return n->as_string()->get();
}

bool Config::boolean(std::string_view key) const {
  const toml::node* n = lookup(*table_, parse_key(key));
  if (!n || !n->is_boolean()) fail(key, "must be a boolean");
  return n->as_boolean()->get();
}

std::vector<double> Config::reals(std::string_view key) const {
  const toml::node* n = lookup(*table_, parse_key(key));
  if (!n || !n->is_array()) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const auto& e : *n->as_array()) {
    if (!e.is_number()) fail(key, "must be an array of numbers");
    out.push_back(as_double(e));
  }
  return out;
}

std::string Config::where_line(std::size_t line) const { return fmt::format("{}:{}", source_, line); }

std::string Config::where(std::string_view key) const {
  const KeyRef ref = parse_key(key);
  if (auto it = overrides_.find(ref.canonical()); it != overrides_.end()) {
    // (a long assignment, such as a curve's points, is named by its option and key alone)
    if (it->second.size() > 86)
      return fmt::format("{} {}=...", it->second.substr(0, it->second.find(' ')), ref.canonical());
    return it->second;
  }
  if (const toml::node* n = lookup(*table_, ref))
    if (std::string at = located(*n, source_); !at.empty()) return at;
  if (ref.element)  // a default, or a missing key, of a table: the table's header
    if (const toml::table* t = section_table(*table_, ref))
      if (std::string at = located(*t, source_); !at.empty()) return at;
  return source_;
}

void Config::fail(std::string_view key, std::string_view message) const {
  const KeyRef ref = parse_key(key);
  const toml::node* n = lookup(*table_, ref);
  if (n) throw InputError(fmt::format("{}: {} = {}: {}", where(key), ref.shown(), format_quoted(*n), message));
  throw InputError(fmt::format("{}: {}: {}", where(key), ref.shown(), message));
}

std::string Config::to_toml(const ConfigSpec* spec, const Config* written) const {
  std::string out;
  std::vector<std::string> sections;
  if (spec) sections = spec->sections();
  for (auto&& [k, v] : *table_)
    if (std::find(sections.begin(), sections.end(), std::string(k.str())) == sections.end())
      sections.emplace_back(k.str());
  auto documented = [](std::string line, const KeySpec& k) {
    line = fmt::format("{:<40} # {}", line, k.doc);
    if (!k.choices.empty()) line += fmt::format(" ({})", fmt::join(k.choices, " | "));
    return line;
  };
  // The keys of one table: the spec's (in declaration order), then any others. `as_written`
  // is the same table of `written`.
  auto body = [&](const std::string& sec, const toml::table* t, const toml::table* as_written) {
    std::string text;
    if (spec)
      for (const auto& k : spec->keys()) {
        auto [s, name] = split_key(k.key);
        if (s != sec) continue;
        const toml::node* node = t ? t->get(name) : nullptr;
        if (node && k.fallback && as_written && as_written->get(name) && !holds(*node, *k.fallback))
          text += fmt::format("# default experiment's value; the key's default: {} = {}\n", name,
                              format_value(*k.fallback));
        text += documented(node ? fmt::format("{} = {}", name, format_node(*node)) : fmt::format("# {} =", name), k) +
                (node ? "" : " (optional)") + "\n";
      }
    if (t)
      for (auto&& [name, node] : *t)
        if (!spec || !spec->find(sec + "." + std::string(name.str())))
          text += fmt::format("{} = {}\n", name.str(), format_node(node));
    return text;
  };
  auto append = [&](const std::string& block) {
    if (!block.empty()) out += (out.empty() ? "" : "\n") + block;
  };
  for (const auto& sec : sections) {
    const TableArraySpec* array_spec = spec ? spec->find_table_array(sec) : nullptr;
    const toml::node* node = table_->get(sec);
    const std::size_t n = table_count(node);
    if (n > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        std::string header = fmt::format("[[{}]]", sec);
        if (array_spec) header = fmt::format("{:<40} # {}: {}", header, i + 1, array_spec->doc);
        const toml::table* as_written =
            written ? section_table(*written->table_, KeyRef{sec, true, i + 1, ""}) : nullptr;
        append(header + "\n" + body(sec, node->as_array()->get(i)->as_table(), as_written));
      }
      continue;
    }
    if (array_spec && (!node || node->is_array())) {
      // None given: a commented-out template of one table.
      std::string block = fmt::format("{:<40} # {} (none given)\n", fmt::format("# [[{}]]", sec), array_spec->doc);
      for (const auto& k : spec->keys()) {
        auto [s, name] = split_key(k.key);
        if (s != sec) continue;
        const std::string line =
            k.fallback ? fmt::format("# {} = {}", name, format_value(*k.fallback)) : fmt::format("# {} =", name);
        block += documented(line, k) + (k.fallback || !k.optional ? "" : " (optional)") + "\n";
      }
      append(block);
      continue;
    }
    const toml::table* as_written = written ? (*written->table_)[sec].as_table() : nullptr;
    const std::string text = body(sec, node ? node->as_table() : nullptr, as_written);
    if (!text.empty()) append(fmt::format("[{}]\n", sec) + text);
  }
  return out;
}

std::string Config::shown(std::string_view key) {
  const auto first = key.find('.');
  const auto second = first == std::string_view::npos ? first : key.find('.', first + 1);
  if (second == std::string_view::npos) return std::string(key);
  const std::string_view index = key.substr(first + 1, second - first - 1);
  if (index.empty() || !std::all_of(index.begin(), index.end(), [](char c) { return std::isdigit(c) != 0; }))
    return std::string(key);
  return fmt::format("{}[{}].{}", key.substr(0, first), index, key.substr(second + 1));
}

}  // namespace strand
