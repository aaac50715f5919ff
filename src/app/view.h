// `wmr view`: a MuJoCo run in a window (the library of view_plugin.h), live or replayed.
//
// Live: the simulation runs on a thread, held back to what the window shows (pause, speed);
// every sample it passes is kept, so the window can scrub back. Replay: the run directory's
// scenario.yaml is simulated again (as fast as it goes) and its log compared with the stored
// timeseries.csv, byte for byte: runs are deterministic, so a difference is reported.
#pragma once

#include <filesystem>
#include <string>

#include "scenario.h"

namespace wmr {

struct ViewOptions {
  Scenario scenario;                   // resolved; plant mujoco
  std::filesystem::path replay_csv;    // a replay's stored timeseries.csv; empty: live
  std::filesystem::path screenshot;    // resolved and checked (safe_output.h); empty: interactive
  bool force = false;                  // the screenshot may replace a file
  double at = 0;                       // [s] of the screenshot
  bool quiet = false;                  // no notes, only errors (-q)
};

// Opens the window library and runs until the window closes or the screenshot is written.
// Returns the exit code: 0; 1 a failed run, a replay mismatch, a window or I/O failure; 2 no
// display. Messages go to stderr. Throws VideoError when the library cannot be loaded.
int RunView(const ViewOptions& o);

// Why no window can open here ("" when a display is set): the message points at --video.
std::string NoDisplayReason();

}  // namespace wmr
