// wmr compare: the matrix scenarios x controllers x plants, independent runs in parallel, each
// into its own run directory, then table.md / table.csv (settling time, RMSE, ISE per axis;
// best per column marked within each scenario and plant, like the paper's Tables 3-4) and,
// with both plants, gap.md / gap.csv (RMS difference between the plants' trajectories and
// the change in each index). Failed runs stay in the table with their reason.
#pragma once

#include <string>
#include <vector>

#include "runner.h"
#include "scenario.h"

namespace wmr {

struct CompareOptions {
  std::vector<std::string> configs;
  std::vector<std::string> controllers;  // empty: every registered controller
  std::vector<std::string> plants;       // empty: every registered plant
  std::vector<std::string> sets;         // --set overrides applied to every scenario
  std::vector<std::string> overlays;     // --overlay files merged over every scenario, before sets
  std::string out;
  std::vector<std::string> video_for;    // controllers whose mujoco runs also write video.mp4
  int jobs = 0;                          // 0: one per core
  bool force = false;
};

struct CompareRun {
  std::string config, scenario, controller, plant, dir;
  bool ok = false;          // ran (complete or not); false: could not start (message in failure)
  RunResult result;
  std::string failure;
};

struct CompareResult {
  std::vector<CompareRun> runs;  // in matrix order: config, plant, controller
  double wall_time = 0;
};

// Loads every config (throws ConfigError listing all problems before anything runs), runs
// the matrix and writes `out` (refused if it exists and !force). Throws std::runtime_error
// on I/O failure.
CompareResult RunCompare(const CompareOptions& o);

std::string FormatTableMd(const CompareResult& r);
std::string FormatTableCsv(const CompareResult& r);
std::string FormatGapMd(const CompareResult& r);   // empty when only one plant ran
std::string FormatGapCsv(const CompareResult& r);

}  // namespace wmr
