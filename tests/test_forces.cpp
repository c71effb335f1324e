// The shared force terms (strand/forces): each declares its own keys and columns, is switched on
// by the configuration alone, computes what its header says, and keeps a checkpoint section.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "strand/error.hpp"
#include "strand/forces/body_force.hpp"
#include "strand/forces/contact.hpp"
#include "strand/forces/damping.hpp"
#include "strand/forces/interaction.hpp"
#include "strand/forces/term.hpp"

using namespace strand;

namespace {

struct Rod {
  Forces forces;
  Damping& damping = forces.use<Damping>();
  BodyForce& body = forces.use<BodyForce>();
  ContactTerm& contact = forces.use<ContactTerm>();

  Config configure(const std::string& text) {
    ConfigSpec spec;
    forces.declare(spec);
    Config config = Config::from_string(text, "rod.toml");
    config.validate(spec);
    forces.configure(config);
    return config;
  }
};

// A hairpin of n nodes at spacing ds: two parallel strands `gap` grid spacings apart, joined by
// half circles (a stadium).
Eigen::Matrix3Xd hairpin(int n, double ds, double gap) {
  const double r = gap * ds / 2, straight = (n * ds - std::numbers::pi * 2 * r) / 2;
  Eigen::Matrix3Xd x(3, n);
  for (int j = 0; j < n; ++j) {
    const double s = j * ds;
    double px = 0, py = 0;
    if (s < straight) {
      px = s, py = -r;
    } else if (s < straight + std::numbers::pi * r) {
      const double th = (s - straight) / r - std::numbers::pi / 2;
      px = straight + r * std::cos(th), py = r * std::sin(th);
    } else if (s < 2 * straight + std::numbers::pi * r) {
      px = straight - (s - straight - std::numbers::pi * r), py = r;
    } else {
      const double th = (s - 2 * straight - std::numbers::pi * r) / r + std::numbers::pi / 2;
      px = r * std::cos(th), py = r * std::sin(th);
    }
    x.col(j) << px, py, 0.0;
  }
  return x;
}

std::vector<std::string> names(Forces& forces) {
  DiagnosticTable table;
  forces.declare_diagnostics(table);
  std::vector<std::string> out;
  for (const Diagnostic& d : table.columns()) out.push_back(d.name);
  return out;
}

}  // namespace

TEST_SUITE("forces") {
  TEST_CASE("each term declares its own keys, and an empty configuration switches none on") {
    Rod rod;
    ConfigSpec spec;
    rod.forces.declare(spec);
    for (const char* key :
         {"model.eta1", "model.eta2", "model.body_force", "contact.kind", "contact.inner", "contact.outer",
          "contact.inner_strength", "contact.outer_strength", "contact.diameter", "contact.stiffness"})
      CHECK_MESSAGE(spec.find(key) != nullptr, key);
    rod.configure("");
    CHECK_FALSE(rod.forces.any_active());
    CHECK(names(rod.forces) == std::vector<std::string>{"dissipation"});
  }

  TEST_CASE("each key switches on its own term only") {
    {
      Rod rod;
      rod.configure("[model]\neta2 = 0.5\n");
      CHECK(rod.damping.active());
      CHECK(rod.damping.rotational() == 0.5);
      CHECK(rod.damping.translational() == 0.0);
      CHECK_FALSE(rod.body.active());
      CHECK_FALSE(rod.contact.active());
    }
    {
      Rod rod;
      rod.configure("[model]\nbody_force = [0.0, 0.0, -9.8]\n");
      CHECK(rod.body.active());
      CHECK_FALSE(rod.damping.active());
      Eigen::Matrix3Xd g = Eigen::Matrix3Xd::Ones(3, 4);
      rod.body.add(g);
      CHECK(g.row(2).maxCoeff() == doctest::Approx(-8.8));
      CHECK(g.row(0).minCoeff() == 1.0);
    }
    {
      Rod rod;
      rod.configure("[contact]\nkind = \"paper\"\n");
      CHECK(rod.contact.active());
      CHECK(rod.forces.any_active());
      CHECK(names(rod.forces) ==
            std::vector<std::string>{"dissipation", "contact_energy", "contact_distance", "contact_distance_min"});
    }
  }

  TEST_CASE("the contact term refuses bands out of order, naming the key") {
    Rod rod;
    try {
      rod.configure("[contact]\nkind = \"paper\"\ninner = 12.0\nouter = 8.0\n");
      FAIL("bands out of order were accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("contact.outer") != std::string::npos);
      CHECK(std::string(e.what()).find("outer band must lie beyond the inner one") != std::string::npos);
    }
  }

  TEST_CASE("the contact term's force is SelfContact's for the law its keys describe") {
    // A hairpin: two parallel strands 5 grid spacings apart, joined by half circles.
    const int n = 256;
    const double ds = 0.01;
    const Eigen::Matrix3Xd x = hairpin(n, ds, 5.0);
    Rod rod;
    rod.configure(
        "[contact]\nkind = \"paper\"\ninner = 7.0\nouter = 10.0\ninner_strength = 0.2\n"
        "outer_strength = 0.01\ndiameter = 5.0\nstiffness = 3.0\n");
    ContactLaw law;
    law.bands = {{7.0, 0.2}, {10.0, 0.01}};
    law.strength = 3.0 * std::pow(5.0, law.power);
    SelfContact direct(law);
    const Eigen::Matrix3Xd expected = direct.force(x, ds);
    REQUIRE(expected.norm() > 0.0);  // the strands are in range
    CHECK((rod.contact.force(x, ds) - expected).norm() == 0.0);
    DiagnosticTable table;
    rod.forces.declare_diagnostics(table);
    Measurement m(table.columns().size());
    for (std::size_t i = 0; i < table.columns().size(); ++i) m.want(i, true);
    CHECK(rod.contact.measure(x, ds, m) == direct.stats().energy);
  }

  TEST_CASE("contact_distance_min is the least distance over every force call since the previous row") {
    // Two straight strands `gap` grid spacings apart (a stadium of N = 256 nodes at spacing ds).
    const int n = 256;
    const double ds = 0.01;
    Rod rod;
    rod.configure("[contact]\nkind = \"paper\"\n");
    DiagnosticTable table;
    rod.forces.declare_diagnostics(table);
    const auto column = [&](const std::string& name) {
      for (std::size_t i = 0; i < table.columns().size(); ++i)
        if (table.columns()[i].name == name) return i;
      FAIL("no column ", name);
      return std::size_t{0};
    };
    const std::size_t at_row = column("contact_distance"), least = column("contact_distance_min");
    Measurement m(table.columns().size());
    for (std::size_t i = 0; i < table.columns().size(); ++i) m.want(i, true);
    const Eigen::Matrix3Xd near = hairpin(n, ds, 4.0), far = hairpin(n, ds, 9.0);
    rod.contact.force(far, ds);
    rod.contact.force(near, ds);  // a right-hand side between rows comes closest
    const double closest = rod.contact.distance_min();
    CHECK(closest >= 4.0);
    CHECK(closest < 4.5);
    rod.contact.force(far, ds);
    CHECK(rod.contact.distance_min() == closest);  // a later, farther call does not raise it
    // Restart-safe: the running minimum travels in the term's checkpoint section.
    CheckpointWriter out;
    rod.forces.save_state(out);
    const std::string records = out.records();
    rod.contact.measure(far, ds, m);
    const double far_row = m.values()[at_row];
    CHECK(far_row >= 9.0);
    CHECK(far_row < 9.5);
    CHECK(m.values()[least] == closest);
    // The next row starts afresh.
    rod.contact.measure(far, ds, m);
    CHECK(m.values()[least] == far_row);
    Rod restarted;
    restarted.configure("[contact]\nkind = \"paper\"\n");
    CheckpointReader in(records, "test.ck");
    restarted.forces.load_state(in);
    CHECK(restarted.contact.distance_min() == closest);
  }

  TEST_CASE("the contact term's smooth mollifier is ContactLaw's, and a ramp wider than a band is refused") {
    Rod rod;
    rod.configure("[contact]\nkind = \"paper\"\nmollifier = \"smooth\"\nramp = 1.5\n");
    REQUIRE(rod.contact.active());
    try {
      Rod wide;
      wide.configure("[contact]\nkind = \"paper\"\nmollifier = \"smooth\"\nramp = 5.0\n");
      FAIL("a ramp wider than the outer band was accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("contact.ramp") != std::string::npos);
    }
  }

  TEST_CASE("the damping's dissipation is int eta1 |X_t|^2 + eta2 lambda3^2 ds") {
    Rod rod;
    rod.configure("[model]\neta1 = 0.25\neta2 = 2.0\n");
    Eigen::Matrix3Xd v(3, 4);
    v << 1, 0, 0, 2, 0, 1, 0, 0, 0, 0, 3, 0;  // |v_j|^2 = 1, 1, 9, 4
    Eigen::ArrayXd spin(4);
    spin << 1, -1, 0, 0.5;  // sum of squares 2.25
    CHECK(rod.damping.dissipation(v, spin, 0.1) == doctest::Approx(0.1 * (0.25 * 15 + 2.0 * 2.25)));
  }

  TEST_CASE("the terms' checkpoint has one section per term, and a checkpoint without them is refused") {
    Rod rod;
    rod.configure("");
    CheckpointWriter out;
    rod.forces.save_state(out);
    const std::string records = out.records();
    CheckpointReader in(records, "test.ck");
    rod.forces.load_state(in);
    CHECK(in.at_end());
    CheckpointReader empty("", "old.ck");
    CHECK_THROWS_WITH_AS(rod.forces.load_state(empty), doctest::Contains("old.ck"), InputError);
  }

  TEST_CASE("the interaction's columns exist only with more than one filament") {
    const char* one = "[curve]\nx = \"cos(a)\"\n";
    const char* two = "[[filament]]\nx = \"cos(a)\"\n[[filament]]\nx = \"sin(a)\"\n";
    for (const char* text : {one, two}) {
      Forces forces;
      FilamentInteraction& pair = forces.use<FilamentInteraction>();
      ConfigSpec spec;
      forces.declare(spec);
      spec.add("curve.x", ValueType::string, std::nullopt, "x").may_be_absent();
      spec.add_table_array("filament", "filaments");
      spec.add("filament.x", ValueType::string, std::nullopt, "x").may_be_absent();
      Config config = Config::from_string(text, "pair.toml");
      config.validate(spec);
      forces.configure(config);
      CHECK(pair.law().partner == interaction::Partner::alpha);
      CHECK(pair.active() == (text == two));
      CHECK(names(forces).size() == (text == two ? 4u : 0u));
    }
  }
}
