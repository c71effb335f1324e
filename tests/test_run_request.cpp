// The run request every front end shares (runner, sweep, scan-dt, Python): the source of the
// config, then the overrides in order, then validation against the kernel's and the model's keys.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>

#include "strand/error.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/run_request.hpp"

using namespace strand;
namespace fs = std::filesystem;

TEST_SUITE("run_request") {
  TEST_CASE("a request without a config resolves the model's default experiment, defaults filled in") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    const PluginInfo info = loader.info("curvature2d");
    LoadedModel model = loader.create("curvature2d");
    const RunRequest request(info);
    CHECK(request.model() == "curvature2d");
    CHECK(request.source() == "(default)");
    const ResolvedConfig run = request.resolve(*model);
    const Config written = Config::from_string(info.default_toml, "default.toml");
    CHECK(run.config.real("time.dt") == written.real("time.dt"));
    CHECK(run.config.source() == "curvature2d default.toml");
    // Every kernel key is declared and has its value, written or not.
    for (const auto& key : run.spec.keys())
      if (key.fallback) CHECK_MESSAGE(run.config.has(key.key), key.key);
    CHECK(run.spec.find("time.dt") != nullptr);
  }

  TEST_CASE("a file, then the overrides in the order given: the last one of a key wins") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    const PluginInfo info = loader.info("curvature2d");
    LoadedModel model = loader.create("curvature2d");
    const fs::path file = fs::temp_directory_path() / "strand-run-request.toml";
    std::ofstream(file) << info.default_toml;
    RunRequest request(info);
    request.file(file.string()).set(std::vector<std::string>{"time.dt=0.002", "grid.N=32"}).set("time.dt=0.003");
    CHECK(request.source() == file.string());
    const Config c = request.resolve(*model).config;
    CHECK(c.real("time.dt") == 0.003);
    CHECK(c.integer("grid.N") == 32);
    CHECK(c.source() == file.string());
    fs::remove(file);
  }

  TEST_CASE("a built config is its own source, and an empty file name keeps the default experiment") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    const PluginInfo info = loader.info("curvature2d");
    LoadedModel model = loader.create("curvature2d");
    const Config built = Config::from_string(info.default_toml, "config dict");
    RunRequest request(info);
    request.config(built).set("time.t_end=0.5");
    CHECK(request.source() == "config dict");
    CHECK(request.resolve(*model).config.real("time.t_end") == 0.5);
    CHECK(RunRequest(info).file("").source() == "(default)");
  }

  TEST_CASE("a bad override is an InputError naming its origin, a file's error its line, a missing file the file") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    const PluginInfo info = loader.info("curvature2d");
    LoadedModel model = loader.create("curvature2d");
    CHECK_THROWS_WITH_AS(RunRequest(info).set("time.dt=-1").resolve(*model),
                         "--set time.dt=-1: time.dt = -1: value must be > 0", InputError);
    CHECK_THROWS_WITH_AS(RunRequest(info).set("time.dt=-1", "--vary time.dt=-1,1").resolve(*model),
                         doctest::Contains("--vary time.dt=-1,1"), InputError);
    // A file's error names its line: the parsed config keeps its source lines.
    CHECK_THROWS_WITH_AS(RunRequest(info).file(STRAND_TEST_DIR "/bad_inputs/typo_key.toml").resolve(*model),
                         doctest::Contains("typo_key.toml:5: unknown key 'time.dtt'"), InputError);
    CHECK_THROWS_WITH_AS(RunRequest(info).file("no/such/config.toml").resolve(*model),
                         doctest::Contains("no/such/config.toml"), InputError);
  }
}
