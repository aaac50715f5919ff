#include "listing.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>

#include "controller_registry.h"
#include "indices.h"
#include "list.h"  // every controller: Scenario::Serialize
#include "plants.h"

namespace wmr {

namespace {

nlohmann::json Value(const KeyInfo& k) {
  if (k.type == "number") {
    if (k.value == ".inf" || k.value == "-.inf" || k.value == ".nan") return k.value;
    double v = 0;  // from_chars: the C locale's decimal point, whatever the process's locale
    std::from_chars(k.value.data(), k.value.data() + k.value.size(), v);
    return v;
  }
  if (k.type == "integer") return std::strtoll(k.value.c_str(), nullptr, 10);
  if (k.type == "seed") return std::strtoull(k.value.c_str(), nullptr, 10);
  if (k.type == "bool") return k.value == "true";
  if (k.type == "list" || k.type == "points") return nlohmann::json::array();
  return k.value;
}

nlohmann::json Keys(const std::vector<KeyInfo>& keys) {
  auto out = nlohmann::json::array();
  for (const auto& k : keys) {
    nlohmann::json j = {{"key", k.key}, {"type", k.type}, {"default", Value(k)},
                        {"unit", k.unit}, {"note", k.note}, {"range", k.range}};
    if (k.type == "enum") j["choices"] = k.choices;
    out.push_back(std::move(j));
  }
  return out;
}

// The reference keys of each type (a scenario's reference section depends on its type).
std::vector<std::pair<std::string, std::vector<KeyInfo>>> ReferenceTypes() {
  std::vector<std::pair<std::string, std::vector<KeyInfo>>> out;
  for (const auto& [name, kind] : ReferenceSpec::RefKinds()) {
    ReferenceSpec r;
    r.type = kind;
    out.emplace_back(name, DescribeKeys(r));
  }
  return out;
}

// The keys of a disturbance window of each type (an item of the disturbances: list).
std::vector<std::pair<std::string, std::vector<KeyInfo>>> DisturbanceTypes() {
  std::vector<std::pair<std::string, std::vector<KeyInfo>>> out;
  for (const auto& [name, kind] : DisturbanceWindow::Types()) {
    DisturbanceWindow w;
    w.type = kind;
    out.emplace_back(name, DescribeKeys(w));
  }
  return out;
}

// Scenario keys outside the controllers, reference and disturbance items (listed on their own).
std::vector<KeyInfo> ScenarioKeys() {
  std::vector<KeyInfo> keys;
  for (auto& k : DescribeKeys(Scenario{}))
    if (k.key.rfind("controllers.", 0) != 0 && k.key.rfind("reference.", 0) != 0 &&
        k.key.rfind("disturbances[].", 0) != 0)
      keys.push_back(std::move(k));
  return keys;
}

std::string TextKeys(const std::vector<KeyInfo>& keys, const std::string& indent) {
  std::string s;
  for (const auto& k : keys) {
    if (k.type == "list" || k.type == "points") {
      s += indent + k.key + ": " + k.type + "\n";
      continue;
    }
    s += indent + k.key + " = " + (k.type == "string" ? "\"" + k.value + "\"" : k.value);
    if (!k.unit.empty()) s += " [" + k.unit + "]";
    if (!k.range.empty()) s += " (" + k.range + ")";
    if (!k.choices.empty()) {
      std::string c;
      for (const auto& n : k.choices) c += (c.empty() ? "" : " | ") + n;
      s += " (" + c + ")";
    }
    if (!k.note.empty()) s += "  " + k.note;
    s += "\n";
  }
  return s;
}

// The index registry (indices.h): what the report tools read an index's name, label, unit,
// better side, span, place in metrics.json and table column from.
nlohmann::json IndicesJson() {
  auto out = nlohmann::json::array();
  for (const auto& x : Indices()) {
    auto path = nlohmann::json::array();
    for (std::size_t at = 0; at <= x.path.size();) {
      const std::size_t slash = std::min(x.path.find('/', at), x.path.size());
      path.push_back(x.path.substr(at, slash - at));
      at = slash + 1;
    }
    const auto has = [&](unsigned output) { return (x.outputs & output) != 0; };
    out.push_back({{"name", x.name},
                   {"label", x.label},
                   {"phrase", x.phrase},
                   {"unit", x.unit},
                   {"lower_is_better", x.better == Better::kNone ? nlohmann::json(nullptr)
                                                                 : nlohmann::json(x.better == Better::kLower)},
                   {"span", x.span == Span::kSettled ? "settled" : "run"},
                   {"from", SpanStart(x)},
                   {"path", path},
                   {"described", x.described},
                   {"integer", x.integer},
                   {"metrics_json", has(kMetricsJson)},
                   {"window", has(kMetricsJson) && x.span == Span::kRun},
                   {"results_jsonl", has(kResultsLine)},
                   {"results_window", has(kResultsWindow)},
                   {"table_column", has(kTable) ? nlohmann::json(x.column) : nlohmann::json(nullptr)},
                   {"report", has(kReport)},
                   {"report_table", has(kReportTable)},
                   {"unset", x.unset}});
  }
  return out;
}

}  // namespace

nlohmann::json ListJson() {
  nlohmann::json j;
  j["controllers"] = nlohmann::json::array();
  for (const auto& c : ControllerInfos())
    j["controllers"].push_back({{"name", c.name}, {"label", c.label}, {"color", c.color}, {"summary", c.summary},
                                {"tuned", c.tuned}, {"keys", Keys(c.keys)}});
  j["plants"] = nlohmann::json::array();
  for (const auto& p : PlantInfos())
    j["plants"].push_back({{"name", p.name}, {"summary", p.summary}, {"keys", p.keys}});
  j["model_contract"] = ModelContract();
  j["references"] = nlohmann::json::array();
  for (const auto& [name, keys] : ReferenceTypes()) j["references"].push_back({{"type", name}, {"keys", Keys(keys)}});
  j["disturbances"] = nlohmann::json::array();
  for (const auto& [name, keys] : DisturbanceTypes())
    j["disturbances"].push_back({{"type", name}, {"keys", Keys(keys)}});
  j["scenario"] = Keys(ScenarioKeys());
  j["indices"] = IndicesJson();
  return j;
}

std::string ListText() {
  std::string s = "Controllers (controllers.NAME.KEY in a scenario; display order):\n";
  for (const auto& c : ControllerInfos()) {
    s += "\n  " + c.name + "  " + c.label + ": " + c.summary + "\n";
    s += TextKeys(c.keys, "    ");
  }
  s += "\nPlants (plant.type):\n";
  for (const auto& p : PlantInfos()) {
    std::string keys;
    for (const auto& k : p.keys) keys += (keys.empty() ? "" : ", ") + k;
    s += "  " + p.name + "  " + p.summary + " (keys: " + keys + ")\n";
  }
  s += "\nThe MuJoCo plant's model (plant.model; models/README.md, \"The model contract\"):\n";
  for (const auto& item : ModelContract()) s += "  - " + item + "\n";
  s += "\nReference types (reference.type):\n";
  for (const auto& [name, keys] : ReferenceTypes()) s += "\n  " + name + "\n" + TextKeys(keys, "    reference.");
  s += "\nDisturbance window types (an item of disturbances:, its type):\n";
  for (const auto& [name, keys] : DisturbanceTypes()) s += "\n  " + name + "\n" + TextKeys(keys, "    ");
  s += "\nOther scenario keys:\n" + TextKeys(ScenarioKeys(), "  ");
  return s;
}

}  // namespace wmr
