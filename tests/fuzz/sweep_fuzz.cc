// libFuzzer target for sweep files: the input is the text of a sweep file read as
// configs/sweeps/fuzz.yaml of the source tree (so `base: ../paper/sine.yaml` finds its base), its
// `vary` and `sets` drawn and validated for the first draws as `wmr sweep` does (analytic plant,
// no model check). Beyond not crashing: every problem names the sweep file or the base scenario
// (never a bare override), and each draw is the same when drawn again from the sweep.json the
// sweep would write (CheckSweepDraws).
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "scenario_yaml.h"
#include "sweep.h"
#include "sweep_spec.h"

#ifndef WMR_SOURCE_DIR
#error "WMR_SOURCE_DIR must name the source tree"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string file = std::string(WMR_SOURCE_DIR) + "/configs/sweeps/fuzz.yaml";
  wmr::SweepSpec spec;
  std::string base_text;
  try {
    spec = wmr::ParseSweepFile(text, file);
    base_text = wmr::ReadConfigFile(spec.base);
  } catch (const wmr::ConfigError&) {
    return 0;  // rejected with problems: the expected outcome for most inputs
  }
  try {
    wmr::CheckSweepDraws(spec, base_text, 3);
  } catch (const wmr::ConfigError& e) {
    for (const auto& p : e.problems())
      if (p.file != file && p.file != spec.base) std::abort();  // blamed on an override, not a file
  } catch (const std::logic_error&) {
    std::abort();  // sweep.json would draw another draw than the sweep ran
  }
  return 0;
}
