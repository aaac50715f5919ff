// Sweep files (sweep_spec.h): read with the scenario loader's archive, every problem reported.
#include <algorithm>

#include "controller_registry.h"
#include "sweep_spec.h"
#include "yaml_archive.h"

namespace wmr {

SweepSpec LoadSweepFile(const std::string& path) {
  const std::string text = ReadConfigFile(path);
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
  r.Int("draws", sw.draws, 1, 10000000);
  r.Seed("seed", sw.seed);
  r.Scalars("sets", sw.sets);
  r.List("vary", sw.vary, [](Reader& v, VaryItem& item) {
    if (v.Has("key") == v.Has("keys")) {
      v.ctx().Add(v.path(), nullptr, "give either key or keys");
    }
    std::string one;
    v.Str("key", one);
    if (!one.empty()) item.keys = {one};
    v.Scalars("keys", item.keys);
    const int kinds = v.Has("uniform") + v.Has("normal") + v.Has("choice");
    if (kinds != 1) v.ctx().Add(v.path(), nullptr, "give exactly one of uniform: [lo, hi], normal: [mean, std], choice: [...]");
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
    static const Names<VaryItem::Mode> modes = {{"absolute", VaryItem::Mode::kAbsolute},
                                                {"relative", VaryItem::Mode::kRelative},
                                                {"offset", VaryItem::Mode::kOffset}};
    v.Enum("mode", item.mode, modes);
    if (item.kind == VaryItem::Kind::kChoice && item.mode != VaryItem::Mode::kAbsolute)
      v.ctx().Add(v.path() + ".mode", nullptr, "choice values are absolute");
  });
  r.Finish();
  for (std::size_t i = 0; i < sw.vary.size(); ++i) sw.vary[i].line = ctx.LineOf("vary[" + std::to_string(i) + "]");
  if (sw.base.empty()) ctx.Add("base", nullptr, "the base scenario is required");
  if (ValidUtf8(sw.name))  // else Str has said so
    if (const std::string why = NameProblem(sw.name); !why.empty()) ctx.Add("name", nullptr, why);
  const auto names = ControllerNames();
  for (const auto& c : sw.controllers)
    if (std::find(names.begin(), names.end(), c) == names.end()) ctx.Add("controllers", nullptr, "unknown controller '" + c + "'");
  for (const auto& p : sw.plants)
    if (p != "analytic" && p != "mujoco") ctx.Add("plants", nullptr, "unknown plant '" + p + "' (valid: analytic, mujoco)");
  // the base is relative to the sweep file
  if (!sw.base.empty() && sw.base[0] != '/') {
    const auto slash = path.find_last_of('/');
    if (slash != std::string::npos) sw.base = path.substr(0, slash + 1) + sw.base;
  }
  if (!sw.base.empty())
    if (const std::string why = RegularFileProblem(sw.base, kMaxConfigBytes); !why.empty())
      ctx.Add("base", nullptr, "'" + sw.base + "': " + why);
  std::stable_sort(ctx.problems.begin(), ctx.problems.end(),
                   [](const Problem& a, const Problem& b) { return a.line < b.line; });
  if (!ctx.problems.empty()) throw ConfigError(ctx.problems);
  return sw;
}

}  // namespace wmr
