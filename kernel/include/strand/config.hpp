// Typed, validated configuration. Every key a run reads is declared in a ConfigSpec with its
// type, default, meaning and allowed range; a Config (parsed TOML) is validated against it:
// unknown keys (with the nearest valid key suggested), wrong types, out-of-range values and
// missing required keys are InputErrors naming the file, line and key.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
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

  KeySpec& greater_than(double v) { return min = v, min_exclusive = true, *this; }
  KeySpec& at_least(double v) { return min = v, min_exclusive = false, *this; }
  KeySpec& at_most(double v) { return max = v, *this; }
  KeySpec& one_of(std::vector<std::string> c) { return choices = std::move(c), *this; }
  KeySpec& may_be_absent() { return optional = true, *this; }
};

class STRAND_API ConfigSpec {
 public:
  // Declares or re-declares a key (a later declaration replaces the earlier one, which lets
  // a model change a kernel key's default or doc). Chain the KeySpec setters for ranges:
  //   spec.add("time.dt", ValueType::real, 1e-3, "fixed time step").greater_than(0);
  // A key without a fallback is required unless marked may_be_absent().
  KeySpec& add(std::string key, ValueType type, std::optional<Value> fallback, std::string doc);
  const KeySpec* find(std::string_view key) const;
  const std::vector<KeySpec>& keys() const { return keys_; }
  std::vector<std::string> sections() const;

 private:
  std::vector<KeySpec> keys_;
};

class STRAND_API Config {
 public:
  Config();
  ~Config();
  Config(const Config&);
  Config& operator=(const Config&);

  static Config from_file(const std::string& path);
  static Config from_string(std::string_view text, std::string source_name);

  // "section.key=value", value in TOML syntax (a bare word is taken as a string).
  void set(std::string_view assignment);
  // Checks against the spec and fills in defaults. Throws InputError.
  void validate(const ConfigSpec& spec);

  bool has(std::string_view key) const;
  long long integer(std::string_view key) const;
  double real(std::string_view key) const;
  std::string string(std::string_view key) const;
  bool boolean(std::string_view key) const;
  std::vector<double> reals(std::string_view key) const;

  // "file:line" of a key, or the file name when the key came from a default.
  std::string where(std::string_view key) const;
  // Throws InputError "<file>:<line>: <key> = <value>: <message>".
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;
  const std::string& source() const { return source_; }

  // The resolved configuration as TOML; with a spec, every key carries its doc as a comment.
  std::string to_toml(const ConfigSpec* spec = nullptr) const;

 private:
  std::string where_line(std::size_t line) const;
  std::unique_ptr<toml::table> table_;
  std::string source_;
  std::map<std::string, std::string> overrides_;  // key -> the --set assignment that gave it
};

// Levenshtein distance, for "did you mean" suggestions.
STRAND_API std::size_t edit_distance(std::string_view a, std::string_view b);
// The nearest option, or "" when none is within a few edits.
STRAND_API std::string nearest(std::string_view word, const std::vector<std::string>& options);
// " (did you mean <open>x<close>?)" or "".
STRAND_API std::string did_you_mean(std::string_view word, const std::vector<std::string>& options,
                                    std::string_view open, std::string_view close);

// The kernel's own keys: [grid] N; [time] dt, t_end, scheme; [output] every;
// [run] blow-up limits. Models add theirs.
STRAND_API void declare_kernel_keys(ConfigSpec& spec);
// The 2-D/3-D initial-curve keys [curve] x, y (z), period, shift.
STRAND_API void declare_curve_keys(ConfigSpec& spec, int dimension);

}  // namespace strand
