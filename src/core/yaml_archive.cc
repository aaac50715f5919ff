#include "yaml_archive.h"

namespace wmr {

YAML::Node LoadDocument(const std::string& text, Ctx& ctx) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError({Problem{ctx.file, 0, "", "the file is larger than " + std::to_string(kMaxConfigBytes >> 20) + " MB"}});
  YAML::Node root;
  try {
    root = LoadBounded(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Problem{ctx.file, e.mark.line + 1, "", "malformed YAML: " + e.msg}});
  } catch (const TooManyNodes& e) {
    throw ConfigError({Problem{ctx.file, e.line, "", e.Message()}});
  }
  const bool bounded = WalkTree(root, "", [&](const std::string& path, const YAML::Mark& m, const std::string& msg) {
    ctx.Add(Problem{ctx.file, m.line + 1, path, msg});
  });
  // an alias inside its own anchor makes a cycle the counter cannot see
  if (!bounded) throw ConfigError({Problem{ctx.file, 0, "", TooManyNodes{0, true}.Message()}});
  return root;
}

}  // namespace wmr
