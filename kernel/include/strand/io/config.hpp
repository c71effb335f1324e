// Typed, validated configuration. Every key a run reads is declared in a ConfigSpec with its
// type, default, meaning and allowed range; a Config (parsed TOML) is validated against it:
// unknown keys (with the nearest valid key suggested), wrong types, out-of-range values and
// missing required keys are InputErrors naming the file, line and key.
//
// Arrays of tables. A section may be declared an array of tables, written [[section]] once per
// element (a model with several curves reads one [[filament]] table per curve):
//   spec.add_table_array("filament", "one initial curve per table").at_least(1);
//   spec.add("filament.x", ValueType::string, std::nullopt, "x(a) of the curve");
// Keys declared under such a section apply to every element: validate() checks each element's
// keys (type, range, choices), fills in defaults per element and requires, per element, every
// key without a default that is not may_be_absent. In messages an element key is written
// "filament[2].x" (1-based); in the accessors and --set it is addressed "filament.2.x" (the
// form "filament[2].x" is accepted too). Config::count("filament") gives the number of tables.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "strand/api.hpp"
#include "strand/error.hpp"

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace strand {

enum class ValueType { integer, real, string, boolean, real_array };
using Value = std::variant<long long, double, std::string, bool, std::vector<double>>;

struct STRAND_API KeySpec {
  std::string key;  // "section.name"
  ValueType type = ValueType::real;
  std::optional<Value> fallback;  // absent: required, unless optional is set
  std::string doc;
  std::optional<double> min, max;  // inclusive bounds (numbers; array length for arrays)
  bool min_exclusive = false;
  std::vector<std::string> choices;  // allowed strings
  bool optional = false;             // may be absent with no default (e.g. curve.shift)
  // A string that names a file: validate() makes it absolute, relative to the folder of the
  // config file that has it (the working folder for --set or a config built by a program), so
  // the resolved config (an output folder's config.toml) names the same file.
  bool file = false;

  KeySpec& greater_than(double v) { return min = v, min_exclusive = true, *this; }
  KeySpec& at_least(double v) { return min = v, min_exclusive = false, *this; }
  KeySpec& at_most(double v) { return max = v, *this; }
  KeySpec& one_of(std::vector<std::string> c) { return choices = std::move(c), *this; }
  KeySpec& may_be_absent() { return optional = true, *this; }
  KeySpec& file_path() { return file = true, *this; }
};

// A section declared as an array of tables, with the number of tables it may have.
struct STRAND_API TableArraySpec {
  std::string name;  // "filament"
  std::string doc;
  std::size_t min_count = 0;             // 0: the array may be absent
  std::optional<std::size_t> max_count;  // absent: no limit

  TableArraySpec& at_least(std::size_t n) { return min_count = n, *this; }
  TableArraySpec& at_most(std::size_t n) { return max_count = n, *this; }
  TableArraySpec& exactly(std::size_t n) { return min_count = n, max_count = n, *this; }
};

class Config;

class STRAND_API ConfigSpec {
 public:
  // Declares or re-declares a key (a later declaration replaces the earlier one, which lets
  // a model change a kernel key's default or doc). Chain the KeySpec setters for ranges:
  //   spec.add("time.dt", ValueType::real, 1e-3, "fixed time step").greater_than(0);
  // A key without a fallback is required unless marked may_be_absent().
  KeySpec& add(std::string key, ValueType type, std::optional<Value> fallback, std::string doc);
  // A model's own default for a key declared before (a kernel key, say), what a config that
  // omits the key gets: spec.set_default("time.scheme", std::string("ars222")). Throws
  // std::logic_error (a bug in the model) when the key is not declared, or the value is not of
  // the key's type or not one of its choices.
  KeySpec& set_default(std::string_view key, Value value);
  const KeySpec* find(std::string_view key) const;
  const std::vector<KeySpec>& keys() const { return keys_; }
  // Every section with a declared key, and every declared table array, in declaration order.
  std::vector<std::string> sections() const;

  // Declares (or re-declares, resetting its counts) section `name` as an array of tables
  // [[name]]; keys "name.key" declared with add() then apply to every table. Chain
  // at_least / at_most / exactly for the number of tables allowed (default: any, even none).
  TableArraySpec& add_table_array(std::string name, std::string doc);
  const TableArraySpec* find_table_array(std::string_view name) const;
  const std::vector<TableArraySpec>& table_arrays() const { return table_arrays_; }

  // A check of the whole config that validate() runs last, after the keys are checked and the
  // defaults filled in (e.g. "exactly one of two forms is given"). Adding a check under a name
  // already used replaces it, so declaring the same keys twice does not run a check twice.
  using Check = std::function<void(const Config&)>;
  void add_check(std::string name, Check check);
  const std::vector<std::pair<std::string, Check>>& checks() const { return checks_; }

 private:
  std::vector<KeySpec> keys_;
  std::vector<TableArraySpec> table_arrays_;
  std::vector<std::pair<std::string, Check>> checks_;
};

class STRAND_API Config {
 public:
  Config();
  ~Config();
  // A copy loses the source lines (toml++ does not copy them): where() of a copy names only the
  // file. A move keeps them.
  Config(const Config&);
  Config& operator=(const Config&);
  Config(Config&&) noexcept;
  Config& operator=(Config&&) noexcept;

  static Config from_file(const std::string& path);
  static Config from_string(std::string_view text, std::string source_name);
  // A config built by a program (the Python module's dict): its keys have no lines, so messages
  // name only source_name ("config dict: time.dt = -1.0: value must be > 0").
  static Config from_table(const toml::table& table, std::string source_name);

  // "section.key=value", value in TOML syntax (a bare word is taken as a string);
  // "section.N.key=value" sets a key of the N-th (1-based) [[section]] table, which must exist:
  // --set cannot add tables ("--set filament.3.x=...: there are only 2 [[filament]] tables").
  // `origin` is what where() names for the key afterwards (default "--set <assignment>"; a
  // sweep names its --vary option).
  void set(std::string_view assignment, std::string_view origin = {});
  // Checks against the spec, fills in defaults (per table of a table array) and runs the
  // spec's checks. Throws InputError.
  void validate(const ConfigSpec& spec);

  // Every accessor takes "section.key" or, for a key of the N-th [[section]] table,
  // "section.N.key" (N from 1).
  bool has(std::string_view key) const;
  // The number of [[section]] tables; 0 when the section is absent or not an array of tables.
  std::size_t count(std::string_view section) const;
  // Whether the config text itself has the section (a [section] header, [[section]] tables or
  // a key in it), as opposed to a section made only by defaults or --set.
  bool written(std::string_view section) const;
  long long integer(std::string_view key) const;
  double real(std::string_view key) const;
  std::string string(std::string_view key) const;
  bool boolean(std::string_view key) const;
  std::vector<double> reals(std::string_view key) const;

  // "file:line" of a key, set()'s origin ("--set <assignment>") when set() gave it, or, when the key came from a
  // default, the file name ("file:line" of its [[section]] header for a table's key).
  std::string where(std::string_view key) const;
  // A key as messages show it: "filament.2.x" -> "filament[2].x"; other keys unchanged.
  static std::string shown(std::string_view key);
  // Throws InputError "<file>:<line>: <key> = <value>: <message>" (a table's key is written
  // "filament[2].x").
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  const std::string& source() const { return source_; }

  // The resolved configuration as TOML; with a spec, every key carries its doc as a comment.
  // Each table of a table array is a [[section]] block; a declared table array with no tables
  // is shown as a commented-out template. The text parses back to the same values.
  // With `written`, this config as written before validate() filled in the defaults (the
  // default experiment, for --print-config), a key it sets to a value other than the key's
  // default is preceded by the line "# default experiment's value; the key's default: k = v".
  std::string to_toml(const ConfigSpec* spec = nullptr, const Config* written = nullptr) const;

 private:
  std::string where_line(std::size_t line) const;
  std::unique_ptr<toml::table> table_;
  std::string source_;
  std::map<std::string, std::string> overrides_;  // key -> the option that gave it ("--set k=v")
};

// Levenshtein distance, for "did you mean" suggestions.
STRAND_API std::size_t edit_distance(std::string_view a, std::string_view b);
// The nearest option, or "" when none is within a few edits.
STRAND_API std::string nearest(std::string_view word, const std::vector<std::string>& options);
// " (did you mean <open>x<close>?)" or "".
STRAND_API std::string did_you_mean(std::string_view word, const std::vector<std::string>& options,
                                    std::string_view open, std::string_view close);
// A value as an error message shows it: cut to its first 200 characters, with its length, when
// longer (a 10 MB formula is not echoed whole).
STRAND_API std::string shortened(std::string_view text);
// Input files (a config, a curve's points) are regular files of at most 64 MiB, checked before
// reading (a folder, /dev/zero or a 10 GB file is refused at once): why `path` is not one, or
// nothing.
inline constexpr std::uintmax_t max_input_bytes = std::uintmax_t{64} << 20;
STRAND_API std::optional<std::string> not_an_input_file(const std::string& path);

}  // namespace strand
