// A seeded random-input test of the scenario loader (TOML files and --set options), bounded in
// time: every input either is refused with a ConfigError / std::invalid_argument (what the command
// line turns into exit 2 and a message) or gives a scenario whose every value keeps its key's
// rule. Nothing else may escape: no crash, no hang, no other exception, no silent acceptance.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include "hyperarm/config/scenario.hpp"
#include "hyperarm/config/registry.hpp"

namespace hyperarm::config {
namespace {

class Inputs {
 public:
  explicit Inputs(unsigned seed) : rng_(seed) {
    for (const Key& k : registry()) keys_.push_back(k.key);
  }
  std::size_t pick(std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }
  bool coin(double p = 0.5) { return std::bernoulli_distribution(p)(rng_); }

  std::string key() {
    std::string k = keys_[pick(keys_.size())];
    if (coin(0.15)) k[pick(k.size())] = static_cast<char>(33 + pick(94));  // a typo
    if (coin(0.05)) k = "segment[" + std::to_string(pick(4)) + "]." + k;
    if (coin(0.03)) k += ".extra";
    return k;
  }
  std::string number() {
    static const std::vector<std::string> special = {
        "0", "-0", "1e-320", "4.9e-324", "1e308", "1.8e308", "1e999", "-1e999", "nan", "NaN", "inf", "-inf",
        "2147483648", "-2147483649", "9223372036854775808", "1e15", "0x10", "1_000", "+", "-", ".", "e5", "",
        " ", "1 2", "0.5", "-4", "3", "100000", "1e-12", "4096", "1.0000000000000002"};
    if (coin(0.4)) return special[pick(special.size())];
    std::uniform_real_distribution<double> e(-330, 330);
    std::ostringstream os;
    os.precision(1 + static_cast<int>(pick(17)));
    os << (coin() ? -1 : 1) * std::pow(10.0, e(rng_));
    return os.str();
  }
  std::string text() {
    static const std::vector<std::string> words = {"marching", "exact", "high_order", "sparse", "auto",
                                                   "spectral", "finite_difference", "mean", "worst", "a,b,c,d",
                                                   "a,a", "", "\"", "\\", "x", "LN_COBYLA", "GN_BOGUS"};
    std::string w = words[pick(words.size())];
    if (coin(0.2)) w += static_cast<char>(1 + pick(126));
    return w;
  }
  std::string value() {
    switch (pick(4)) {
      case 0: return number();
      case 1: return text();
      case 2: {
        std::string l = coin() ? "[" : "";
        for (std::size_t i = 0, n = pick(5); i < n; ++i) l += (i ? "," : "") + number();
        return l + (coin(0.8) ? "]" : "");
      }
      default: {
        std::string junk;
        for (std::size_t i = 0, n = pick(12); i < n; ++i) junk += static_cast<char>(1 + pick(255));
        return junk;
      }
    }
  }
  // A TOML file: sections and keys from the registry, values of every kind, sometimes garbage.
  std::string toml() {
    std::string t;
    for (std::size_t i = 0, n = 1 + pick(8); i < n; ++i) {
      std::string k = key();
      const auto dot = k.find('.');
      if (dot != std::string::npos && coin(0.7)) {
        t += "[" + k.substr(0, dot) + "]\n";
        k = k.substr(dot + 1);
      }
      std::string v = value();
      if (coin(0.6) && !v.empty() && v.find_first_not_of("0123456789.eE+-") != std::string::npos &&
          v.front() != '[')
        v = "\"" + v + "\"";
      t += k + " = " + v + "\n";
    }
    if (coin(0.1)) t += "[[segment]]\nplant.c = " + number() + "\n";
    if (coin(0.1)) t.resize(pick(t.size() + 1));  // truncated
    return t;
  }

 private:
  std::mt19937_64 rng_;
  std::vector<std::string> keys_;
};

// Every resolved value keeps its key's rule.
void expect_within_rules(const Scenario& sc, const std::string& input) {
  for (const auto& [name, value] : sc.resolved) {
    std::string k = name;
    if (k.rfind("segment[", 0) == 0) k = k.substr(k.find("].") + 2);
    const Key* spec = find_key(k);
    if (!spec) continue;  // tuning.bounds.* and the like: checked where they are resolved
    if (const auto* d = std::get_if<double>(&value)) {
      if (spec->kind == Kind::number || spec->kind == Kind::integer)
        EXPECT_TRUE(spec->rule.contains(*d)) << name << " = " << *d << " accepted from\n" << input;
    } else if (const auto* l = std::get_if<std::vector<double>>(&value)) {
      for (double x : *l) EXPECT_TRUE(std::isfinite(x)) << name << " accepted from\n" << input;
    } else if (const auto* s = std::get_if<std::string>(&value)) {
      if (!spec->choices.empty() && spec->kind == Kind::text)
        EXPECT_NE(std::find(spec->choices.begin(), spec->choices.end(), *s), spec->choices.end())
            << name << " = '" << *s << "' accepted from\n" << input;
    }
  }
}

// A written config reloads to the same resolved scenario (every key's final value).
void expect_round_trip(const Scenario& sc, const std::string& input) {
  const auto path =
      std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_round_trip.toml");
  const std::string text = to_toml(sc.resolved);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  try {
    const Scenario back = load_scenario(path.string(), {});
    for (const auto& [k, v] : sc.resolved) {
      const auto it = back.resolved.find(k);
      if (it == back.resolved.end())
        ADD_FAILURE() << k << " lost in\n" << text << "from\n" << input;
      else
        EXPECT_TRUE(it->second == v) << k << " changed in\n" << text << "from\n" << input;
    }
    EXPECT_EQ(back.resolved.size(), sc.resolved.size()) << text << "from\n" << input;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the written config is refused: " << e.what() << "\n" << text << "from\n" << input;
  }
  std::filesystem::remove(path);
}

// Runs one input; false when something other than a refusal escaped.
void try_load(const std::string& path, const std::vector<std::string>& sets, const std::string& input) {
  try {
    const Scenario sc = load_scenario(path, sets);
    expect_within_rules(sc, input);
    expect_round_trip(sc, input);
  } catch (const ConfigError& e) {
    EXPECT_GT(std::string(e.what()).size(), 5u) << input;
  } catch (const std::invalid_argument& e) {
    EXPECT_GT(std::string(e.what()).size(), 5u) << input;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "escaped: " << e.what() << "\nfrom\n" << input;
  }
}

TEST(FuzzConfig, SetOptionsAreRefusedOrKeepTheirRules) {
  Inputs in(20261216);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(6);
  int n = 0;
  for (; n < 4000 && std::chrono::steady_clock::now() < until; ++n) {
    std::vector<std::string> sets;
    std::string shown;
    for (std::size_t i = 0, m = 1 + in.pick(4); i < m; ++i) {
      std::string s = in.coin(0.03) ? in.value() : in.key() + "=" + in.value();
      sets.push_back(s);
      shown += "--set '" + s + "'\n";
    }
    try_load("", sets, shown);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(n, 200);  // the time bound leaves a real sample
}

TEST(FuzzConfig, TomlFilesAreRefusedOrKeepTheirRules) {
  Inputs in(7);
  const auto path = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_fuzz.toml");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(6);
  int n = 0;
  for (; n < 3000 && std::chrono::steady_clock::now() < until; ++n) {
    const std::string text = in.toml();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
    try_load(path.string(), {}, text);
    if (::testing::Test::HasFailure()) break;
  }
  std::filesystem::remove(path);
  EXPECT_GT(n, 200);
}

// Every shipped example, and the cases that did not reload: a text with quotes and backslashes,
// an arm of simulation.segments = 3 with overrides of segment 2 only, a physical-form plant.
TEST(FuzzConfig, WrittenConfigsReload) {
  for (const auto& e : std::filesystem::directory_iterator(HYPERARM_EXAMPLES))
    if (e.path().extension() == ".toml") {
      SCOPED_TRACE(e.path().string());
      expect_round_trip(load_scenario(e.path().string(), {}), e.path().string());
    }
  for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
           {"robustness.compare=a \"quoted\" \\ back\\slash\tpath"},
           {"simulation.segments=3", "segment[2].plant.l=0.8", "segment[2].controller.cbar=-6"},
           {"plant.EI=2", "plant.I_rho=0.5", "truth.EI=2.2"},
           {"reference.curve=0.1,0.2"},
           {"tuning.bounds.observer.cbar=-8,-1", "tuning.starts=3"}}) {
    std::string shown;
    for (const auto& s : sets) shown += "--set '" + s + "'\n";
    expect_round_trip(load_scenario("", sets), shown);
  }
}

// A text value that is not UTF-8 (which no TOML file can hold, so that it could not be written back
// as it was) is refused, naming its key; UTF-8 beyond ASCII is kept.
TEST(FuzzConfig, TextValuesAreUtf8) {
  for (const std::string bad : {"l\xaa", "\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "ab\xe2\x82"}) {
    try {
      (void)load_scenario("", {"robustness.compare=" + bad});
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("robustness.compare must be UTF-8"), std::string::npos)
          << e.what();
    }
  }
  const Scenario sc = load_scenario("", {"robustness.compare=caf\xc3\xa9-\xe2\x82\xac"});
  EXPECT_EQ(sc.robustness_input.compare, "caf\xc3\xa9-\xe2\x82\xac");
}

}  // namespace
}  // namespace hyperarm::config
