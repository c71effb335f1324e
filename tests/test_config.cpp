// Config validation: types, ranges, unknown keys with suggestions, defaults, --set.
#include <doctest/doctest.h>

#include "strand/config.hpp"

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
}
