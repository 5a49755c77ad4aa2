// The field tables (hyperarm/fields.hpp) against their consumers: every row the configuration
// offers is a key of the registry with the row's rule; check_fields names the field under the
// prefix it is given; rows read and write their members. (That every member of a struct with a
// table is a row, a part or documented on its own is docs/field_docs.py --check, CTest docs_fields.)
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "hyperarm/arm.hpp"
#include "hyperarm/closed_loop.hpp"
#include "hyperarm/config/registry.hpp"
#include "hyperarm/config/scenario.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/modal.hpp"
#include "hyperarm/robustness.hpp"
#include "hyperarm/tuning.hpp"

namespace hyperarm {
namespace {

// The key whose library name is `path`, or nullptr.
const config::Key* key_of(const std::string& path) {
  for (const auto& k : config::registry())
    for (const auto& p : k.paths)
      if (p == path) return &k;
  return nullptr;
}

// Every row the configuration offers is a key, with the row's rule, choices, unit and help; its
// default is in the defaults' TOML (examples/default.toml, checked against it by Cli tests) and
// in the record of a loaded scenario, which every JSON summary writes ("config"). So a row added
// to a table reaches `hyperarm keys`, default.toml, the key reference (generated from
// `hyperarm keys --json`), the loader and the summaries; Python's keywords, properties and stubs
// are the same rows (python/tests/test_fields.py, test_stubs.py).
template <class S>
void expect_keys(const std::string& prefix) {
  static const std::string toml = config::defaults_toml();
  static const config::Scenario loaded = config::load_scenario("", {});
  for (const auto& f : S::fields()) {
    if (f.library_only) continue;
    const config::Key* k = key_of(field_name(prefix, f.name));
    ASSERT_NE(k, nullptr) << field_name(prefix, f.name) << " is a row that no key reads";
    if (f.type == FieldType::number || f.type == FieldType::integer) {
      EXPECT_EQ(k->rule.describe(), f.rule.describe()) << k->key;
      EXPECT_EQ(k->rule.integer, f.rule.integer) << k->key;
    }
    if (f.type == FieldType::choice) EXPECT_EQ(k->choices, f.choices) << k->key;
    EXPECT_EQ(k->unit, f.unit) << k->key;
    EXPECT_EQ(k->help.substr(0, f.help.size()), f.help) << k->key;
    EXPECT_NE(config::describe(*k).find(f.help), std::string::npos) << k->key;
    if (k->get(config::Scenario{}, config::Scenario{}.input)) {  // a key with a default
      EXPECT_NE(toml.find(k->key.substr(k->key.rfind('.') + 1) + " = "), std::string::npos) << k->key;
      EXPECT_EQ(loaded.resolved.count(k->key), 1u) << k->key << " is missing from the summaries' record";
    }
  }
}

TEST(Fields, EveryOfferedRowIsAKeyWithItsRule) {
  expect_keys<PhysicalParameters>("plant");
  expect_keys<PlantCoefficients>("plant");
  expect_keys<ObserverTarget>("observer");
  expect_keys<ControllerSpec>("controller");
  expect_keys<GoursatOptions>("options.kernel");
  expect_keys<FredholmOptions>("options.fredholm");
  expect_keys<ObserverDesignOptions>("options");
  expect_keys<SensorSpec>("sensors");
  expect_keys<SegmentSpec>("");
  expect_keys<SimulationOptions>("simulation");
  expect_keys<SpectrumOptions>("options");
  expect_keys<SpectrumCheck>("options.check");
  expect_keys<ModalOptions>("tuning.modal");
  expect_keys<OptimizerOptions>("options");
  expect_keys<TuningWeights>("tuning.weights");
  expect_keys<TuningConstraints>("tuning.constraints");
  expect_keys<TuningSpec>("tuning");
  expect_keys<RobustnessOptions>("robustness");
  expect_keys<MapOptions>("robustness.map");
  expect_keys<ExportOptions>("options");
  expect_keys<Taper>("taper");
  expect_keys<config::InitialShape>("initial");
  expect_keys<config::PhysicalInput>("plant");
  expect_keys<config::TruthInput>("true_plant");
  expect_keys<config::ReferenceInput>("reference");
  expect_keys<config::RunInput>("simulation");
  expect_keys<config::TuningInput>("tuning");
  expect_keys<config::RobustnessInput>("robustness");
  expect_keys<config::Limits>("limits");
}

TEST(Fields, ValidationNamesTheFieldUnderItsPrefixAndTheCommandLineNamesTheKey) {
  GoursatOptions g;
  g.grid = 1;
  try {
    g.validate("kernel");
    FAIL() << "grid = 1 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "kernel.grid");
    EXPECT_EQ(std::string(e.what()), "kernel.grid must be in [2, 32768], got 1");
  }
  SegmentSpec s;
  s.observer_options.fredholm.nodes = 1;
  try {
    s.validate();
    FAIL() << "nodes = 1 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "observer_options.fredholm.nodes");
  }
  // A rule of one case says the case between the field and the rest.
  SegmentSpec spectral;
  spectral.space = SpaceScheme::spectral;
  spectral.N = 500;
  try {
    spectral.validate();
    FAIL() << "a spectral degree of 500 accepted";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field, "N");
    EXPECT_EQ(std::string(e.what()), "N (the spectral degree) must be in [4, 400], got 500");
  }
  // The library's name for a field, as the command line prints it.
  EXPECT_EQ(config::keyed_message(FieldError("options.fredholm.nodes", "must be >= 2")), "gains.nodes must be >= 2");
  EXPECT_EQ(config::keyed_message(FieldError("N", "(the spectral degree) must be in [4, 400], got 500")),
            "simulation.N (the spectral degree) must be in [4, 400], got 500");
  EXPECT_EQ(config::keyed_message(FieldError("tuning.weights.effort", "must be >= 0")), "tuning.w_effort must be >= 0");
}

// The library's other messages name a field by member_name ("S::member"); the command line reads
// each as its key, and a name that no key has stays as it is.
TEST(Fields, MemberNamesBecomeKeys) {
  EXPECT_EQ(member_name<FredholmOptions>("nodes"), "FredholmOptions::nodes");
  EXPECT_EQ(member_name<ObserverDesignOptions>("gains_tolerance"), "ObserverDesignOptions::gains_tolerance");
  EXPECT_THROW((void)member_name<GoursatOptions>("nodes"), std::logic_error);
  // The command line's speller: every member of a key is spelled by its key, a dt of two keys by the
  // scenario's own, anything else as the library spells it.
  EXPECT_EQ(config::key_of_member("FredholmOptions", "nodes"), "gains.nodes");
  EXPECT_EQ(config::key_of_member("ObserverDesignOptions", "gains_tolerance"), "gains.tolerance");
  EXPECT_EQ(config::key_of_member("SimulationOptions", "dt"), "simulation.dt");
  EXPECT_EQ(config::key_of_member("PhysicalInput", "EI"), "plant.EI");  // the model's, before truth.EI
  EXPECT_EQ(config::key_of_member("Foo", "bar"), "Foo::bar");
  // Installed, it spells the library's messages; removed, the library's own names come back.
  set_field_speller(&config::key_of_member);
  EXPECT_EQ(member_name<FredholmOptions>("nodes"), "gains.nodes");
  EXPECT_EQ(member_name<SegmentSpec>("N"), "simulation.N");
  set_field_speller(nullptr);
  EXPECT_EQ(member_name<FredholmOptions>("nodes"), "FredholmOptions::nodes");
  EXPECT_EQ(config::keyed_message(
                FieldError("options.fredholm.nodes", "must be in [2, 4096], got 1")),
            "gains.nodes must be in [2, 4096], got 1");
  // Every key that sets a library field is what the speller names that field by (the first key of a
  // field that two keys set).
  std::map<std::string, std::string> first;
  for (const auto& k : config::registry())
    if (!k.member.empty()) first.emplace(k.member, k.key);
  for (const auto& [member, key] : first) {
    const auto at = member.find("::");
    EXPECT_EQ(config::key_of_member(member.substr(0, at), member.substr(at + 2)), key) << member;
  }
  EXPECT_EQ(first.at("SimulationOptions::dt"), "simulation.dt");
}

TEST(Fields, RowsReadAndWriteTheirMembers) {
  const auto& grid = find_field(GoursatOptions::fields(), "grid");
  GoursatOptions o;
  grid.set(o, 64.0);
  EXPECT_EQ(o.grid, 64);
  EXPECT_EQ(std::get<double>(*grid.get(o)), 64.0);
  const auto& method = find_field(GoursatOptions::fields(), "method");
  method.set(o, std::string("high-order"));  // the enum's alias
  EXPECT_EQ(o.method, GoursatMethod::high_order);
  const auto& tau = find_field(SegmentSpec::fields(), "tau_max");
  SegmentSpec s;
  EXPECT_FALSE(tau.get(s).has_value());  // +inf: none
  EXPECT_THROW((void)find_field(GoursatOptions::fields(), "gird"), std::invalid_argument);
}

// The parameters `tune` may free are the rows marked tunable, named by the segment's member, and
// each reads and sets the field of that name.
TEST(Fields, TunableParametersAreTheMarkedRows) {
  const std::vector<std::string> expected = {"observer.cbar",     "observer.theta",   "observer.C0",
                                             "observer.C1",       "observer.damping", "controller.cbar",
                                             "controller.damping"};
  EXPECT_EQ(tunable_parameters(), expected);
  for (const auto& name : expected)
    EXPECT_EQ(parameter_value(apply_parameters(SegmentSpec{}, {{name, -10, 10, 0}}, {0.125}), name), 0.125)
        << name;
  const SegmentSpec s = apply_parameters(
      SegmentSpec{}, {{"observer.theta", 0, 1, 0.5}, {"controller.damping", 0, 2, 0}}, {0.25, 1.5});
  EXPECT_EQ(s.observer.theta, 0.25);
  EXPECT_EQ(s.controller.damping, 1.5);
  EXPECT_EQ(parameter_value(s, "controller.damping"), 1.5);
  EXPECT_EQ(parameter_value(SegmentSpec{}, "observer.cbar"), SegmentSpec{}.observer.cbar);
  EXPECT_THROW((void)parameter_value(s, "plant.a"), std::invalid_argument);
}

}  // namespace
}  // namespace hyperarm
