// The index registry (indices.h): every writer iterates it, so an index added there (one entry
// plus its computation in MetricsAccumulator) reaches metrics.json and its window block, a
// sweep's results.jsonl line, compare's table.md / table.csv and `wmr list --json` with no other
// change; the values written are the registry's values of the run.
#include "indices.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "compare.h"
#include "listing.h"
#include "output.h"
#include "simulation.h"
#include "sweep.h"
#include "test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr {
namespace {

json::json_pointer At(const IndexInfo& x) { return json::json_pointer("/" + x.path); }

// The value an index is written with: a number (null when unset), or its object's "value".
json Written(const json& block, const IndexInfo& x) {
  const json& v = block.at(At(x));
  return x.described ? v.at("value") : v;
}

void ExpectValue(const json& written, const IndexInfo& x, const Metrics& m) {
  const std::optional<double> v = IndexValue(x, m);
  if (!v) {
    EXPECT_TRUE(written.is_null()) << x.name;
    return;
  }
  ASSERT_TRUE(written.is_number()) << x.name << ": " << written.dump();
  EXPECT_EQ(written.get<double>(), *v) << x.name;
  EXPECT_EQ(written.is_number_integer(), x.integer) << x.name;
}

TEST(IndexRegistry, NamesPathsAndColumnsAreUniqueAndDescribed) {
  std::set<std::string> names, paths, columns;
  for (const auto& x : Indices()) {
    EXPECT_TRUE(names.insert(x.name).second) << "two indices named " << x.name;
    EXPECT_TRUE(paths.insert(x.path).second) << "two indices at " << x.path;
    if (x.outputs & kTable) {
      EXPECT_FALSE(x.column.empty()) << x.name << ": a table column needs a name";
      EXPECT_TRUE(columns.insert(x.column).second) << "two columns " << x.column;
    }
    EXPECT_FALSE(x.label.empty()) << x.name;
    EXPECT_FALSE(x.phrase.empty()) << x.name;
    EXPECT_TRUE(x.outputs & kMetricsJson) << x.name << ": every index is in metrics.json";
    EXPECT_TRUE(bool(x.field)) << x.name;
    EXPECT_EQ(FindIndex(x.name), &x);
  }
  EXPECT_EQ(Indices().front().name, kPrimaryIndex.name) << "the table's first column is the primary index";
  EXPECT_EQ(FindIndex("no such index"), nullptr);
}

TEST(IndexRegistry, SetIndexAndIndexValueRoundTrip) {
  Metrics m;
  double v = 1;
  for (const auto& x : Indices()) SetIndex(x, m, v++);
  v = 1;
  for (const auto& x : Indices()) EXPECT_EQ(IndexValue(x, m), v++) << x.name;
  for (const auto& x : Indices()) SetIndex(x, m, std::nullopt);
  EXPECT_FALSE(m.primary);
  EXPECT_FALSE(m.axis[0].settling_time);
  EXPECT_EQ(m.control_effort, 0.0);
}

// A run long enough for the primary index, with a disturbance window.
RunResult LineRun(Scenario& s) {
  s = test::Paper("line", "hsmc", {"time.duration=7"});
  return RunScenario(s);
}

TEST(IndexRegistry, MetricsJsonHasEveryIndexAndTheWindowItsWholeRunOnes) {
  Scenario s;
  const RunResult r = LineRun(s);
  ASSERT_TRUE(r.has_window);
  ASSERT_TRUE(r.metrics.primary);
  const json j = json::parse(FormatMetricsJson(s, r));
  for (const auto& x : Indices()) {
    ASSERT_TRUE(j.contains(At(x))) << x.name << " missing from metrics.json";
    ExpectValue(Written(j, x), x, r.metrics);
    if (x.described) {
      EXPECT_EQ(j.at(At(x)).at("name"), x.name);
    }
    EXPECT_EQ(j["window"].contains(At(x)), x.span == Span::kRun) << x.name;
    if (x.span == Span::kRun) ExpectValue(Written(j["window"], x), x, r.window);
  }
}

TEST(IndexRegistry, ListJsonListsEveryIndexInOrder) {
  const json l = ListJson();
  ASSERT_TRUE(l.contains("indices"));
  ASSERT_EQ(l["indices"].size(), Indices().size());
  for (std::size_t i = 0; i < Indices().size(); ++i) {
    const IndexInfo& x = Indices()[i];
    const json& e = l["indices"][i];
    EXPECT_EQ(e["name"], x.name);
    EXPECT_EQ(e["label"], x.label);
    EXPECT_EQ(e["unit"], x.unit);
    EXPECT_EQ(e["table_column"].is_null(), !(x.outputs & kTable)) << x.name;
    std::string path;
    for (const auto& p : e["path"]) path += (path.empty() ? "" : "/") + p.get<std::string>();
    EXPECT_EQ(path, x.path);
  }
}

class IndexWriters : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::TempDir("wmr-index-test"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(IndexWriters, TheCompareTablesHaveAColumnPerTableIndex) {
  CompareOptions o;
  o.configs = {test::PaperPath("line")};
  o.controllers = {"hsmc"};
  o.plants = {"analytic"};
  o.sets = {"time.duration=7"};
  o.jobs = 1;
  o.out = (dir_ / "cmp").string();
  const CompareResult res = RunCompare(o);
  const std::string md = test::ReadText(dir_ / "cmp" / "table.md"), csv = test::ReadText(dir_ / "cmp" / "table.csv");
  const std::string md_header = md.substr(0, md.find('\n')), csv_header = csv.substr(0, csv.find('\n'));
  std::string columns = "scenario,plant,controller";
  for (const auto& x : Indices()) {
    if (!(x.outputs & kTable)) continue;
    columns += "," + x.column;
    EXPECT_NE(md_header.find("| " + x.label + " ["), std::string::npos) << x.name << " not in table.md";
  }
  EXPECT_EQ(csv_header, columns + ",complete,status,dir");
  EXPECT_EQ(FormatTableCsv(res), csv);
}

TEST_F(IndexWriters, AResultsLineHasItsIndicesAndItsWindowBlock) {
  SweepOptions o;
  o.file = test::SourcePath("configs/sweeps/paper-robustness.yaml");
  o.draws = 1;
  o.controllers = {"hsmc"};
  o.plants = {"analytic"};
  o.jobs = 1;
  o.out = (dir_ / "sweep").string();
  RunSweep(o);
  std::ifstream in(dir_ / "sweep" / "results.jsonl");
  std::string text;
  ASSERT_TRUE(std::getline(in, text));
  const json line = json::parse(text);
  ASSERT_TRUE(line["window"].is_object());
  for (const auto& x : Indices()) {
    EXPECT_EQ(line.contains(At(x)), (x.outputs & kResultsLine) != 0) << x.name;
    EXPECT_EQ(line["window"].contains(At(x)), (x.outputs & kResultsWindow) != 0) << x.name;
    if (x.described && (x.outputs & kResultsLine)) {
      EXPECT_EQ(line.at(At(x)).at("name"), x.name);
    }
  }
}

}  // namespace
}  // namespace wmr
