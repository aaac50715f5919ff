// What every controller in the list (controllers/list.h) must satisfy to take part in compare,
// sweep, tuning and the reports: a new controller is checked here without a line of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <set>
#include <string>

#include "controller_registry.h"
#include "runner.h"
#include "scenario_yaml.h"

namespace wmr {
namespace {

const KeyInfo* Find(const ControllerInfo& c, const std::string& key) {
  for (const auto& k : c.keys)
    if (k.key == key) return &k;
  return nullptr;
}

TEST(Registry, NamesAreUniqueAndEachBuildsItself) {
  std::set<std::string> seen;
  for (const auto& c : ControllerInfos()) {
    EXPECT_TRUE(seen.insert(c.name).second) << c.name;
    EXPECT_TRUE(std::regex_match(c.name, std::regex("[a-z][a-z0-9_]*"))) << c.name;
    EXPECT_TRUE(std::regex_match(c.color, std::regex("#[0-9a-f]{6}"))) << c.name << ": " << c.color;
    EXPECT_FALSE(c.label.empty() || c.summary.empty()) << c.name;
    Scenario s;
    s.controller = c.name;
    EXPECT_EQ(MakeController(s)->Name(), c.name);
  }
  EXPECT_EQ(ControllerNames().size(), seen.size());
}

// tools/tune.py searches each tuned gain in a log box around its default g0, [g0/10, 10 g0] widened
// at most twice by 10 where an optimum touches it, and sets it with --set: every value of the
// widest box, [g0/1000, 1000 g0], must be a valid scenario.
TEST(Registry, EveryTunedGainIsAPositiveNumberValidOverTheSearchRange) {
  for (const auto& c : ControllerInfos()) {
    EXPECT_FALSE(c.tuned.empty()) << c.name;
    for (const auto& key : c.tuned) {
      const KeyInfo* k = Find(c, key);
      ASSERT_NE(k, nullptr) << c.name << "." << key << " is tuned but not a key";
      ASSERT_EQ(k->type, "number") << c.name << "." << key;
      const double g0 = std::stod(k->value);
      EXPECT_GT(g0, 0) << c.name << "." << key;
      for (double g : {g0 / 1000, g0 * 1000}) {
        const std::string set = "controllers." + c.name + "." + key + "=" + FormatDouble(g);
        EXPECT_NO_THROW(ParseScenario("", "t.yaml", {"controller=" + c.name, set})) << set;
      }
    }
  }
}

// Every controller has the FTDO switch, and its defaults are valid and come back from the
// resolved scenario unchanged.
TEST(Registry, KeysRoundTripThroughTheResolvedScenario) {
  for (const auto& c : ControllerInfos()) {
    EXPECT_NE(Find(c, "use_observer"), nullptr) << c.name << ": the factorial turns the FTDO on and off";
    Scenario s;
    s.controller = c.name;
    const std::string text = EmitScenario(s);
    const Scenario back = ParseScenario(text, "resolved.yaml");
    EXPECT_EQ(EmitScenario(back), text) << c.name;
  }
}

// Controller columns follow the base columns in timeseries.csv: no name may repeat.
TEST(Registry, LogColumnsDoNotCollideWithTheBaseColumns) {
  for (const auto& name : ControllerNames()) {
    Scenario s;
    s.controller = name;
    std::set<std::string> cols(BaseColumns().begin(), BaseColumns().end());
    for (const auto& col : LogNames(*MakeController(s))) EXPECT_TRUE(cols.insert(col).second) << name << ": " << col;
  }
}

}  // namespace
}  // namespace wmr
