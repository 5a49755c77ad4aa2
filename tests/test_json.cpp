// The command line's JSON of the library's values (solvers/json.hpp), derived from their
// descriptions: a result's members, a struct's field rows, enums by name.
#include <gtest/gtest.h>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/robustness.hpp"
#include "json.hpp"

namespace hyperarm {
namespace {

// A result as a header declares one: an outcome, a number, a record, a list of records, an enum.
struct ProbeResult : Outcome {
  double radius = 0.25;
  Margin margin{.parameter = Uncertain::c, .rise = 0.5};
  std::vector<TimeSample> series{TimeSample{.t = 1.0, .ql = 2.0}};
  Uncertain worst = Uncertain::b;
  static constexpr auto members() {
    using R = ProbeResult;
    return std::tuple{member("radius", &R::radius, "", "a radius"), member("margin", &R::margin, "", "a margin"),
                      member("series", &R::series, "", "a series"), member("worst", &R::worst, "", "a name")};
  }
};

TEST(Json, AResultIsItsOutcomeThenItsMembersByName) {
  ProbeResult r;
  r.status = Status::inaccurate;
  r.message = "why";
  std::vector<std::string> names;
  for_each_member<ProbeResult>([&](const auto& m) { names.emplace_back(m.name); });
  EXPECT_EQ(names, (std::vector<std::string>{"status", "message", "wall_time_s", "radius", "margin", "series", "worst"}));
  const nlohmann::json j = cli::members_json(r);
  EXPECT_EQ(j.size(), 7u);
  EXPECT_EQ(j["status"], "inaccurate");
  EXPECT_EQ(j["message"], "why");
  EXPECT_EQ(j["radius"], 0.25);
  EXPECT_EQ(j["worst"], "b");
  EXPECT_EQ(j["margin"]["parameter"], "c");
  EXPECT_EQ(j["margin"]["rise"], 0.5);
  EXPECT_EQ(j["margin"].size(), 5u);  // Margin's five members
  ASSERT_EQ(j["series"].size(), 1u);
  EXPECT_EQ(j["series"][0]["t"], 1.0);
  EXPECT_EQ(j["series"][0]["ql"], 2.0);
  EXPECT_EQ(j["series"][0].size(), 8u);  // TimeSample's eight members
}

TEST(Json, ASummaryPicksMembersByTheirNamesAndAnUnknownNameIsAnError) {
  const ProbeResult r;
  EXPECT_EQ(cli::members_json(r, {"radius", "worst"}), (nlohmann::json{{"radius", 0.25}, {"worst", "b"}}));
  EXPECT_THROW((void)cli::members_json(r, {"radius", "radious"}), std::logic_error);
}

TEST(Json, AStructIsItsFieldRows) {
  const PlantCoefficients p;
  const nlohmann::json j = cli::fields_json(p, {"a", "c"});
  EXPECT_EQ(j, (nlohmann::json{{"a", p.a}, {"c", p.c}}));
  EXPECT_EQ(cli::fields_json(p).size(), PlantCoefficients::fields().size());
  EXPECT_THROW((void)cli::fields_json(p, {"q"}), std::logic_error);
  const SimulationOptions o;  // a choice is its name, a count an integer
  const nlohmann::json s = cli::fields_json(o);
  EXPECT_EQ(s["scheme"], to_string(o.scheme));
  EXPECT_TRUE(cli::fields_json(GoursatOptions{})["grid"].is_number_integer());
  EXPECT_EQ(cli::fields_json(MapOptions{}).dump(), R"({"points":31,"span":0.3,"x":"a","y":"c"})");
}

}  // namespace
}  // namespace hyperarm
