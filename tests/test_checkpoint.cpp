// The checkpoint codec and file: records read back as written, any misread (key, type, length,
// trailing records) refused; a real run's checkpoint damaged at any byte, or cut at any length,
// is an InputError of one line naming the file, never a silent misread or another exception.
#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "strand/error.hpp"
#include "strand/io/checkpoint_codec.hpp"
#include "strand/plugin/plugin.hpp"
#include "strand/run/simulation.hpp"

using namespace strand;

namespace {

struct Saved {
  std::string bytes;  // the file of the last checkpoint of the run
  Checkpoint last;
};

// A short run of a built plugin through the kernel API (as the runner does), with its checkpoints.
Saved run_with_checkpoints(const std::string& model_name, const std::vector<std::string>& sets) {
  const PluginLoader loader({STRAND_PLUGIN_DIR});
  LoadedModel model = loader.create(model_name);
  Config config = Config::from_string(loader.info(model_name).default_toml, model_name + " default.toml");
  for (const std::string& s : sets) config.set(s);
  validated_spec(*model, config);
  Simulation sim(*model, config);
  Saved saved;
  Observer observer;
  observer.checkpoint = [&](const Checkpoint& c) {
    saved.bytes = encode_checkpoint(model_name, c);
    saved.last = c;
  };
  REQUIRE(!sim.run(observer).blew_up);
  return saved;
}

// The offsets (or lengths) at which `damaged` decodes, or throws anything but an InputError of
// one line that names the file.
template <class Damage>
std::vector<std::size_t> misread(const std::string& bytes, std::size_t cases, Damage damage) {
  std::vector<std::size_t> wrong;
  for (std::size_t i = 0; i < cases; ++i) {
    std::string model;
    try {
      decode_checkpoint(damage(bytes, i), "run/checkpoint.bin", model);
      wrong.push_back(i);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find('\n') != std::string::npos || !what.starts_with("run/checkpoint.bin: ")) wrong.push_back(i);
    } catch (...) {
      wrong.push_back(i);
    }
  }
  return wrong;
}

void check_every_damage_refused(const std::string& bytes) {
  std::string model;
  REQUIRE_NOTHROW(decode_checkpoint(bytes, "run/checkpoint.bin", model));
  const auto flipped_low = [](std::string b, std::size_t i) { return b[i] ^= 0x01, b; };
  const auto flipped_all = [](std::string b, std::size_t i) { return b[i] ^= static_cast<char>(0xff), b; };
  const auto cut = [](const std::string& b, std::size_t length) { return b.substr(0, length); };
  CHECK(misread(bytes, bytes.size(), flipped_low) == std::vector<std::size_t>{});
  CHECK(misread(bytes, bytes.size(), flipped_all) == std::vector<std::size_t>{});
  CHECK(misread(bytes, bytes.size(), cut) == std::vector<std::size_t>{});
  CHECK(misread(bytes, 1, [](const std::string& b, std::size_t) { return b + '\0'; }) == std::vector<std::size_t>{});
}

std::string message_of(const auto& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST_SUITE("checkpoint") {
  TEST_CASE("records read back as written, each getter checking the key, the type and what is left") {
    const Eigen::ArrayXcd u_hat = Eigen::ArrayXcd::Constant(3, {1.0, -2.0});
    const Eigen::ArrayXd state = Eigen::ArrayXd::LinSpaced(4, 0.0, 1.0);
    CheckpointWriter level;
    level.put("u_hat", u_hat);
    CheckpointWriter w;
    w.put("t", 0.25);
    w.put("step", std::int64_t{-7});
    w.put("baseline", std::vector<double>{1.0, 2.0});
    w.put("state", state);
    w.put("scheme", "sbdf4");
    w.put_section("level", level.records());
    const std::string file = w.file();  // the reader views it: it must outlive the reader
    CheckpointReader r = CheckpointReader::from_file(file, "c.bin");
    CHECK(r.get_real("t") == 0.25);
    CHECK(r.get_integer("step") == -7);
    CHECK((r.get_reals("baseline") == Eigen::ArrayXd::LinSpaced(2, 1.0, 2.0)).all());
    CHECK((r.get_reals("state") == state).all());
    CHECK(r.get_text("scheme") == "sbdf4");
    CheckpointReader s = r.section("level");
    CHECK((s.get_complexes("u_hat") == u_hat).all());
    CHECK_NOTHROW(s.finish());
    CHECK(r.at_end());

    CheckpointReader again(w.records(), "c.bin");
    CHECK(message_of([&] { again.get_integer("t"); }) ==
          "c.bin: corrupt checkpoint: expected 't', an integer, found 't', a number");
    CHECK(message_of([&] { again.get_real("dt"); }) ==
          "c.bin: corrupt checkpoint: expected 'dt', a number, found 't', a number");
    again.get_real("t");
    CHECK(message_of([&] { again.finish(); }) == "c.bin: corrupt checkpoint: 'step' after the last record");
    CheckpointReader in_section(level.records(), "c.bin", "history/level");
    CHECK(message_of([&] { in_section.get_reals("u_hat"); }) ==
          "c.bin: corrupt checkpoint: expected 'history/level/u_hat', an array of numbers, found 'u_hat', an "
          "array of complex numbers");
    in_section.get_complexes("u_hat");
    CHECK(message_of([&] { in_section.get_real("v_hat"); }) ==
          "c.bin: corrupt checkpoint: 'history/level/v_hat' missing (the records end before it)");
  }

  TEST_CASE("a file that is not a checkpoint is refused as such, before anything else is read") {
    CHECK(message_of([] { CheckpointReader::from_file("[grid]\nN = 64\n", "config.toml"); }) ==
          "config.toml: not a strand checkpoint");
    CHECK(message_of([] { CheckpointReader::from_file("", "empty.bin"); }) == "empty.bin: not a strand checkpoint");
  }

  TEST_CASE("a curvature2d checkpoint (sbdf4 history) damaged at any byte or cut at any length is refused") {
    const Saved saved = run_with_checkpoints("curvature2d", {"grid.N=16", "time.t_end=0.002", "output.every=0.001"});
    CHECK(!saved.last.history.empty());
    check_every_damage_refused(saved.bytes);
  }

  TEST_CASE("an adaptive curvature2d checkpoint (controller state) damaged at any byte or cut is refused") {
    const Saved saved = run_with_checkpoints(
        "curvature2d", {"grid.N=16", "time.t_end=0.002", "output.every=0.001", "time.adaptive=true",
                        "time.scheme=\"ark324\"", "time.rtol=1e-7", "time.dt=1e-5"});
    CHECK(!saved.last.controller.empty());
    check_every_damage_refused(saved.bytes);
  }

  TEST_CASE("a vortex_sheet theta-L checkpoint (model state) damaged at any byte or cut is refused") {
    const Saved saved = run_with_checkpoints("vortex_sheet", {"model.formulation=theta-L", "grid.N=16", "time.dt=0.001",
                                                              "time.t_end=0.004", "output.every=0.002"});
    CHECK(!saved.last.model_state.empty());
    check_every_damage_refused(saved.bytes);
  }

  TEST_CASE("a restart whose model section is not what the model wrote is refused with one line") {
    const std::vector<std::string> sets{"model.formulation=theta-L", "grid.N=16", "time.dt=0.001", "time.t_end=0.004",
                                        "output.every=0.002"};
    Saved saved = run_with_checkpoints("vortex_sheet", sets);
    CheckpointWriter other;
    other.put("winding", std::int64_t{1});
    saved.last.model_state = other.records();
    saved.last.origin = "run/checkpoint.bin";
    const PluginLoader loader({STRAND_PLUGIN_DIR});
    LoadedModel model = loader.create("vortex_sheet");
    Config config = Config::from_string(loader.info("vortex_sheet").default_toml, "vortex_sheet default.toml");
    for (const std::string& s : sets) config.set(s);
    validated_spec(*model, config);
    Simulation sim(*model, config);
    CHECK(message_of([&] { sim.resume(saved.last); }) ==
          "run/checkpoint.bin: corrupt checkpoint: expected 'model/winding', a number, found 'winding', an integer");
  }
}
