// wmr compare: the matrix scenarios x controllers x plants, independent runs in parallel, each
// into its own run directory, then table.md / table.csv (the index registry's table columns,
// indices.h: the primary index, the whole-run position RMSE, then settling time, RMSE, ISE per
// axis; best per column marked within each scenario and plant, like the paper's Tables 3-4) and,
// with both plants, gap.md / gap.csv (RMS difference between the plants' trajectories and
// the change in each index). Failed runs stay in the table with their reason. A scenario whose
// robot has a centre-of-mass offset (robot.com_offset) also runs the analytic plant without it
// (analytic-d0), and gap-offset.md / gap-offset.csv give both gaps.
#pragma once

#include <string>
#include <vector>

#include "progress.h"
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
  Progress* progress = nullptr;          // runs done (and a note per run); null: none
};

struct CompareRun {
  std::string config, scenario, controller, plant, dir;
  // the analytic plant with robot.com_offset = 0 (the paper's model), beside a scenario whose
  // robot has an offset, so the gap to MuJoCo can be split; shown as plant analytic-d0
  bool paper_model = false;
  double com_offset = 0;  // [m] the scenario's robot.com_offset
  std::string PlantLabel() const { return paper_model ? "analytic-d0" : plant; }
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
// With a centre-of-mass offset: both gaps to MuJoCo, the paper's model (analytic-d0) and the
// offset model (analytic), per axis (empty when no scenario has both).
std::string FormatOffsetGapMd(const CompareResult& r);
std::string FormatOffsetGapCsv(const CompareResult& r);

}  // namespace wmr
