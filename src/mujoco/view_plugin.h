// The boundary between wmr and its window library, libwmr_view_glfw.so (view_glfw.cc), opened
// only by `wmr view`: GLFW and the GLX driver stay out of every other process, and out of a
// process that renders offscreen through OSMesa (one GL renderer per run).
//
// wmr owns the run (simulation, history, the scene of scene.h); the library owns the window:
// events, camera moves, timing, drawing, the live plot, the help overlay, screenshots.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "scene.h"

namespace wmr {

// The live plot's lines as mjvFigure's linedata holds them, points (t, value) as x0 y0 x1 y1 ...:
// errors x, y, theta and the disturbance window; torques right, left and the disturbance window.
struct PlotLines {
  std::vector<float> errors[4], torques[3];
};

// What the window asks of the run. No MuJoCo type in it: the host is wmr's, outside src/mujoco;
// the model and the scene come with Scene().
class ViewerHost {
 public:
  virtual ~ViewerHost() = default;
  virtual double Duration() const = 0;  // [s] of the whole run
  virtual double Latest() = 0;          // [s] simulated so far
  virtual bool Done() = 0;              // the run ended (complete or not)
  virtual double StepSize() const = 0;  // [s] of a single step (one kept sample)
  // Lets a live simulation run up to t (infinity: as fast as it goes); a replay ignores it.
  virtual void RunUntil(double t) = 0;
  // Builds Scene().scene() at t (at most Latest()) and the overlay's two columns.
  virtual void Show(double t, std::string* labels, std::string* values) = 0;
  // The lines of the last `window` seconds before t, at most max_points points a line (each
  // cleared first): tracking errors, wheel torques.
  virtual void Plot(double t, double window, std::size_t max_points, PlotLines* lines) = 0;
  // model, scene, camera, option, toggles (inline accessors only: no symbols of wmr)
  virtual RunScene& Scene() = 0;
  virtual void AimCamera(const std::string& mode) = 0;  // RunScene::AimCamera
  // Ctrl-C or SIGTERM arrived: the window closes.
  virtual bool StopRequested() = 0;
  // A line for the status bar: live, replaying, a replay mismatch.
  virtual std::string Status() = 0;
  // Writes a screenshot (width * height * 3 bytes, top row first); returns "" or an error.
  virtual std::string SaveScreenshot(const unsigned char* rgb, int width, int height) = 0;
};

struct ViewerSettings {
  int width = 1280, height = 800;  // [px] of the window
  const char* title = "wmr view";
  bool screenshot = false;  // scripted: show time `at`, save it, close
  double at = 0;            // [s]
};

// extern "C" int NAME(ViewerHost*, const ViewerSettings*, char* error, size_t n): runs the window
// until it is closed (or the screenshot is saved). 0 done, 2 no display, 1 other failure (error).
using ViewerEntry = int (*)(ViewerHost*, const ViewerSettings*, char*, std::size_t);
inline constexpr const char* kGlfwLibrary = "libwmr_view_glfw.so";
inline constexpr const char* kGlfwEntry = "wmr_run_viewer";

}  // namespace wmr
