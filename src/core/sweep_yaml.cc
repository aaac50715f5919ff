// Sweep files (sweep_spec.h): read with the scenario loader's archive, every problem reported.
#include <algorithm>
#include <limits>
#include <map>

#include "controller_registry.h"
#include "plant_list.h"
#include "sweep_spec.h"
#include "yaml_archive.h"

namespace wmr {

namespace {

const std::string kControllers = "controllers.", kPattern = "controllers.*.";

bool IsPattern(const std::string& key) { return key.rfind(kPattern, 0) == 0; }

// `*` is the whole controller segment, with a key below it, or nowhere.
std::string WildcardProblem(const std::string& key) {
  if (key.find('*') == std::string::npos) return "";
  if (IsPattern(key) && key.size() > kPattern.size() && key.find('*', kPattern.size()) == std::string::npos) return "";
  return "'" + key + "': '*' may stand only for the whole controller segment, as in controllers.*.switching.type";
}

// The path of keys[k] of vary item i, as the file spells it.
std::string KeyPath(std::size_t i, const VaryItem& item, std::size_t k) {
  const std::string at = "vary[" + std::to_string(i) + "]." + item.keys_field;
  return item.keys_field == "key" ? at : at + "[" + std::to_string(k) + "]";
}

// Why a sweep cannot set `key` itself (empty if it can): the controller and the plant of a run are
// the sweep's lists, the run's own override would be silently replaced.
std::string OwnKeyProblem(const std::string& key) {
  if (key == "controller") return "'controller' is the sweep's controllers: list (each draw runs every one): name them there";
  if (key == "plant.type") return "'plant.type' is the sweep's plants: list (each draw runs every one): name them there";
  return "";
}

// Each vary item's line and each key's; an empty key, a misplaced `*`, a key the sweep owns.
void NoteVaryLines(Ctx& ctx, const YAML::Node& root, SweepSpec& sw) {
  // an item that is not a mapping was left out with its problem: the indices would not match
  if (sw.vary.empty() || !root["vary"].IsSequence() || root["vary"].size() != sw.vary.size()) return;
  for (std::size_t i = 0; i < sw.vary.size(); ++i) {
    VaryItem& item = sw.vary[i];
    const std::string at = "vary[" + std::to_string(i) + "]";
    item.line = ctx.LineOf(at);
    const YAML::Node items = root["vary"], entry = items[i], field = entry[item.keys_field];
    if (item.keys.empty() && (entry["key"].IsDefined() || entry["keys"].IsDefined()))
      ctx.Add({sw.file, ctx.LineOf(at + "." + item.keys_field), at + "." + item.keys_field,
               item.keys_field == "key" ? "the key is empty" : "needs at least one key"});
    for (std::size_t k = 0; k < item.keys.size(); ++k) {
      const bool listed = field.IsSequence() && k < field.size() && field[k].Mark().line >= 0;
      item.key_lines.push_back(listed ? field[k].Mark().line + 1 : ctx.LineOf(at + "." + item.keys_field));
      std::string why = item.keys[k].empty() ? "the key is empty" : WildcardProblem(item.keys[k]);
      if (why.empty()) why = OwnKeyProblem(item.keys[k]);
      if (!why.empty()) ctx.Add({sw.file, item.key_lines[k], KeyPath(i, item, k), why});
    }
  }
}

// The number of factorial cells of the levels items, capped just above `cap` (no overflow).
long long LevelCells(const SweepSpec& spec, long long cap) {
  long long cells = 1;
  for (const auto& item : spec.vary)
    if (item.kind == VaryItem::Kind::kLevels && !item.choices.empty())
      cells = std::min(cap + 1, cells * static_cast<long long>(item.choices.size()));
  return cells;
}

// One vary item: its keys and exactly one distribution.
void ReadVaryItem(Reader& v, VaryItem& item) {
  if (v.Has("key") == v.Has("keys")) {
    v.ctx().Add(v.path(), nullptr, "give either key or keys");
  }
  std::string one;
  v.Str("key", one);
  if (v.Has("key")) item.keys_field = "key";
  if (!one.empty()) item.keys = {one};
  v.Scalars("keys", item.keys);
  const int kinds = v.Has("uniform") + v.Has("normal") + v.Has("choice") + v.Has("levels") + v.Has("draw_index");
  if (kinds != 1)
    v.ctx().Add(v.path(), nullptr,
                "give exactly one of uniform: [lo, hi], normal: [mean, std], choice: [...], levels: [...], draw_index: N");
  std::vector<double> ab;
  if (v.Numbers("uniform", ab, 2)) {
    item.kind = VaryItem::Kind::kUniform;
    item.a = ab[0];
    item.b = ab[1];
    if (ab[1] < ab[0]) v.ctx().Add(v.path() + ".uniform", nullptr, "upper bound below lower bound");
  }
  if (v.Numbers("normal", ab, 2)) {
    item.kind = VaryItem::Kind::kNormal;
    item.a = ab[0];
    item.b = ab[1];
    if (ab[1] < 0) v.ctx().Add(v.path() + ".normal", nullptr, "standard deviation must be >= 0");
  }
  if (v.Scalars("choice", item.choices)) {
    item.kind = VaryItem::Kind::kChoice;
    if (item.choices.empty()) v.ctx().Add(v.path() + ".choice", nullptr, "needs at least one value");
  }
  if (v.Scalars("levels", item.choices)) {
    item.kind = VaryItem::Kind::kLevels;
    if (item.choices.empty()) v.ctx().Add(v.path() + ".levels", nullptr, "needs at least one value");
  }
  if (v.Has("draw_index")) {
    item.kind = VaryItem::Kind::kDrawIndex;
    v.Seed("draw_index", item.first);
  }
  static const Names<VaryItem::Mode> modes = {{"absolute", VaryItem::Mode::kAbsolute},
                                              {"relative", VaryItem::Mode::kRelative},
                                              {"offset", VaryItem::Mode::kOffset}};
  v.Enum("mode", item.mode, modes);
  if (item.kind != VaryItem::Kind::kUniform && item.kind != VaryItem::Kind::kNormal &&
      item.mode != VaryItem::Mode::kAbsolute)
    v.ctx().Add(v.path() + ".mode", nullptr, "choice, levels and draw_index values are absolute");
  if (item.kind == VaryItem::Kind::kDrawIndex && item.first > std::numeric_limits<std::uint64_t>::max() - 10000000)
    v.ctx().Add(v.path() + ".draw_index", nullptr, "leaves no room for the draws' integers");
}

// Each fixed override's line; one the sweep owns is refused (a malformed one is the scenario
// loader's to name, at this line).
void NoteSetLines(Ctx& ctx, const YAML::Node& root, SweepSpec& sw) {
  if (sw.sets.empty()) return;  // (then the document may not be a mapping at all)
  const YAML::Node sets = root["sets"];
  for (std::size_t k = 0; k < sw.sets.size(); ++k) {
    const bool listed = sets.IsSequence() && k < sets.size() && sets[k].Mark().line >= 0;
    sw.set_lines.push_back(listed ? sets[k].Mark().line + 1 : ctx.LineOf("sets"));
    const std::string key = sw.sets[k].substr(0, sw.sets[k].find('='));
    if (const std::string why = OwnKeyProblem(key); !why.empty())
      ctx.Add({sw.file, sw.set_lines[k], "sets[" + std::to_string(k) + "]", why});
  }
}

// Keys whose values are file paths (a scenario file takes its plant.model against its own folder).
bool IsPathKey(const std::string& key) { return key == "plant.model"; }

// A relative path named by the file `file`, taken against that file's folder; an absolute or
// empty one (empty: the default model) as it is.
std::string AgainstFolderOf(const std::string& file, const std::string& value) {
  if (value.empty() || value[0] == '/') return value;
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? value : file.substr(0, slash + 1) + value;
}

// The paths a sweep file's sets and choice or levels items give path keys, taken against the
// sweep file's folder as its base is: else they followed the current folder, and a sweep run
// from elsewhere silently used that folder's files (issue 40). An item whose one value goes to a
// path key and to another key is refused: the other key would get a path it did not name.
void ResolvePathValues(Ctx& ctx, SweepSpec& sw) {
  for (auto& set : sw.sets) {
    const auto eq = set.find('=');
    if (eq != std::string::npos && IsPathKey(set.substr(0, eq)))
      set = set.substr(0, eq + 1) + AgainstFolderOf(sw.file, set.substr(eq + 1));
  }
  for (std::size_t v = 0; v < sw.vary.size(); ++v) {
    VaryItem& item = sw.vary[v];
    if (item.kind != VaryItem::Kind::kChoice && item.kind != VaryItem::Kind::kLevels) continue;
    const auto paths = std::count_if(item.keys.begin(), item.keys.end(), IsPathKey);
    if (paths == 0) continue;
    if (paths != static_cast<long>(item.keys.size())) {
      ctx.Add({sw.file, item.line, "vary[" + std::to_string(v) + "]",
               "one value for a file path (plant.model) and for another key: its values are paths taken "
               "against the sweep file's folder; vary them in items of their own"});
      continue;
    }
    for (auto& choice : item.choices) choice = AgainstFolderOf(sw.file, choice);
  }
}

}  // namespace

std::size_t LevelOf(const SweepSpec& spec, std::size_t item, int index) {
  long long stride = 1;  // of this item: the product of the later levels items' sizes
  for (std::size_t k = item + 1; k < spec.vary.size(); ++k)
    if (spec.vary[k].kind == VaryItem::Kind::kLevels) stride *= static_cast<long long>(spec.vary[k].choices.size());
  const long long n = static_cast<long long>(spec.vary[item].choices.size());
  return static_cast<std::size_t>((index / stride) % n);
}

std::string LevelsProblem(const SweepSpec& spec) {
  const long long cells = LevelCells(spec, spec.draws);
  if (spec.draws % cells == 0) return "";
  return "draws (" + std::to_string(spec.draws) + ") must be a whole multiple of the " +
         (cells > spec.draws ? "more than " + std::to_string(spec.draws) : std::to_string(cells)) +
         " cells of the levels items (each cell the same number of replicates)";
}

void ExpandControllerKeys(SweepSpec& spec, const std::vector<std::string>& controllers,
                          const std::function<bool(const std::string&)>& has) {
  std::vector<Problem> problems;
  std::map<std::string, std::string> reached;  // key -> the vary key that reached it first
  for (std::size_t i = 0; i < spec.vary.size(); ++i) {
    VaryItem& item = spec.vary[i];
    std::vector<std::string> expanded;
    std::vector<int> lines;
    for (std::size_t k = 0; k < item.keys.size(); ++k) {
      const std::string& key = item.keys[k];
      const std::string where = KeyPath(i, item, k);
      const int line = k < item.key_lines.size() ? item.key_lines[k] : item.line;
      std::vector<std::string> keys;
      if (IsPattern(key)) {
        const std::string rest = key.substr(kPattern.size());
        for (const auto& c : controllers)
          if (has(kControllers + c + "." + rest)) keys.push_back(kControllers + c + "." + rest);
        if (keys.empty())
          problems.push_back({spec.file, line, where, "'" + key + "' matches no controller (none has " + rest + ")"});
      } else {
        keys = {key};
      }
      for (auto& one : keys) {
        const auto [it, fresh] = reached.emplace(one, where);
        if (!fresh)
          problems.push_back({spec.file, line, where,
                              "'" + one + "' is reached twice (first by " + it->second + "): one value per key and draw"});
        expanded.push_back(std::move(one));
        lines.push_back(line);
      }
    }
    item.keys = std::move(expanded);
    item.key_lines = std::move(lines);
  }
  if (!problems.empty()) throw ConfigError(problems);
}

SweepSpec LoadSweepFile(const std::string& path) { return ParseSweepFile(ReadConfigFile(path), path); }

SweepSpec ParseSweepFile(const std::string& text, const std::string& path) {
  Ctx ctx;
  ctx.file = path;
  YAML::Node root = LoadDocument(text, ctx);
  SweepSpec sw;
  sw.file = path;
  Reader r(ctx, root, "");
  r.Str("name", sw.name);
  r.Str("base", sw.base);
  r.Scalars("controllers", sw.controllers);
  r.Scalars("plants", sw.plants);
  r.Int("draws", sw.draws, 1, kMaxDraws);
  r.Seed("seed", sw.seed);
  r.Scalars("sets", sw.sets);
  r.List("vary", sw.vary, ReadVaryItem);
  if (const std::string why = LevelsProblem(sw); !why.empty()) ctx.Add("draws", nullptr, why);
  r.Finish();
  NoteVaryLines(ctx, root, sw);
  NoteSetLines(ctx, root, sw);
  if (sw.base.empty()) ctx.Add("base", nullptr, "the base scenario is required");
  if (ValidUtf8(sw.name))  // else Str has said so
    if (const std::string why = NameProblem(sw.name); !why.empty()) ctx.Add("name", nullptr, why);
  const auto names = ControllerNames();
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  for (const auto& c : sw.controllers)
    if (std::find(names.begin(), names.end(), c) == names.end())
      ctx.Add("controllers", nullptr, "unknown controller '" + c + "' (valid: " + valid + ")");
  for (const auto& p : sw.plants)
    if (!FindPlant(p)) ctx.Add("plants", nullptr, "unknown plant '" + p + "' (valid: " + PlantNamesText() + ")");
  // the base is relative to the sweep file, and so is every path its sets and vary choose
  sw.base = AgainstFolderOf(path, sw.base);
  ResolvePathValues(ctx, sw);
  if (!sw.base.empty()) {
    if (const std::string why = TextProblem(sw.base); !why.empty())  // sweep.json, a JSON file, records it
      ctx.Add("base", nullptr, "the path '" + sw.base + "': " + why + " (sweep.json records it: rename the folder)");
    else if (const std::string why = RegularFileProblem(sw.base, kMaxConfigBytes); !why.empty())
      ctx.Add("base", nullptr, "'" + sw.base + "': " + why);
  }
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return sw;
}

}  // namespace wmr
