#include "output.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "numeric_text.h"
#include "scenario_yaml.h"

namespace fs = std::filesystem;

namespace wmr {

namespace {
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + path);
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write " + path + ": " + ec.message());
  }
}

std::string FormatCsv(const RunResult& r) {
  std::string out;
  out.reserve(r.rows.size() * 12 + 256);
  for (std::size_t c = 0; c < r.columns.size(); ++c) out += (c ? "," : "") + r.columns[c];
  out += '\n';
  const std::size_t n = r.columns.size();
  for (std::size_t i = 0; i < r.RowCount(); ++i) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c) out += ',';
      out += ShortestDouble(r.rows[i * n + c]);
    }
    out += '\n';
  }
  return out;
}

std::string FormatMetricsJson(const Scenario& s, const RunResult& r) {
  using nlohmann::json;
  json j;
  j["scenario"] = s.name;
  j["controller"] = r.controller;
  j["plant"] = r.plant;
  j["complete"] = r.complete;
  j["failure"] = r.complete ? json(nullptr) : json(r.failure);
  j["failure_time"] = r.complete ? json(nullptr) : json(r.failure_time);
  auto block = [&](const Metrics& m) {
    static const char* axes[3] = {"x", "y", "theta"};
    json b;
    for (int i = 0; i < 3; ++i) {
      const AxisMetrics& a = m.axis[i];
      b["axes"][axes[i]] = {{"rmse", Number(a.rmse)},
                            {"ise", Number(a.ise)},
                            {"iae", Number(a.iae)},
                            {"max_abs", Number(a.max_abs)},
                            {"settling_time", a.settling_time ? json(*a.settling_time) : json(nullptr)},
                            {"settling_band", s.metrics.band[i]}};
    }
    b["control_effort"] = Number(m.control_effort);
    b["chattering"] = Number(m.chattering);
    b["saturation_fraction"] = Number(m.saturation_fraction);
    b["steps"] = m.steps;
    b["simulated_time"] = m.duration;
    return b;
  };
  j.update(block(r.metrics));
  if (r.has_window) {
    j["window"] = block(r.window);
    j["window"]["start"] = r.window_start;
  } else {
    j["window"] = nullptr;
  }
  j["timing"] = {{"wall_time_s", r.wall_time},
                 {"real_time_factor", r.wall_time > 0 ? json(r.metrics.duration / r.wall_time) : json(nullptr)}};
  return j.dump(2) + "\n";
}

void WriteRunDir(const std::string& dir, const Scenario& s, const RunResult& r, bool force,
                 const std::vector<std::string>& adopt) {
  const fs::path target(dir);
  std::error_code ec;
  if (fs::exists(target, ec) && !force)
    throw std::runtime_error("output directory " + dir + " exists (use --force to replace it)");
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create " + parent.string() + ": " + ec.message());
  const fs::path stage = parent / ("." + target.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(stage, ec);
  try {
    fs::create_directory(stage);
    WriteFileAtomic((stage / "scenario.yaml").string(), EmitScenario(s));
    WriteFileAtomic((stage / "timeseries.csv").string(), FormatCsv(r));
    WriteFileAtomic((stage / "metrics.json").string(), FormatMetricsJson(s, r));
    for (const auto& f : adopt) fs::rename(f, stage / fs::path(f).filename());
    if (fs::exists(target)) fs::remove_all(target);
    fs::rename(stage, target);
  } catch (const std::exception& e) {
    fs::remove_all(stage, ec);
    throw std::runtime_error(std::string("writing ") + dir + ": " + e.what());
  }
}

}  // namespace wmr
