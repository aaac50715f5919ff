// A robustness sweep: a base scenario, controllers and plants, a number of draws and a seed,
// and distributions for any scenario key (addressed like `--set`, list items by index). Draw i
// is the base with the fixed `sets` and one value per `vary` item applied; its values come from
// a generator seeded by (seed, i) alone, so a draw is the same whatever the sharding.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace wmr {

inline constexpr int kMaxDraws = 10000000;  // draws of a sweep: the file's `draws` and --draws

struct VaryItem {
  std::vector<std::string> keys;       // one drawn value applies to each
  std::string keys_field = "keys";     // "key" or "keys", as written, for messages
  std::vector<int> key_lines;          // of each key in the sweep file
  // levels: a full factorial over every levels item (sweep_yaml.cc, LevelOf); draw_index: the
  // integer first + i for draw i (a distinct noise seed per draw)
  enum class Kind { kUniform, kNormal, kChoice, kLevels, kDrawIndex } kind = Kind::kUniform;
  double a = 0, b = 0;                 // uniform [a, b]; normal mean a, standard deviation b
  std::vector<std::string> choices;    // choice and levels: YAML scalars
  std::uint64_t first = 0;             // draw_index
  enum class Mode { kAbsolute, kRelative, kOffset } mode = Mode::kAbsolute;  // value, base x value, base + value
  int line = 0;                        // in the sweep file, for messages
};

struct SweepSpec {
  std::string file;                    // the sweep file
  std::string name = "sweep";
  std::string base;                    // scenario path, resolved against the sweep file's folder
  std::vector<std::string> controllers, plants;
  int draws = 100;
  std::uint64_t seed = 1;
  std::vector<std::string> sets;       // fixed overrides for every draw
  std::vector<int> set_lines;          // of each in the sweep file
  std::vector<VaryItem> vary;
};

// Throws ConfigError naming file, line and key. A vary key may be `controllers.*.REST`; it is
// kept as written until ExpandControllerKeys. `controller` and `plant.type` are the sweep's
// controllers: and plants: lists (every draw runs each): neither vary nor sets may name them.
SweepSpec LoadSweepFile(const std::string& path);
// The same for the text of a sweep file at `path` (its base is found relative to it).
SweepSpec ParseSweepFile(const std::string& text, const std::string& path);

// Replaces each `controllers.*.REST` vary key by controllers.NAME.REST for every NAME of
// `controllers` (in that order) for which has(that key) holds in the resolved base scenario.
// Throws ConfigError (file, line, key) on a pattern that reaches no controller and on a key
// reached twice, by two vary keys or by one pattern and an explicit key.
// The level (index into choices) of levels item `item` for draw `index`: draw i is cell
// i mod (product of the levels items' sizes), the first levels item varying slowest.
std::size_t LevelOf(const SweepSpec& spec, std::size_t item, int index);

// Empty, or why `draws` does not fit the levels items (not a whole number of replicates).
std::string LevelsProblem(const SweepSpec& spec);

void ExpandControllerKeys(SweepSpec& spec, const std::vector<std::string>& controllers,
                          const std::function<bool(const std::string&)>& has);

}  // namespace wmr
