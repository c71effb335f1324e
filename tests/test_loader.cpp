// The plugin loader through the real dlopen path: every built plugin loads, and every failure
// mode is explained.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <filesystem>

#include "strand/error.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/simulation.hpp"

using namespace strand;

TEST_SUITE("loader") {
  TEST_CASE("every built plugin loads, names itself, and its default config validates") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    const auto names = loader.available();
    REQUIRE_FALSE(names.empty());
    for (const auto& name : names) {
      CAPTURE(name);
      const PluginInfo info = loader.info(name);
      CHECK(info.name == name);
      CHECK_FALSE(info.summary.empty());
      LoadedModel model = loader.create(name);
      Config config = Config::from_string(info.default_toml, name + " default.toml");
      CHECK_NOTHROW(validated_spec(*model, config));
    }
  }

  TEST_CASE("an unknown model lists the available ones and suggests the nearest") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    CHECK_THROWS_WITH_AS(loader.create("curvatur2d"), doctest::Contains("did you mean 'curvature2d'?"), PluginError);
    CHECK_THROWS_WITH_AS(loader.create("nosuch"), doctest::Contains("available: "), PluginError);
  }

  TEST_CASE("a library without the entry point is refused") {
    CHECK_THROWS_WITH_AS(PluginLoader::open(STRAND_FIXTURE_DIR "/broken_no_entry.so", "broken_no_entry"),
                         doctest::Contains("has no entry point strand_plugin_entry"), PluginError);
  }

  TEST_CASE("a plugin built for another ABI version is refused") {
    const std::string why = fmt::format("was built for plugin ABI {}, but this strand uses ABI {}",
                                        STRAND_ABI_VERSION + 1, STRAND_ABI_VERSION);
    CHECK_THROWS_WITH_AS(PluginLoader::open(STRAND_FIXTURE_DIR "/broken_wrong_abi.so", "wrong_abi"),
                         doctest::Contains(why.c_str()), PluginError);
  }

  TEST_CASE("a plugin built against another interface hash is refused with one line naming both hashes") {
    // fixtures/wrong_interface.cpp: this ABI version, its descriptor's hash "0123456789abcdef".
    const std::string why = fmt::format(
        "plugin 'wrong_interface' was built against strand interface 0123456789abcdef, this kernel has {}: rebuild "
        "the plugin",
        STRAND_INTERFACE_HASH);
    CHECK_THROWS_WITH_AS(PluginLoader::open(STRAND_FIXTURE_DIR "/strand_wrong_interface.so", "wrong_interface"),
                         why.c_str(), PluginError);
  }

  TEST_CASE("the interface hash is the build's hash of the headers, 16 hex digits") {
    const std::string hash = STRAND_INTERFACE_HASH;
    CHECK(hash.size() == 16);
    CHECK(hash.find_first_not_of("0123456789abcdef") == std::string::npos);
  }

  TEST_CASE("a file that is not a shared library is refused before dlopen, with one line") {
    CHECK_THROWS_WITH_AS(PluginLoader::open(STRAND_TEST_DIR "/test_loader.cpp", "x"),
                         doctest::Contains("test_loader.cpp is not a loadable plugin: no ELF header"), PluginError);
  }

  TEST_CASE("a plugin whose descriptor names another model is refused") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    CHECK_THROWS_WITH_AS(PluginLoader::open(STRAND_PLUGIN_DIR "/strand_curvature2d.so", "kirchhoff"),
                         doctest::Contains("says it is the model 'curvature2d', not 'kirchhoff'"), PluginError);
  }

  TEST_CASE("a model name outside [a-z0-9_]+ is bad input before any path is formed") {
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    for (const std::string name : {"a/../../evil", "../strand_curvature2d", "Curvature2d", "", "a.b"}) {
      CAPTURE(name);
      CHECK_THROWS_WITH_AS(loader.create(name), doctest::Contains("is not a model name"), InputError);
    }
    // A 5000-character name is cut in the message and never reaches the file system.
    try {
      loader.info(std::string(5000, 'a'));
      FAIL("a 5000-character name was accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).size() < 200);
      CHECK(std::string(e.what()).find("(5000 characters)") != std::string::npos);
    }
  }

  TEST_CASE("a truncated plugin is refused with one line before dlopen (no SIGBUS), and the others still list") {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / "strand-loader-truncated";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path good = STRAND_PLUGIN_DIR "/strand_kirchhoff.so";
    fs::copy_file(STRAND_PLUGIN_DIR "/strand_curvature2d.so", dir / "strand_curvature2d.so");
    const auto size = fs::file_size(good);
    for (const double fraction : {0.0, 0.01, 0.1, 0.25, 0.5, 0.9, 0.999}) {
      CAPTURE(fraction);
      fs::copy_file(good, dir / "strand_kirchhoff.so", fs::copy_options::overwrite_existing);
      fs::resize_file(dir / "strand_kirchhoff.so", static_cast<std::uintmax_t>(fraction * static_cast<double>(size)));
      const PluginLoader loader({dir});
      CHECK_THROWS_WITH_AS(loader.info("kirchhoff"), doctest::Contains("is not a loadable plugin"), PluginError);
      CHECK(loader.info("curvature2d").name == "curvature2d");
    }
    fs::remove_all(dir);
  }
}
