// A sweep's manifest, sweep.json: everything that decides its lines, written by a sweep, checked
// on resume and merge, and read back into the sweep it describes (its lines drawn again from it).
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep_draws.h"
#include "sweep_spec.h"

namespace wmr::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::size_t kMaxManifestBytes = std::size_t{16} << 20;  // sweep.json

std::size_t IndexIn(const json& list, const json& name);

// Everything that decides a sweep's lines: resume and merge refuse a directory whose sweep.json
// differs in any of it. `models`: ModelIdentity of each model file the sweep's MuJoCo runs read.
// overlays: the --overlay files the base was read with, recorded when there are any (so the
// report resolves the same base; a sweep without them keeps the manifest it always had)
json Manifest(const SweepSpec& spec, const std::string& base_resolved, const BaseValues& base,
              const std::vector<std::string>& models, int shard, int shards,
              const std::vector<std::string>& overlays = {});

// The sweep a manifest describes, as far as its lines go (draws, seed, sets, vary, lists).
struct ManifestSweep {
  SweepSpec spec;
  BaseValues base;
};
ManifestSweep SweepOfManifest(const json& m, const std::string& where);

// The keys in which two manifests differ, for the message.
std::string Differences(const json& a, const json& b);

// Throws std::runtime_error naming what in it is not of the shape wmr writes.
json ReadManifest(const fs::path& path);

// A sweep.json an earlier wmr wrote (it does not name the model files the lines were run on, and
// that wmr recorded a model it could not read as failed runs): its lines are refused, not mixed.
std::string EarlierManifest(const json& m, const std::string& dir);

}  // namespace wmr::sweep
