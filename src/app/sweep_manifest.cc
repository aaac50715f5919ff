#include "sweep_manifest.h"

#include <algorithm>
#include <iterator>
#include <set>
#include <stdexcept>
#include <utility>

#include "controller_registry.h"
#include "fnv1a.h"
#include "plants.h"
#include "regular_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr::sweep {

namespace {

const char* const kKinds[] = {"uniform", "normal", "choice", "levels", "draw_index"};
const char* const kModes[] = {"absolute", "relative", "offset"};

// sweep.json's vary: each item as drawn, with the base value of each relative or offset key, so
// that a line's sets can be drawn again from sweep.json alone (VaryFromJson).
json VaryJson(const std::vector<VaryItem>& vary, const BaseValues& base) {
  json out = json::array();
  for (const auto& v : vary) {
    json j{{"keys", v.keys}, {"mode", kModes[static_cast<int>(v.mode)]}};
    const char* kind = kKinds[static_cast<int>(v.kind)];
    if (v.kind == VaryItem::Kind::kChoice || v.kind == VaryItem::Kind::kLevels) j[kind] = v.choices;
    else if (v.kind == VaryItem::Kind::kDrawIndex) j[kind] = v.first;
    else j[kind] = {v.a, v.b};
    if (v.mode != VaryItem::Mode::kAbsolute) {
      j["base"] = json::array();
      for (const auto& key : v.keys) j["base"].push_back(base.count(key) ? json(base.at(key)) : json(nullptr));
    }
    out.push_back(j);
  }
  return out;
}

// The vary items and base values of a sweep.json's vary (VaryJson's inverse). Throws
// std::runtime_error naming the item that is not of that shape.
std::vector<VaryItem> VaryFromJson(const json& vary, BaseValues& base, const std::string& where) {
  std::vector<VaryItem> items;
  for (std::size_t i = 0; vary.is_array() && i < vary.size(); ++i) {
    const json& j = vary[i];
    auto bad = [&] { return std::runtime_error(where + ": vary[" + std::to_string(i) + "] is not of the shape wmr writes"); };
    VaryItem item;
    if (!j.is_object() || !j.contains("keys") || !j["keys"].is_array() || !j.contains("mode")) throw bad();
    for (const auto& k : j["keys"]) item.keys.push_back(k.is_string() ? k.get<std::string>() : throw bad());
    const auto mode = std::find(std::begin(kModes), std::end(kModes), j["mode"].is_string() ? j["mode"].get<std::string>() : "");
    if (mode == std::end(kModes)) throw bad();
    item.mode = static_cast<VaryItem::Mode>(mode - std::begin(kModes));
    int kinds = 0;
    for (int k = 0; k < static_cast<int>(std::size(kKinds)); ++k) {
      if (!j.contains(kKinds[k])) continue;
      ++kinds;
      item.kind = static_cast<VaryItem::Kind>(k);
      const json& v = j[kKinds[k]];
      if (item.kind == VaryItem::Kind::kDrawIndex) {
        if (!v.is_number_unsigned()) throw bad();
        item.first = v.get<std::uint64_t>();
        continue;
      }
      if (!v.is_array() || v.empty()) throw bad();
      if (item.kind == VaryItem::Kind::kChoice || item.kind == VaryItem::Kind::kLevels) {
        for (const auto& c : v) item.choices.push_back(c.is_string() ? c.get<std::string>() : throw bad());
      } else if (v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
        throw bad();
      } else {
        item.a = v[0].get<double>();
        item.b = v[1].get<double>();
      }
    }
    if (kinds != 1) throw bad();
    if (item.mode != VaryItem::Mode::kAbsolute) {
      const json b = j.value("base", json());
      if (!b.is_array() || b.size() != item.keys.size()) throw bad();
      for (std::size_t k = 0; k < b.size(); ++k)
        if (b[k].is_number()) base[item.keys[k]] = b[k].get<double>();
    }
    items.push_back(std::move(item));
  }
  return items;
}

}  // namespace

std::size_t IndexIn(const json& list, const json& name) {
  for (std::size_t i = 0; i < list.size(); ++i)
    if (list[i] == name) return i;
  return list.size();
}

json Manifest(const SweepSpec& spec, const std::string& base_resolved, const BaseValues& base,
              const std::vector<std::string>& models, int shard, int shards,
              const std::vector<std::string>& overlays) {
  json m = {{"sweep", spec.name},         {"seed", spec.seed},       {"draws", spec.draws},
            {"base", spec.base},          {"base_scenario_fnv1a64", Fnv1a64().Add(base_resolved).Hex()},
            {"sets", spec.sets},          {"vary", VaryJson(spec.vary, base)},
            {"models_fnv1a64", models},
            {"controllers", spec.controllers}, {"plants", spec.plants}, {"shard", shard}, {"shards", shards}};
  if (!overlays.empty()) m["overlays"] = overlays;
  return m;
}

ManifestSweep SweepOfManifest(const json& m, const std::string& where) {
  ManifestSweep ms;
  ms.spec.file = where;
  ms.spec.name = m["sweep"].get<std::string>();
  ms.spec.seed = m["seed"].get<std::uint64_t>();
  ms.spec.draws = m["draws"].get<int>();
  for (const auto& s : m.value("sets", json::array()))
    ms.spec.sets.push_back(s.is_string() ? s.get<std::string>() : throw std::runtime_error(where + ": sets must be strings"));
  ms.spec.vary = VaryFromJson(m.value("vary", json()), ms.base, where);
  return ms;
}

std::string Differences(const json& a, const json& b) {
  std::string d;
  std::set<std::string> named;
  for (const auto* m : {&a, &b})
    for (auto it = m->begin(); it != m->end(); ++it) {
      const bool differs = !a.contains(it.key()) || !b.contains(it.key()) || a[it.key()] != b[it.key()];
      if (differs && named.insert(it.key()).second) {
        d += (d.empty() ? "" : ", ") + it.key();
        if (it.key() == "models_fnv1a64") d += " (the MuJoCo model's files: edited in between?)";
        if (it.key() == "base_scenario_fnv1a64") d += " (the resolved base scenario)";
      }
    }
  return d.empty() ? "nothing" : d;
}

json ReadManifest(const fs::path& path) {
  json m = json::parse(ReadRegularFile(path.string(), {kMaxManifestBytes, true}), nullptr, false);
  if (!m.is_object()) throw std::runtime_error(path.string() + ": not a sweep manifest");
  for (const char* k : {"draws", "shard", "shards"})
    if (!m.contains(k) || !m[k].is_number_integer()) throw std::runtime_error(path.string() + ": '" + k + "' is not a whole number");
  if (!m.contains("sweep") || !m["sweep"].is_string() || !m.contains("seed") || !m["seed"].is_number_unsigned())
    throw std::runtime_error(path.string() + ": 'sweep' or 'seed' missing");
  if (!m.contains("controllers") || !m["controllers"].is_array() || !m.contains("plants") || !m["plants"].is_array())
    throw std::runtime_error(path.string() + ": 'controllers' and 'plants' must be lists");
  // of names wmr knows, each once: the runs of a sweep stay as many as a real one can have
  for (const auto& [field, known] : {std::make_pair("controllers", ControllerNames()), std::make_pair("plants", PlantNames())})
    for (std::size_t i = 0; i < m[field].size(); ++i)
      if (!m[field][i].is_string() || std::find(known.begin(), known.end(), m[field][i].get<std::string>()) == known.end() ||
          IndexIn(m[field], m[field][i]) != i)
        throw std::runtime_error(path.string() + ": '" + field + "' must name known " + field + ", each once");
  const long long draws = m["draws"].get<long long>(), shard = m["shard"].get<long long>(),
                  shards = m["shards"].get<long long>();
  if (draws < 0 || draws > kMaxDraws || shards < 1 || shards > 100000 || shard < 0 || shard >= shards)
    throw std::runtime_error(path.string() + ": draws, shard or shards out of range");
  return m;
}

std::string EarlierManifest(const json& m, const std::string& dir) {
  if (!m.is_object() || m.contains("models_fnv1a64")) return "";
  return dir + " was written by an earlier wmr, whose sweep.json does not identify the model files and whose "
               "lines may count a model it could not read as failed runs: its lines are not mixed with new ones";
}

}  // namespace wmr::sweep
