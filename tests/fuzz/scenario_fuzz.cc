// libFuzzer target for the scenario loader and the --set parser. Lines of the input that start
// with "#set " are overrides (KEY=VALUE after the prefix; to YAML they are comments, so the
// rest still fuzzes the file parser). Beyond not crashing, every input that parses must emit a
// resolved scenario that parses back to the same text, and its reference and disturbances
// must evaluate to finite numbers.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "disturbance.h"
#include "reference.h"
#include "scenario_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t b = 0; b < text.size();) {
    std::size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    if (text.compare(b, 5, "#set ") == 0) sets.push_back(text.substr(b + 5, e - b - 5));
    b = e + 1;
  }
  wmr::Scenario s;
  try {
    s = wmr::ParseScenario(text, "fuzz.yaml", sets);
  } catch (const wmr::ConfigError&) {
    return 0;  // rejected with problems: the expected outcome for most inputs
  }
  const std::string emitted = wmr::EmitScenario(s);
  try {
    if (wmr::EmitScenario(wmr::ParseScenario(emitted, "resolved.yaml")) != emitted) std::abort();
  } catch (const wmr::ConfigError&) {
    std::abort();  // a resolved scenario must always load back
  }
  const wmr::Reference ref(s.reference);
  const wmr::Disturbance dist(s.disturbances);
  for (double t : {0.0, 0.5 * s.time.duration, s.time.duration}) {
    const wmr::RefSample r = ref.Sample(t);
    const wmr::Vec3 d = dist.At(t);
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.theta) || !std::isfinite(d[0])) std::abort();
  }
  return 0;
}
