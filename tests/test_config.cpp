// Config validation: types, ranges, unknown keys with suggestions, defaults, --set, and arrays
// of tables ([[filament]]).
#include <doctest/doctest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "strand/io/config.hpp"
#include "strand/io/curve_keys.hpp"
#include "strand/run/simulation.hpp"

using namespace strand;

namespace {
ConfigSpec spec() {
  ConfigSpec s;
  declare_kernel_keys(s);
  declare_curve_keys(s, 2);
  return s;
}
const char* good = R"toml([grid]
N = 64
[time]
dt = 0.01
t_end = 1.0
[curve]
x = "cos(2*pi*a)"
y = "sin(2*pi*a)"
)toml";

// A 3-D model with several curves: [[filament]] tables with a per-filament key of its own.
ConfigSpec filament_spec() {
  ConfigSpec s;
  declare_kernel_keys(s);
  declare_curve_keys(s, 3);
  s.add("filament.circulation", ValueType::real, 1.0, "circulation of the filament").greater_than(0.0);
  return s;
}
const char* two_filaments = R"toml([grid]
N = 64
[[filament]]
x = "cos(a)"
y = "sin(a)"
z = "0"
[[filament]]
x = "0.5*cos(a) + 3"
y = "0.5*sin(a)"
z = "0"
circulation = 2.5
shift = [0.0, 0.0, 0.0]
)toml";

// The message validate() throws ("(no error)" if none). By reference: a copy of a Config loses
// its source lines.
std::string error_of(Config& c, const ConfigSpec& s) {
  try {
    c.validate(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}
std::string error_of(Config&& c, const ConfigSpec& s) { return error_of(c, s); }
}  // namespace

TEST_SUITE("config") {
  TEST_CASE("defaults are filled in and the resolved TOML documents every key") {
    Config c = Config::from_string(good, "good.toml");
    const ConfigSpec s = spec();
    c.validate(s);
    CHECK(c.string("time.scheme") == "sbdf4");
    CHECK(c.real("output.every") == doctest::Approx(0.1));
    CHECK_FALSE(c.has("curve.shift"));
    const std::string out = c.to_toml(&s);
    CHECK(out.find("scheme = \"sbdf4\"") != std::string::npos);
    CHECK(out.find("# fixed time step") != std::string::npos);
    // The resolved TOML parses back to the same values.
    Config again = Config::from_string(out, "resolved.toml");
    again.validate(s);
    CHECK(again.integer("grid.N") == 64);
  }

  TEST_CASE("an unknown key names its line and the nearest valid key") {
    Config c = Config::from_string("[time]\ndtt = 0.1\n", "typo.toml");
    CHECK_THROWS_WITH_AS(c.validate(spec()), "typo.toml:2: unknown key 'time.dtt' (did you mean 'time.dt'?)",
                         InputError);
  }

  TEST_CASE("wrong types and out-of-range values are refused with file, line and key") {
    Config c = Config::from_string(std::string(good) + "[output]\nevery = \"often\"\n", "t.toml");
    CHECK_THROWS_WITH_AS(c.validate(spec()), "t.toml:10: output.every = \"often\": must be a number", InputError);
    Config d = Config::from_string("[time]\ndt = -1.0\n[curve]\nx = \"a\"\ny = \"a\"\n", "d.toml");
    CHECK_THROWS_WITH_AS(d.validate(spec()), "d.toml:2: time.dt = -1.0: value must be > 0", InputError);
  }

  TEST_CASE("an integer beyond 2^53 where a number is read is the nearest double, not an exception") {
    // (fuzz_config: toml++ gives no double for such an integer, and the reader threw
    // std::bad_optional_access out of validate)
    Config c = Config::from_string(std::string(good) + "[output]\nevery = 9007199254740993\n", "big.toml");
    c.set("curve.shift=[62283185307179586, 0]");
    CHECK_NOTHROW(c.validate(spec()));
    CHECK(c.real("output.every") == 9007199254740992.0);
    CHECK(c.reals("curve.shift") == std::vector<double>{62283185307179586.0, 0.0});
  }

  TEST_CASE("strings with a newline, a tab, a quote and a control character survive the resolved TOML") {
    // (fuzz_config: a newline was written raw and the resolved TOML did not parse back)
    Config c = Config::from_string(std::string(good) + "[filter]\nkind = \"a\\nb\\t\\\"c\\u0001\\u007F\"\n", "s.toml");
    const std::string text = c.to_toml();
    const Config again = Config::from_string(text, "resolved.toml");
    CHECK(again.string("filter.kind") == "a\nb\t\"c\x01\x7f");
    CHECK(again.to_toml() == text);
  }

  TEST_CASE("--set overrides with TOML values, and a bare word is a string") {
    Config c = Config::from_string(good, "good.toml");
    c.set("time.dt=0.5");
    c.set("time.scheme=cnlf");
    c.set("grid.N = 32");
    c.validate(spec());
    CHECK(c.real("time.dt") == 0.5);
    CHECK(c.string("time.scheme") == "cnlf");
    CHECK(c.integer("grid.N") == 32);
    CHECK_THROWS_AS(c.set("nodot=1"), InputError);
  }

  TEST_CASE("edit distance suggestions") {
    CHECK(edit_distance("kitten", "sitting") == 3);
    CHECK(nearest("curvatur2d", {"curvature2d", "curvature3d", "kirchhoff"}) == "curvature2d");
  }

  TEST_CASE("kernel keys grid.period and output.diagnostics_every may be absent and must be > 0") {
    Config c = Config::from_string(good, "good.toml");
    c.validate(spec());
    CHECK_FALSE(c.has("grid.period"));
    CHECK_FALSE(c.has("output.diagnostics_every"));
    Config d = Config::from_string(std::string(good) + "[output]\ndiagnostics_every = 0.0\n", "d.toml");
    CHECK(error_of(d, spec()) == "d.toml:10: output.diagnostics_every = 0.0: value must be > 0");
    Config p = Config::from_string(good, "p.toml");
    p.set("grid.period=6.5");
    p.validate(spec());
    CHECK(p.real("grid.period") == 6.5);
  }

  TEST_CASE("each [[filament]] table is validated, gets its own defaults and is addressed as filament.N.key") {
    Config c = Config::from_string(two_filaments, "two.toml");
    c.validate(filament_spec());
    CHECK(c.count("filament") == 2);
    CHECK(c.count("curve") == 0);
    CHECK(c.count("nosuch") == 0);
    CHECK(c.string("filament.1.x") == "cos(a)");
    CHECK(c.string("filament.2.x") == "0.5*cos(a) + 3");
    CHECK(c.string("filament[2].y") == "0.5*sin(a)");  // the message form is accepted too
    CHECK(c.real("filament.1.circulation") == 1.0);    // the default, per table
    CHECK(c.real("filament.2.circulation") == 2.5);
    CHECK_FALSE(c.has("filament.1.shift"));  // may be absent
    CHECK(c.reals("filament.2.shift") == std::vector<double>{0.0, 0.0, 0.0});
    CHECK_FALSE(c.has("filament.3.x"));
    CHECK_FALSE(c.has("filament.x"));  // a table's key needs its index
    CHECK_FALSE(c.has("curve.x"));
    // Locations: a key's own line; a default's table header.
    CHECK(c.where("filament.2.x") == "two.toml:8");
    CHECK(c.where("filament.1.circulation") == "two.toml:3");
    CHECK(c.where("filament.2.circulation") == "two.toml:11");
    CHECK_THROWS_WITH_AS(c.fail("filament.2.circulation", "too strong"),
                         "two.toml:11: filament[2].circulation = 2.5: too strong", InputError);
    CHECK_THROWS_WITH_AS(c.integer("filament.2.x"),
                         "two.toml:8: filament[2].x = \"0.5*cos(a) + 3\": must be an integer", InputError);
    // The plain keys still work next to the tables.
    CHECK(c.integer("grid.N") == 64);
    CHECK(c.string("time.scheme") == "sbdf4");
  }

  TEST_CASE("an unknown key or a wrong type in a table names the table by its 1-based index and its line") {
    const ConfigSpec s = filament_spec();
    Config unknown = Config::from_string(std::string(two_filaments) + "shfit = [1.0, 0.0, 0.0]\n", "u.toml");
    CHECK(error_of(unknown, s) == "u.toml:13: unknown key 'filament[2].shfit' (did you mean 'filament[2].shift'?)");
    Config far = Config::from_string(std::string(two_filaments) + "radius = 1.0\n", "r.toml");
    CHECK(error_of(far, s).rfind("r.toml:13: unknown key 'filament[2].radius'", 0) == 0);
    Config type = Config::from_string(
        "[[filament]]\nx = \"cos(a)\"\ny = \"sin(a)\"\nz = \"0\"\n[[filament]]\nx = 3\ny = \"a\"\nz = \"0\"\n",
        "t.toml");
    CHECK(error_of(type, s) == "t.toml:6: filament[2].x = 3: must be a string");
    Config range = Config::from_string(std::string(two_filaments), "g.toml");
    range.set("filament.2.circulation=-1.0");
    CHECK(error_of(range, s) == "--set filament.2.circulation=-1.0: filament[2].circulation = -1.0: value must be > 0");
    Config shift = Config::from_string(std::string(two_filaments), "h.toml");
    shift.set("filament.1.shift=[1.0]");
    CHECK(error_of(shift, s) == "--set filament.1.shift=[1.0]: filament[1].shift = [1.0]: array length must be >= 3");
  }

  TEST_CASE("a required key missing from one table names that table") {
    Config c = Config::from_string(
        "[[filament]]\nx = \"cos(a)\"\ny = \"sin(a)\"\nz = \"0\"\n[[filament]]\nx = \"a\"\nz = \"0\"\n", "m.toml");
    CHECK(error_of(c, filament_spec()) ==
          "m.toml:5: missing required key 'filament[2].y' (y(a) of the initial curve, a formula in a over [0, period) "
          "(pi available))");
  }

  TEST_CASE("a [[filament]] table gives its curve by formulas or by points, not both") {
    Config points = Config::from_string(
        "[[filament]]\nx = \"cos(a)\"\ny = \"sin(a)\"\nz = \"0\"\n[[filament]]\n"
        "points = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0]\n",
        "p.toml");
    CHECK(error_of(points, filament_spec()) == "(no error)");
    Config both = Config::from_string(
        "[[filament]]\nx = \"cos(a)\"\ny = \"sin(a)\"\nz = \"0\"\n[[filament]]\nz = \"0\"\n"
        "points = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0, 0.0]\n",
        "b.toml");
    CHECK(
        error_of(both, filament_spec()) ==
        "b.toml:6: filament[2].z and filament[2].points both given; give the curve's formulas, its points or its file");
  }

  TEST_CASE("the number of tables is checked against the declared bounds") {
    ConfigSpec two = filament_spec();
    two.add_table_array("filament", "one vortex filament per table").exactly(2);
    CHECK(two.find_table_array("filament")->min_count == 2);
    Config ok = Config::from_string(two_filaments, "ok.toml");
    ok.validate(two);
    Config three = Config::from_string(std::string(two_filaments) + "[[filament]]\nx = \"a\"\ny = \"a\"\nz = \"a\"\n",
                                       "three.toml");
    CHECK(error_of(three, two) ==
          "three.toml:13: 3 [[filament]] tables given, expected exactly 2 (one vortex filament per table)");
    ConfigSpec some = filament_spec();
    some.add_table_array("filament", "one curve per table").at_least(1);
    Config none = Config::from_string("[grid]\nN = 64\n", "none.toml");
    CHECK(error_of(none, some) == "none.toml: 0 [[filament]] tables given, expected at least 1 (one curve per table)");
    ConfigSpec range = filament_spec();
    range.add_table_array("filament", "one curve per table").at_least(1).at_most(1);
    CHECK(error_of(Config::from_string(two_filaments, "r.toml"), range) ==
          "r.toml:7: 2 [[filament]] tables given, expected exactly 1 (one curve per table)");
  }

  TEST_CASE("a table array written as one [table], or one table written as [[table]], says which form to use") {
    const ConfigSpec s = filament_spec();
    Config single = Config::from_string("[grid]\nN = 64\n[filament]\nx = \"a\"\n", "s.toml");
    CHECK(error_of(single, s) == "s.toml:3: [filament] is an array of tables: write each table as [[filament]]");
    Config array = Config::from_string("[[curve]]\nx = \"cos(a)\"\ny = \"sin(a)\"\n", "a.toml");
    CHECK(error_of(array, spec()) ==
          "a.toml:1: [[curve]] is a single table, not an array of tables: write it once, as [curve]");
    Config value = Config::from_string("filament = 3\n", "v.toml");
    CHECK(error_of(value, s) == "v.toml:1: 'filament' must be written as [[filament]] tables");
    Config typo = Config::from_string("[[filamnet]]\nx = \"a\"\n", "typo.toml");
    CHECK(error_of(typo, s).rfind("typo.toml:1: unknown section [[filamnet]] (did you mean [[filament]]?); valid "
                                  "sections: grid, time, output, run, filter, curve, [[filament]]",
                                  0) == 0);
    // A plain key set on the array is refused.
    Config set = Config::from_string(two_filaments, "set.toml");
    CHECK_THROWS_WITH_AS(set.set("filament.x=\"a\""),
                         "--set 'filament.x=\"a\"': [[filament]] is an array of tables; name one, e.g. filament.1.x",
                         InputError);
  }

  TEST_CASE("--set overrides a key of an existing table, is located as --set, and cannot add tables") {
    Config c = Config::from_string(two_filaments, "two.toml");
    c.set("filament.2.x=\"cos(a)\"");
    c.set("filament.1.circulation=3");
    c.validate(filament_spec());
    CHECK(c.string("filament.2.x") == "cos(a)");
    CHECK(c.string("filament.1.x") == "cos(a)");
    CHECK(c.real("filament.1.circulation") == 3.0);
    CHECK(c.where("filament.2.x") == "--set filament.2.x=\"cos(a)\"");
    CHECK(c.where("filament[2].x") == "--set filament.2.x=\"cos(a)\"");
    CHECK(c.where("filament.1.x") == "two.toml:4");
    CHECK_THROWS_WITH_AS(c.set("filament.3.x=\"a\""),
                         "--set filament.3.x=\"a\": there are only 2 [[filament]] tables (--set cannot add tables)",
                         InputError);
    CHECK_THROWS_WITH_AS(c.set("filament.0.x=a"), "--set filament.0.x=a: [[filament]] tables are numbered from 1",
                         InputError);
    Config plain = Config::from_string(good, "good.toml");
    CHECK_THROWS_WITH_AS(plain.set("filament.1.x=a"),
                         "--set filament.1.x=a: there are no [[filament]] tables (--set cannot add tables)",
                         InputError);
  }

  TEST_CASE("to_toml writes each table as a [[filament]] block that parses back to the same values") {
    const ConfigSpec s = filament_spec();
    Config c = Config::from_string(two_filaments, "two.toml");
    c.set("filament.2.y=\"0.5*sin(a) + \\\"quoted\\\"\"");
    c.validate(s);
    const std::string out = c.to_toml(&s);
    CAPTURE(out);
    std::size_t blocks = 0;
    for (std::size_t at = out.find("\n[[filament]]"); at != std::string::npos; at = out.find("\n[[filament]]", at + 1))
      ++blocks;
    CHECK(blocks == 2);
    CHECK(out.find("# circulation of the filament") != std::string::npos);
    CHECK(out.find("one initial curve per [[filament]] table") != std::string::npos);
    Config again = Config::from_string(out, "resolved.toml");
    again.validate(s);
    REQUIRE(again.count("filament") == 2);
    for (const char* key : {"filament.1.x", "filament.1.y", "filament.1.z", "filament.2.x", "filament.2.y"})
      CHECK(again.string(key) == c.string(key));
    CHECK(again.string("filament.2.y") == "0.5*sin(a) + \"quoted\"");
    CHECK(again.real("filament.1.circulation") == 1.0);
    CHECK(again.real("filament.2.circulation") == 2.5);
    CHECK_FALSE(again.has("filament.1.shift"));
    CHECK(again.reals("filament.2.shift") == c.reals("filament.2.shift"));
    CHECK(again.integer("grid.N") == 64);
    CHECK(again.to_toml(&s) == out);
    // Without a spec too.
    Config bare = Config::from_string(c.to_toml(), "bare.toml");
    CHECK(bare.count("filament") == 2);
    CHECK(bare.string("filament.2.x") == "0.5*cos(a) + 3");
    // A [curve] config shows the table array as a commented-out template, and still parses back.
    Config one = Config::from_string(good, "good.toml");
    const ConfigSpec s2 = spec();
    one.validate(s2);
    const std::string one_out = one.to_toml(&s2);
    CHECK(one_out.find("# [[filament]]") != std::string::npos);
    Config one_again = Config::from_string(one_out, "one.toml");
    one_again.validate(s2);
    CHECK(one_again.count("filament") == 0);
    CHECK(one_again.string("curve.x") == "cos(2*pi*a)");
  }

  TEST_CASE("exactly one form of the initial curves: [curve] or [[filament]]") {
    const ConfigSpec s = filament_spec();
    // [[filament]] alone: curve.x is not required.
    Config tables = Config::from_string(two_filaments, "two.toml");
    tables.validate(s);
    require_curves(tables, 3);
    // Neither form.
    CHECK(error_of(Config::from_string("[grid]\nN = 64\n", "n.toml"), s) ==
          "n.toml: give the initial curve as [curve] (x, y, z, points or file) or as one or more [[filament]] tables");
    CHECK(error_of(Config::from_string("[grid]\nN = 64\n", "n.toml"), spec()) ==
          "n.toml: give the initial curve as [curve] (x, y, points or file) or as one or more [[filament]] tables");
    // Both forms.
    Config both = Config::from_string(std::string("[curve]\nx = \"cos(a)\"\n") + two_filaments, "b.toml");
    CHECK(error_of(both, s) == "b.toml:2: [curve] and [[filament]] both given; use one form");
    // An incomplete [curve], or an empty [curve] section, asks for its formula as before.
    CHECK(error_of(Config::from_string("[curve]\nx = \"a\"\nz = \"0\"\n", "y.toml"), s) ==
          "y.toml: missing required key 'curve.y' (y(a) of the initial curve, a formula in a over [0, period) (pi "
          "available))");
    CHECK(error_of(Config::from_string("[curve]\n", "e.toml"), spec())
              .rfind("e.toml: missing required key 'curve.x'", 0) == 0);
    // [curve] holding only its defaults next to [[filament]] is fine (the resolved config has curve.period).
    Config period = Config::from_string(std::string("[curve]\nperiod = 1.0\n") + two_filaments, "p.toml");
    period.validate(s);
    CHECK(period.count("filament") == 2);
    CHECK(tables.written("filament"));
    CHECK_FALSE(tables.written("curve"));  // only defaults
    CHECK_FALSE(tables.written("time"));
  }

  TEST_CASE("set_default gives a config that omits the key the model's default, and refuses an undeclared key") {
    ConfigSpec s = spec();
    s.set_default("time.scheme", std::string("ars222"));
    Config omitted = Config::from_string(good, "good.toml");
    omitted.validate(s);
    CHECK(omitted.string("time.scheme") == "ars222");
    Config written = Config::from_string(good, "good.toml");
    written.set("time.scheme=cnlf");
    written.validate(s);
    CHECK(written.string("time.scheme") == "cnlf");
    CHECK_THROWS_AS(s.set_default("time.schema", std::string("ars222")), std::logic_error);
    CHECK_THROWS_AS(s.set_default("time.scheme", 2.0), std::logic_error);                   // not a string
    CHECK_THROWS_AS(s.set_default("time.scheme", std::string("sbdf5")), std::logic_error);  // not a choice
  }

  TEST_CASE("to_toml with the config as written marks only the keys it sets away from their default") {
    const std::string text = std::string(good) + "[filter]\nkind = \"none\"\n";  // filter.kind: its default
    const Config as_written = Config::from_string(text, "good.toml");
    Config resolved = as_written;
    const ConfigSpec s = spec();
    resolved.validate(s);
    const std::string toml = resolved.to_toml(&s, &as_written);
    CAPTURE(toml);
    CHECK(toml.find("# default experiment's value; the key's default: N = 128\nN = 64") != std::string::npos);
    CHECK(toml.find("# default experiment's value; the key's default: dt = 0.001\ndt = 0.01") != std::string::npos);
    CHECK(toml.find("default: t_end") == std::string::npos);   // written, but equal to the default (1.0)
    CHECK(toml.find("default: kind") == std::string::npos);    // likewise
    CHECK(toml.find("default: scheme") == std::string::npos);  // not written
    const std::string plain = resolved.to_toml(&s);
    CHECK(std::count(toml.begin(), toml.end(), '\n') == std::count(plain.begin(), plain.end(), '\n') + 2);
    Config back = Config::from_string(toml, "printed.toml");
    back.validate(s);
    CHECK(back.to_toml(&s) == plain);
  }
}
