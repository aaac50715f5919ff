// wmr compare: complete matrix, table numbers equal to each run's metrics.json, parallel equals
// serial.
#include "compare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "controller_registry.h"
#include "mujoco_support.h"
#include "plants.h"
#include "scenario_yaml.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace wmr {
namespace {

std::vector<std::vector<std::string>> Csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) cells.push_back(std::exchange(cell, ""));
      else cell += ch;
    }
    cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The MuJoCo runs of the matrix must raise no MuJoCo warning (mujoco_support.h).
class Compare : public test::MujocoTest {
 protected:
  void SetUp() override {
    test::MujocoTest::SetUp();
    dir_ = test::TempDir("wmr-compare-test");
  }
  void TearDown() override {
    fs::remove_all(dir_);
    test::MujocoTest::TearDown();
  }
  CompareOptions Options(int jobs, const std::string& name) {
    CompareOptions o;
    o.configs = {test::PaperPath("line"), test::PaperPath("sine")};
    o.sets = {"time.duration=2"};
    o.jobs = jobs;
    o.out = (dir_ / name).string();
    return o;
  }
  fs::path dir_;
};

TEST_F(Compare, TableIsCompleteAndEqualsMetricsJson) {
  const CompareResult r = RunCompare(Options(2, "par"));
  const auto rows = Csv(test::ReadText(dir_ / "par" / "table.csv"));
  const std::size_t expected = 2 * ControllerNames().size() * PlantNames().size();
  ASSERT_EQ(rows.size(), expected + 1);  // header + every scenario x plant x controller
  const auto& h = rows[0];
  auto col = [&](const std::string& name) { return std::find(h.begin(), h.end(), name) - h.begin(); };
  for (const auto& sc : {"paper-line", "paper-sine"})
    for (const auto& p : PlantNames())
      for (const auto& c : ControllerNames()) {
        const auto it = std::find_if(rows.begin() + 1, rows.end(), [&](const auto& row) {
          return row[col("scenario")] == sc && row[col("plant")] == p && row[col("controller")] == c;
        });
        ASSERT_NE(it, rows.end()) << sc << " " << p << " " << c;
        EXPECT_EQ((*it)[col("complete")], "true") << (*it)[col("status")];
        const auto j = nlohmann::json::parse(test::ReadText(dir_ / "par" / (*it)[col("dir")] / "metrics.json"));
        for (const char* axis : {"x", "y", "theta"}) {
          // the table is written from the same doubles in the same shortest round-trip form
          EXPECT_EQ(std::stod((*it)[col(std::string("rmse_") + axis)]), j["axes"][axis]["rmse"].get<double>());
          EXPECT_EQ(std::stod((*it)[col(std::string("ise_") + axis)]), j["axes"][axis]["ise"].get<double>());
          const auto& st = j["axes"][axis]["settling_time"];
          const std::string cell = (*it)[col(std::string("settling_") + axis)];
          if (st.is_null()) EXPECT_EQ(cell, "");
          else EXPECT_EQ(std::stod(cell), st.get<double>());
        }
        EXPECT_TRUE(j["primary"]["value"].is_null());  // 2 s runs end before the index starts
        EXPECT_EQ((*it)[col("primary")], "");
        EXPECT_EQ(std::stod((*it)[col("rmse_position")]), j["position"]["rmse"].get<double>());
        EXPECT_EQ(j["primary"]["unit"], "m");
      }
  EXPECT_TRUE(fs::exists(dir_ / "par" / "table.md"));
  EXPECT_TRUE(fs::exists(dir_ / "par" / "gap.md"));
}

TEST_F(Compare, ParallelEqualsSerial) {
  RunCompare(Options(1, "serial"));
  RunCompare(Options(2, "parallel"));
  EXPECT_EQ(test::ReadText(dir_ / "serial" / "table.csv"), test::ReadText(dir_ / "parallel" / "table.csv"));
  EXPECT_EQ(test::ReadText(dir_ / "serial" / "gap.csv"), test::ReadText(dir_ / "parallel" / "gap.csv"));
  EXPECT_EQ(test::ReadText(dir_ / "serial" / "paper-sine" / "mujoco" / "ahftsmc" / "timeseries.csv"),
            test::ReadText(dir_ / "parallel" / "paper-sine" / "mujoco" / "ahftsmc" / "timeseries.csv"));
}

TEST_F(Compare, ExistingOutputIsRefusedAndBadConfigsRunNothing) {
  CompareOptions o = Options(1, "once");
  o.controllers = {"hsmc"};
  o.plants = {"analytic"};
  RunCompare(o);
  EXPECT_THROW(RunCompare(o), std::runtime_error);
  o.force = true;
  EXPECT_NO_THROW(RunCompare(o));
  o.out = (dir_ / "bad").string();
  o.sets.push_back("robot.mass=-1");
  EXPECT_THROW(RunCompare(o), ConfigError);
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

TEST_F(Compare, AFailedRunStaysInTheTableAndTheOthersFinish) {
  CompareOptions o = Options(2, "fail");
  o.plants = {"analytic"};
  o.sets.push_back("limits.max_position_error=0.15");  // the sine's start-up transient exceeds this for some
  const CompareResult r = RunCompare(o);
  int failed = 0;
  for (const auto& run : r.runs) failed += !(run.ok && run.result.complete);
  EXPECT_GT(failed, 0);
  EXPECT_LT(failed, static_cast<int>(r.runs.size()));
  EXPECT_NE(test::ReadText(dir_ / "fail" / "table.md").find("failed at t ="), std::string::npos);
}

}  // namespace
}  // namespace wmr
