// The simulation driver's contracts, on scripted models whose diagnostics are known functions
// of t: every closure column is checked, invariants' drift is reported and limited, a model's
// exception is a failure (not a blow-up), overlapping stiff blocks are refused at set-up,
// diagnostics rows and snapshots follow their own cadences, and adaptive steps follow a rate
// that jumps without a rejection at every step.
#include <doctest/doctest.h>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "strand/run/simulation.hpp"

using namespace strand;

namespace {

// One field u with u_t = 0; diagnostics are scripted functions of t.
class Scripted final : public Model {
 public:
  enum class Mode { closures, invariant, throws, overlap, event };
  explicit Scripted(Mode mode) : mode_(mode) {}
  void declare(ConfigSpec&) const override {}
  void configure(const Config&, const SpectralGrid& grid) override { n_ = grid.size(); }
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override {
    State u(layout_, n_);
    u.data.setConstant(1.0);
    return u;
  }
  void rhs(double t, const State&, State& dudt) override {
    if (mode_ == Mode::throws && t > 0.0205) throw std::logic_error("scripted: a bug in the model");
    dudt.data.setZero();
  }
  std::vector<StiffBlock> stiff_blocks() const override {
    const FieldId u = layout_->field("u"), v = layout_->field("v");
    if (mode_ == Mode::overlap) return {{{u, v}}, {{v}}};
    return {};
  }
  // Mode::event: the scripted physical end at t = 0.035 (reached by the step to 0.04).
  std::optional<StopEvent> event(double t, const State&) const override {
    if (mode_ != Mode::event || t < 0.035) return std::nullopt;
    return StopEvent{"scripted_end", fmt::format("the scripted end at t = {:g}", t)};
  }
  void declare_diagnostics(DiagnosticTable& table) override {
    if (mode_ == Mode::invariant || mode_ == Mode::event) {
      first_ = table.add({"mass", Role::invariant});
      second_ = table.add({"energy"});
    } else {
      first_ = table.add({"closure_1", Role::closure});
      second_ = table.add({"closure_2", Role::closure});
    }
  }
  void measure(double t, const State&, Measurement& m) override {
    if (mode_ == Mode::invariant || mode_ == Mode::event) {
      m.set(first_, 2.0 * (1.0 + 1e-3 * t));
      m.set(second_, t);
      return;
    }
    m.set(first_, 0.0);  // closure_1 never grows
    m.set(second_, t);   // closure_2 grows by t
  }
  std::vector<CurveGeometry> geometry(const State&) override { return {}; }

 private:
  Mode mode_;
  int n_ = 0;
  DiagnosticId first_, second_;
  std::shared_ptr<const StateLayout> layout_ = std::make_shared<StateLayout>(StateLayout{{"u", "v"}, {}});
};

// u_t = -g(t) u, u(0) = 1, with a rate that jumps from 1 to 50 near t = 0.3:
// g = 1 + 24.5 (1 + tanh((t - 0.3)/w)), so int_0^t g = t + 24.5 (t + w ln cosh((t - 0.3)/w) - w ln cosh(0.3/w)).
class JumpingRate final : public Model {
 public:
  void declare(ConfigSpec&) const override {}
  void configure(const Config&, const SpectralGrid& grid) override { n_ = grid.size(); }
  std::shared_ptr<const StateLayout> layout() const override { return layout_; }
  State initial_state() override {
    State u(layout_, n_);
    u.data.setConstant(1.0);
    return u;
  }
  static double g(double t) { return 1.0 + 24.5 * (1.0 + std::tanh((t - 0.3) / w)); }
  static double exact(double t) {
    auto log_cosh = [](double x) { return std::abs(x) + std::log1p(std::exp(-2.0 * std::abs(x))) - std::log(2.0); };
    return std::exp(-(t + 24.5 * (t + w * log_cosh((t - 0.3) / w) - w * log_cosh(0.3 / w))));
  }
  void rhs(double t, const State& u, State& dudt) override { dudt.data = -g(t) * u.data; }
  std::vector<StiffBlock> stiff_blocks() const override { return {}; }
  std::vector<CurveGeometry> geometry(const State&) override { return {}; }
  static constexpr double w = 0.01;

 private:
  int n_ = 0;
  std::shared_ptr<const StateLayout> layout_ = std::make_shared<StateLayout>(StateLayout{{"u"}, {}});
};

Config config(const std::string& extra = "") {
  return Config::from_string(
      "[grid]\nN = 16\n[time]\ndt = 0.01\nt_end = 0.1\nscheme = \"sbdf1\"\n[output]\nevery = 0.05\n"
      "diagnostics_every = 0.01\n[run]\nclosure_limit = 0.035\n" +
          extra,
      "scripted.toml");
}

struct Rows {
  std::vector<double> t;
  int snapshots = 0;
  std::vector<double> checkpoints;
};

RunResult run(Model& model, Config c, Rows* rows = nullptr) {
  validated_spec(model, c);
  Simulation sim(model, c);
  Observer obs;
  if (rows) {
    obs.diagnostics = [rows](double t, const State&, const std::vector<double>&) { rows->t.push_back(t); };
    obs.snapshot = [rows](double, const State&) { ++rows->snapshots; };
    obs.checkpoint = [rows](const Checkpoint& c) { rows->checkpoints.push_back(c.t); };
  }
  return sim.run(obs);
}

}  // namespace

TEST_SUITE("simulation") {
  TEST_CASE("every closure column is checked: the second one's growth stops the run and is named") {
    Scripted model(Scripted::Mode::closures);
    const RunResult r = run(model, config());
    CHECK(r.blew_up);
    CHECK_FALSE(r.failed);
    CHECK(r.message.find("closure_2 grew from 0 to 0.04") != std::string::npos);
    CHECK(r.t == doctest::Approx(0.03));
  }

  TEST_CASE("an invariant's drift is reported, and stops the run beyond run.invariant_limit") {
    Scripted model(Scripted::Mode::invariant);
    const RunResult free = run(model, config());
    REQUIRE_FALSE(free.blew_up);
    REQUIRE(free.invariant_drift.size() == 1);
    CHECK(free.invariant_drift[0].first == "mass");
    CHECK(free.invariant_drift[0].second == doctest::Approx(1e-4).epsilon(1e-6));  // 1e-3 t at t = 0.1
    const RunResult limited = run(model, config("invariant_limit = 5e-5\n"));
    CHECK(limited.blew_up);
    CHECK(limited.message.find("invariant mass drifted") != std::string::npos);
  }

  TEST_CASE("an exception in the model is a failure with its message, not a blow-up; the last good state is kept") {
    Scripted model(Scripted::Mode::throws);
    const RunResult r = run(model, config());
    CHECK(r.failed);
    CHECK_FALSE(r.blew_up);
    CHECK(r.message.find("scripted: a bug in the model") != std::string::npos);
    CHECK(r.t == doctest::Approx(0.03));  // the step from 0.03 evaluated rhs at t > 0.0205
    CHECK(r.last_good.all_finite());
  }

  TEST_CASE("overlapping stiff blocks are refused when the simulation is set up") {
    Scripted model(Scripted::Mode::overlap);
    Config c = config();
    validated_spec(model, c);
    CHECK_THROWS_WITH_AS(Simulation(model, c), doctest::Contains("both contain field 'v'"), std::logic_error);
  }

  TEST_CASE("diagnostics rows and snapshots follow their own cadences, both at the end") {
    Scripted model(Scripted::Mode::invariant);
    Rows rows;
    const RunResult r = run(model, config(), &rows);
    REQUIRE_FALSE(r.blew_up);
    REQUIRE(rows.t.size() == 11);  // 0, 0.01, ..., 0.1
    for (std::size_t i = 0; i < rows.t.size(); ++i) CHECK(rows.t[i] == doctest::Approx(0.01 * i));
    CHECK(rows.snapshots == 3);  // 0, 0.05, 0.1
  }

  TEST_CASE("a model's stop event ends the run with the state that reached it: a row, a snapshot, a checkpoint") {
    Scripted model(Scripted::Mode::event);
    Rows rows;
    const RunResult r = run(model, config(), &rows);
    REQUIRE(r.event);
    CHECK_FALSE(r.blew_up);
    CHECK_FALSE(r.failed);
    CHECK(r.event->name == "scripted_end");
    CHECK(r.message == "the scripted end at t = 0.04");
    CHECK(r.t == doctest::Approx(0.04));
    CHECK(r.steps == 4);
    REQUIRE(rows.t.size() == 5);  // 0, 0.01, ..., 0.04: the event's state is the last row
    CHECK(rows.t.back() == doctest::Approx(0.04));
    CHECK(rows.snapshots == 2);  // 0 and the event
    REQUIRE_FALSE(rows.checkpoints.empty());
    CHECK(rows.checkpoints.back() == doctest::Approx(0.04));
  }

  TEST_CASE("the accuracy error is the largest relative difference of the accuracy columns, by scale group") {
    const std::vector<Diagnostic> columns = {
        {"L", Role::accuracy}, {"kappa_max", Role::accuracy, "kappa"}, {"kappa_min", Role::info, "kappa"}, {"dt"}};
    const std::vector<double> reference = {2.0, 3.0, -5.0, 0.1}, row = {2.02, 3.1, 0.0, 0.2};
    // L: 0.02 / 2 = 0.01; kappa_max: 0.1 / max(|3|, |-5|) = 0.02; kappa_min and dt not compared.
    CHECK(accuracy_error(columns, row, reference) == doctest::Approx(0.02));
    CHECK(std::isnan(accuracy_error(columns, {2.0}, reference)));  // a short row
    CHECK(std::isnan(accuracy_error({{"dt"}}, {1.0}, {2.0})));     // nothing to compare
  }

  TEST_CASE("adaptive steps follow a rate that jumps 50-fold, with a few rejections, not one per step") {
    // Output every 0.1 shortens steps to land on it; a step so shortened must not bring back a
    // rejected size (which made every step after the jump a rejection and a retry).
    JumpingRate model;
    Config c = Config::from_string(
        "[grid]\nN = 16\n[time]\ndt = 0.01\nt_end = 1.0\nscheme = \"ark324\"\nadaptive = true\nrtol = 1e-6\n"
        "atol = 1e-300\n[output]\nevery = 0.1\n",
        "jump.toml");
    const RunResult r = run(model, c);
    REQUIRE_FALSE(r.blew_up);
    MESSAGE("accepted ", r.steps, ", rejected ", r.rejected_steps);
    CHECK(r.rejected_steps <= 5);
    // Each step's relative local error is below rtol and u decays, so the relative error at the
    // end is below steps x rtol.
    CHECK(std::abs(r.last_good.data[0] / JumpingRate::exact(1.0) - 1.0) < r.steps * 1e-6);
  }
}
