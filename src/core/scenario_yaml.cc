// Scenario files: the document (yaml_text), its overrides, the keys every struct lists in its
// Serialize (read and written by yaml_archive.h), the checks across sections, the model check.
#include "scenario_yaml.h"

#include <yaml-cpp/yaml.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "controller_registry.h"
#include "plant_list.h"
#include "list.h"  // every controller: Scenario::Serialize
#include "yaml_archive.h"

namespace wmr {

// ---------------------------------------------------------------------------------------------
// problems

std::string Problem::ToString() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

namespace {
std::string JoinProblems(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps) s += (s.empty() ? "" : "\n") + p.ToString();
  return s;
}
}  // namespace

namespace {
// Set once, by a static initializer of the app layer; constant-initialized, so it is null
// before any dynamic initialization runs.
ModelCheck g_model_check = nullptr;
}  // namespace

void SetModelCheck(ModelCheck check) { g_model_check = check; }

ConfigError::ConfigError(std::vector<Problem> problems)
    : std::runtime_error(JoinProblems(problems)), problems_(std::move(problems)) {}

long StepRatio(double period, double step) {
  if (!(period > 0) || !(step > 0)) return 0;
  const double r = period / step;
  // beyond 2^52 doubles are not whole-number exact and the cast to long would overflow
  if (!(r <= 0x1p52)) return 0;
  const double n = std::round(r);
  if (n < 1 || std::abs(r - n) > 1e-9 * n) return 0;
  return static_cast<long>(n);
}

namespace {

// ---------------------------------------------------------------------------------------------
// cross-field checks

void CrossCheck(const Scenario& s, Ctx& ctx) {
  auto add = [&](const std::string& key, const std::string& msg) {
    ctx.Add(key, nullptr, msg);
  };
  const TimeSpec& t = s.time;
  // counts the runner allocates and loops over, bounded before any whole-multiple check (whose
  // StepRatio is 0 beyond 2^52 and would give a misleading message)
  bool counts_ok = true;
  auto count = [&](const char* key, double num, double den, const char* what, double limit) {
    if (!(num > 0) || !(den > 0)) return;
    const double n = num / den;
    if (n > limit) {
      add(key, std::string("gives ") + FormatCount(n) + " " + what + ", more than the limit " + FormatCount(limit));
      counts_ok = false;
    }
  };
  count("time.duration", t.duration, t.physics_step, "physics steps (time.duration / time.physics_step)", kMaxPhysicsSteps);
  count("time.duration", t.duration, t.log_period, "log rows (time.duration / time.log_period)", kMaxLogRows);
  count("time.control_period", t.control_period, t.physics_step,
        "physics steps (time.control_period / time.physics_step)", kMaxPhysicsSteps);
  count("time.log_period", t.log_period, t.physics_step, "physics steps (time.log_period / time.physics_step)",
        kMaxPhysicsSteps);
  if (counts_ok && t.physics_step > 0 && t.control_period > 0 && StepRatio(t.control_period, t.physics_step) == 0)
    add("time.control_period", "must be a whole multiple of time.physics_step (" +
                                   FormatDouble(t.physics_step) + "), got " + FormatDouble(t.control_period));
  if (counts_ok && t.physics_step > 0 && t.log_period > 0 && StepRatio(t.log_period, t.physics_step) == 0)
    add("time.log_period", "must be a whole multiple of time.physics_step (" +
                               FormatDouble(t.physics_step) + "), got " + FormatDouble(t.log_period));
  if (counts_ok && t.physics_step > 0 && t.duration > 0 && StepRatio(t.duration, t.physics_step) == 0)
    add("time.duration", "must be a whole multiple of time.physics_step (" +
                             FormatDouble(t.physics_step) + "), got " + FormatDouble(t.duration));

  const ReferenceSpec& r = s.reference;
  if (r.type == RefKind::kWaypoints) {
    if (r.points.size() < 2) {
      add("reference.points", "needs at least two points");
    } else {
      double len = 0;
      for (std::size_t i = 1; i < r.points.size(); ++i) {
        const double l = std::hypot(r.points[i][0] - r.points[i - 1][0], r.points[i][1] - r.points[i - 1][1]);
        if (!(l > 0)) add("reference.points", "points " + std::to_string(i - 1) + " and " + std::to_string(i) + " coincide");
        len += l;
      }
      if (r.speed > 0 && len / r.speed < t.duration)
        add("time.duration", "the waypoint path ends at t = " + FormatDouble(len / r.speed) +
                                 " s (length " + FormatDouble(len) + " m at reference.speed), before the run ends");
    }
  }

  const auto names = ControllerNames();
  if (IsPythonController(s.controller)) {
    if (const std::string why = PythonControllerProblem(s.controller); !why.empty()) add("controller", why);
  } else if (std::find(names.begin(), names.end(), s.controller) == names.end()) {
    std::string valid;
    for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
    add("controller", "unknown controller '" + s.controller + "' (valid: " + valid + ")");
  }
  if (!FindPlant(s.plant.type))
    add("plant.type", "unknown plant '" + s.plant.type + "' (valid: " + PlantNamesText() + ")");
  const bool contact = IsContactPlant(s.plant.type);
  if (contact && !s.plant.model.empty() && !ValidUtf8(s.plant.model)) {
    // the resolved scenario.yaml records the absolute path, as UTF-8 text: a replay must find it
    add("plant.model", "the path '" + s.plant.model + "' is not valid UTF-8 (the run's scenario.yaml records it: "
                       "rename the folder)");
  } else if (contact && !s.plant.model.empty()) {
    struct stat st;
    if (::stat(s.plant.model.c_str(), &st) != 0 || (S_ISREG(st.st_mode) && ::access(s.plant.model.c_str(), R_OK) != 0))
      add("plant.model", "cannot read the model file '" + s.plant.model + "': " + std::strerror(errno));
    else if (!S_ISREG(st.st_mode))
      add("plant.model", "the model file '" + s.plant.model + "' is not a regular file");
  }
  if (ValidUtf8(s.name))  // else Str has said so
    if (const std::string why = NameProblem(s.name); !why.empty()) add("name", why);
}

// The model itself, once everything it depends on is valid; with robot.from_model its robot
// replaces the scenario's (a key the file or an override sets must say the same).
void ApplyModel(Scenario& s, Ctx& ctx) {
  if ((!IsContactPlant(s.plant.type) && !s.robot.from_model) || !ctx.problems.empty()) return;
  if (!g_model_check) {
    if (s.robot.from_model) ctx.Add("robot.from_model", nullptr, "needs the MuJoCo model check, which this program lacks");
    return;
  }
  const ModelFacts facts = g_model_check(s);
  for (const auto& [key, msg] : facts.problems) ctx.Add(key, nullptr, msg);
  if (!facts.derived || !facts.problems.empty()) return;
  struct Derived {
    const char* key;
    double RobotParams::*field;
    const char* unit;
  };
  for (const Derived& k : {Derived{"mass", &RobotParams::mass, "kg"}, Derived{"inertia", &RobotParams::inertia, "kg m^2"},
                           Derived{"wheel_radius", &RobotParams::wheel_radius, "m"},
                           Derived{"half_track", &RobotParams::half_track, "m"},
                           Derived{"com_offset", &RobotParams::com_offset, "m"}}) {
    const std::string path = std::string("robot.") + k.key;
    const double given = s.robot.*k.field, model = facts.robot.*k.field;
    if (ctx.lines.count(path) && std::abs(given - model) > 1e-9 * std::max(1.0, std::abs(model)))
      ctx.Add(path, nullptr, "is " + FormatDouble(given) + " " + k.unit + ", but robot.from_model takes the model's " +
                                 FormatDouble(model) + " " + k.unit + " (leave the key out)", "robot.from_model");
    s.robot.*k.field = model;
  }
}

// ---------------------------------------------------------------------------------------------
// overrides

void ApplyOverride(YAML::Node& root, const std::string& spec, Ctx& ctx) {
  const std::string origin = "--set " + spec;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) {
    ctx.Add(Problem{origin, 0, "", "expected KEY=VALUE (e.g. time.duration=5)"});
    return;
  }
  const std::string key = spec.substr(0, eq), text = spec.substr(eq + 1);
  auto bad = [&](const std::string& k, const std::string& msg) { ctx.Add(Problem{origin, 0, k, msg}); };
  if (!ValidUtf8(spec)) return bad(key, "not valid UTF-8");
  std::vector<std::string> parts;  // by hand: getline would drop a trailing empty segment
  for (std::size_t b = 0;;) {
    const std::size_t dot = key.find('.', b);
    parts.push_back(key.substr(b, dot == std::string::npos ? std::string::npos : dot - b));
    if (dot == std::string::npos) break;
    b = dot + 1;
  }
  for (const auto& part : parts)
    if (part.empty()) return bad(key, "empty key segment");
  YAML::Node value;
  try {
    value = LoadBounded(text);
  } catch (const YAML::Exception& e) {
    return bad(key, "value is not valid YAML: " + e.msg);
  } catch (const TooManyNodes& e) {
    return bad(key, e.Message());
  }
  bool value_ok = true;
  const bool bounded = WalkTree(value, key, [&](const std::string& path, const YAML::Mark&, const std::string& msg) {
    bad(path, msg);
    value_ok = false;
  });
  if (!bounded) return bad(key, TooManyNodes{0, true}.Message());
  if (!value_ok) return;

  YAML::Node cur = root;
  std::string path, created;  // created: the first mapping key this override adds
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    const bool index = part.find_first_not_of("0123456789") == std::string::npos;
    if (index && cur.IsSequence()) {
      std::size_t k = 0;
      const auto res = std::from_chars(part.data(), part.data() + part.size(), k);
      path += "[" + part + "]";
      if (res.ec != std::errc() || k >= cur.size())
        return bad(key, "list index out of range (the list has " + std::to_string(cur.size()) + " items)");
      if (last) {
        cur[k] = value;
      } else {
        YAML::Node next = cur[k];
        cur.reset(next);
      }
      continue;
    }
    path += (path.empty() ? "" : ".") + part;
    if (cur.IsDefined() && !cur.IsNull() && !cur.IsMap())
      return bad(key, "'" + path + "' is inside a value that is not a mapping");
    if (created.empty() && !cur[part].IsDefined()) created = path;
    if (last) {
      cur[part] = value;
    } else {
      YAML::Node next = cur[part];
      if (!next.IsDefined() || next.IsNull()) {
        // an index into a list the scenario does not have (no disturbances: at all) names no item
        const std::string& sub = parts[i + 1];
        if (sub.find_first_not_of("0123456789") == std::string::npos)
          return bad(key, "'" + path + "' is not a list in this scenario, so it has no item " + sub +
                              " (set the whole list: --set '" + path + "=[{...}]')");
        cur[part] = YAML::Node(YAML::NodeType::Map);
        next.reset(cur[part]);
      }
      cur.reset(next);
    }
  }
  ctx.overrides[path] = spec;
  // an unknown key this override made up (bogus in bogus.key=1) is its problem, not the file's
  if (!created.empty()) ctx.created.emplace(created, spec);
}

// ---------------------------------------------------------------------------------------------
// overlays

// `over` into `base`: a mapping into a mapping key by key, anything else replaces (the overlay's
// key and value nodes go in, with their marks). Records the paths the overlay supplies.
void MergeOverlay(YAML::Node base, const YAML::Node& over, const std::string& path, const std::string& file,
                  Ctx& ctx) {
  for (auto it = over.begin(); it != over.end(); ++it) {
    const YAML::Node key = it->first, value = it->second;
    if (!key.IsScalar()) {
      ctx.Add(Problem{file, key.Mark().line + 1, path, "expected a plain key"});
      continue;
    }
    const std::string p = path.empty() ? key.Scalar() : path + "." + key.Scalar();
    const YAML::Node& lookup = base;  // a const lookup adds nothing
    if (const YAML::Node old = lookup[key.Scalar()]; value.IsMap() && old.IsDefined() && old.IsMap()) {
      MergeOverlay(old, value, p, file, ctx);
      continue;
    }
    base.remove(key.Scalar());
    base.force_insert(key, value);
    // replaced whole: what an earlier overlay put under it is gone
    for (auto o = ctx.overlaid.lower_bound(p); o != ctx.overlaid.end() && o->first.rfind(p, 0) == 0;)
      o = o->first.size() == p.size() || o->first[p.size()] == '.' || o->first[p.size()] == '[' ? ctx.overlaid.erase(o)
                                                                                                   : std::next(o);
    ctx.overlaid[p] = file;
    if (key.Mark().line >= 0) ctx.lines[p] = key.Mark().line + 1;
  }
}

void ApplyOverlay(YAML::Node& root, const std::string& file, Ctx& ctx) {
  Ctx own;  // the overlay's document problems (malformed, duplicate keys) name the overlay
  own.file = file;
  YAML::Node over = LoadDocument(ReadConfigFile(file), own);
  ctx.problems.insert(ctx.problems.end(), own.problems.begin(), own.problems.end());
  if (!over.IsDefined() || over.IsNull()) return;  // an empty overlay changes nothing
  if (!over.IsMap()) {
    ctx.Add(Problem{file, over.Mark().line + 1, "", "an overlay is a mapping of sections at the top level"});
    return;
  }
  MergeOverlay(root, over, "", file, ctx);
}

// The overlay that supplied `path` (or a section holding it); empty when none did.
std::string OverlayOf(const Ctx& ctx, const std::string& path) {
  for (const auto& [k, file] : ctx.overlaid)
    if (path == k || path.rfind(k + ".", 0) == 0) return file;
  return {};
}

// Whether `path` was set (or replaced with its section) by an override.
bool FromOverride(const Ctx& ctx, const std::string& path) {
  for (const auto* origins : {&ctx.overrides, &ctx.created})
    for (const auto& kv : *origins)
      if (path == kv.first || path.rfind(kv.first + ".", 0) == 0) return true;
  return false;
}

// Absolute and lexically normal, relative paths taken against `dir` (empty: the current one),
// so a resolved scenario names the same file from any directory.
std::string AbsolutePath(const std::string& path, const std::string& dir) {
  namespace fs = std::filesystem;
  fs::path p(path);
  if (p.is_relative() && !dir.empty()) p = fs::path(dir) / p;
  std::error_code ec;
  const fs::path abs = fs::absolute(p, ec);
  return ec ? path : abs.lexically_normal().string();
}

std::string Folder(const std::string& file) { return std::filesystem::path(file).parent_path().string(); }

}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& file,
                       const std::vector<std::string>& overrides, const std::vector<std::string>& overlays) {
  Ctx ctx;
  ctx.file = file;
  YAML::Node root = LoadDocument(text, ctx);
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw ConfigError({Problem{file, root.Mark().line + 1, "", "expected a mapping of sections at the top level"}});
  for (const auto& o : overlays) ApplyOverlay(root, o, ctx);
  for (const auto& o : overrides) ApplyOverride(root, o, ctx);
  // an override into a node the file shares through an alias shows up everywhere it is used
  if ((!overrides.empty() || !overlays.empty()) && !WalkTree(root, "", nullptr))
    throw ConfigError({Problem{file, 0, "", TooManyNodes{0, true}.Message() + " once the overlays and overrides are applied"}});

  Scenario s;
  Reader reader(ctx, root, "");
  s.Serialize(reader);
  reader.Finish();
  if (!s.plant.model.empty()) {
    const std::string overlay = OverlayOf(ctx, "plant.model");
    s.plant.model = AbsolutePath(s.plant.model, FromOverride(ctx, "plant.model") ? ""
                                                : Folder(overlay.empty() ? file : overlay));
  }
  CrossCheck(s, ctx);
  ApplyModel(s, ctx);
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(), [](const Problem& a, const Problem& b) {
    return a.file != b.file ? a.file < b.file : a.line < b.line;
  });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return s;
}

Scenario LoadScenarioFile(const std::string& path, const std::vector<std::string>& overrides,
                          const std::vector<std::string>& overlays) {
  return ParseScenario(ReadConfigFile(path), path, overrides, overlays);
}

std::string EmitScenario(const Scenario& scenario) {
  Scenario s = scenario;  // Serialize takes non-const references
  YAML::Emitter out;
  out << YAML::BeginMap;
  Writer w(out);
  s.Serialize(w);
  out << YAML::EndMap;
  if (IsPythonController(s.controller))  // only Python can run it again
    return "# Fully resolved scenario written by wmr, run with " + DescribePythonController(s.controller) +
           ": Python runs it again (wmr.run(scenario, controller=...)); `wmr run` with --controller NAME.\n" +
           out.c_str() + "\n";
  return std::string("# Fully resolved scenario written by wmr; `wmr run` accepts it back.\n") +
         out.c_str() + "\n";
}

}  // namespace wmr
