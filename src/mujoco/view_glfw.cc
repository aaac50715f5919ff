// libwmr_view_glfw.so: the `wmr view` window (view_plugin.h). GLFW on the X display, MuJoCo's
// renderer drawing the host's scene into it, a live plot (mjr_figure), a time bar to scrub, a
// help overlay, and a scripted screenshot mode that needs no interaction.
#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <initializer_list>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "overlay_box.h"
#include "view_plugin.h"

namespace wmr {
namespace {

std::string g_glfw_error;
void OnGlfwError(int, const char* text) { g_glfw_error = text; }

constexpr double kSpeeds[] = {0.1, 0.2, 0.5, 1, 2, 5, 10};
constexpr int kFastest = sizeof kSpeeds / sizeof kSpeeds[0];  // index of "as fast as possible"
constexpr double kPlotWindow = 5.0;                            // [s] the live plot shows
constexpr int kBarHeight = 14;                                 // [px] of the time bar

const char* kHelpKeys =
    "Space\nRight / Left\n+ / -\n0\nHome / End\n[ / ]\nclick/drag bar\nF / V / T / O\nmouse L / R / wheel\n"
    "1 2 3 4 5 6 7\nF1 or H\nEsc or Q";
const char* kHelpText =
    "play / pause\nstep forward / back\nspeed x2 / x0.5 (0.1x - 10x)\nas fast as possible\nstart / latest\n"
    "back / ahead 1 s\nscrub along the time axis\nfollow / free / top / overview camera\nrotate / move / zoom\n"
    "path, trail, arrow, ghost, overlay, plot, marker\nthis help\nquit";

struct Window {
  GLFWwindow* w = nullptr;
  ~Window() {
    if (w) glfwDestroyWindow(w);
    glfwTerminate();
  }
};

class Viewer {
 public:
  Viewer(ViewerHost& host, GLFWwindow* w) : host_(host), win_(w), err_(new mjvFigure()), tau_(new mjvFigure()) {
    mjr_defaultContext(&con_);
    mjr_makeContext(host.Scene().model(), &con_, mjFONTSCALE_100);
    SetUpFigure(*err_, "errors: x orange, y blue, theta green", {kOrange, kSkyBlue, kGreen});
    SetUpFigure(*tau_, "torques [N m]: right blue, left red", {kBlue, kVermillion});
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, [](GLFWwindow* w, int key, int, int act, int mods) {
      if (act != GLFW_RELEASE) static_cast<Viewer*>(glfwGetWindowUserPointer(w))->Key(key, mods);
    });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* w, int button, int act, int) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->Button(button, act);
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* w, double x, double y) {
      static_cast<Viewer*>(glfwGetWindowUserPointer(w))->Move(x, y);
    });
    glfwSetScrollCallback(w, [](GLFWwindow* w, double, double dy) {
      auto* v = static_cast<Viewer*>(glfwGetWindowUserPointer(w));
      mjv_moveCamera(v->host_.Scene().model(), mjMOUSE_ZOOM, 0, -0.05 * dy, &v->host_.Scene().scene(), &v->host_.Scene().camera());
    });
  }
  ~Viewer() { mjr_freeContext(&con_); }

  // Draws the frame at t into the back buffer; returns the viewport.
  mjrRect Draw(double t) {
    mjrRect vp{0, 0, 0, 0};
    glfwGetFramebufferSize(win_, &vp.width, &vp.height);
    std::string labels, values;
    host_.Show(t, &labels, &values);
    mjvScene& scn = host_.Scene().scene();
    mjr_setBuffer(mjFB_WINDOW, &con_);
    mjr_render(vp, &scn, &con_);
    if (host_.Scene().toggles().overlay) {
      OverlayBackground(con_, vp, labels.c_str(), values.c_str());
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, vp, labels.c_str(), values.c_str(), &con_);
    }
    if (plot_) DrawPlot(vp, t);
    if (help_) mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, vp, kHelpKeys, kHelpText, &con_);
    DrawBar(vp, t);
    return vp;
  }

  int Screenshot(double at, char* error, std::size_t n) {
    host_.RunUntil(at);
    while (host_.Latest() + 1e-9 < at && !host_.Done()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (host_.Latest() + 1e-9 < at) {  // a picture of a time the run never reached would mislead
      std::snprintf(error, n, "the run ended before --at %g s (its last kept sample is at t = %g s): no screenshot written", at,
                    host_.Latest());
      return 1;
    }
    const mjrRect vp = Draw(at);
    std::vector<unsigned char> rgb(static_cast<std::size_t>(vp.width) * vp.height * 3), top(rgb.size());
    mjr_readPixels(rgb.data(), nullptr, vp, &con_);
    const std::size_t row = static_cast<std::size_t>(vp.width) * 3;
    for (int r = 0; r < vp.height; ++r)  // OpenGL rows are bottom-up
      std::memcpy(top.data() + r * row, rgb.data() + (vp.height - 1 - r) * row, row);
    glfwSwapBuffers(win_);
    const std::string e = host_.SaveScreenshot(top.data(), vp.width, vp.height);
    if (e.empty()) return 0;
    std::snprintf(error, n, "%s", e.c_str());
    return 1;
  }

  void Loop() {
    double last = glfwGetTime();
    while (!glfwWindowShouldClose(win_) && !host_.StopRequested()) {
      const double now = glfwGetTime();
      Advance(now - last);
      last = now;
      Draw(t_);
      glfwSwapBuffers(win_);
      glfwPollEvents();
      // at most 60 frames a second: a display without vsync (Xvfb) would spin
      const double spare = 1.0 / 60 - (glfwGetTime() - now);
      if (spare > 0) std::this_thread::sleep_for(std::chrono::duration<double>(spare));
    }
  }

 private:
  // Okabe and Ito's colours, safe for colour-blind readers (the figures' palette too).
  using Rgb = std::array<float, 3>;
  static constexpr Rgb kOrange{0.902f, 0.624f, 0.0f}, kSkyBlue{0.337f, 0.706f, 0.914f}, kGreen{0.0f, 0.620f, 0.451f},
      kYellow{0.941f, 0.894f, 0.259f}, kBlue{0.0f, 0.447f, 0.698f}, kVermillion{0.835f, 0.369f, 0.0f};

  // One line per colour, then a yellow one marking the disturbance window.
  static void SetUpFigure(mjvFigure& f, const char* title, std::initializer_list<Rgb> colours) {
    mjv_defaultFigure(&f);
    std::snprintf(f.title, sizeof f.title, "%s", title);
    // no x label: the ticks are seconds, and the height goes to the lines
    std::snprintf(f.xformat, sizeof f.xformat, "%%.1f");
    int i = 0;
    for (const Rgb& c : colours) std::copy(c.begin(), c.end(), f.linergb[i++]);
    std::copy(kYellow.begin(), kYellow.end(), f.linergb[i]);
    f.flg_extend = 0;
    f.range[1][0] = f.range[1][1] = 0;  // y automatic
    f.figurergba[3] = 0.6f;
    f.gridsize[0] = 6;
    f.gridsize[1] = 3;  // three y labels: more run into each other at this height
  }

  void DrawPlot(const mjrRect& vp, double t) {
    host_.Plot(t, kPlotWindow, mjMAXLINEPNT, &lines_);
    Fill(*err_, lines_.errors, 4);
    Fill(*tau_, lines_.torques, 3);
    for (mjvFigure* f : {err_.get(), tau_.get()}) {  // the last seconds, sliding
      f->range[0][0] = static_cast<float>(std::max(0.0, t - kPlotWindow));
      f->range[0][1] = static_cast<float>(std::max(t, kPlotWindow));
    }
    // at the right, above the status line (which keeps the whole width), wide enough for the
    // titles (280 px) and clear of the overlay box at the top left (250 px)
    const int bottom = kBarHeight + StatusHeight();
    const int w = std::min(std::max(vp.width / 3, 280), vp.width - 260), h = std::max(vp.height - bottom, 0) * 3 / 10;
    if (w < 200 || h < 80) return;  // a window too small for a readable plot shows the scene alone
    mjr_figure({vp.width - w, bottom + h, w, h}, err_.get(), &con_);
    mjr_figure({vp.width - w, bottom, w, h}, tau_.get(), &con_);
  }

  // The figure's first n lines from the host's points.
  static void Fill(mjvFigure& f, const std::vector<float>* lines, int n) {
    for (int i = 0; i < n; ++i) {
      f.linepnt[i] = static_cast<int>(lines[i].size() / 2);
      std::copy(lines[i].begin(), lines[i].end(), f.linedata[i]);
    }
  }

  // [px] of the one-line status overlay above the time bar (mjr_overlay's margins and box)
  int StatusHeight() const { return con_.charHeight + 15; }

  // The time bar: the whole run, what is simulated, and where the view is.
  void DrawBar(const mjrRect& vp, double t) {
    const double d = std::max(host_.Duration(), 1e-9);
    mjr_rectangle({0, 0, vp.width, kBarHeight}, 0.15f, 0.15f, 0.15f, 1);
    mjr_rectangle({0, 0, static_cast<int>(vp.width * host_.Latest() / d), kBarHeight}, 0.3f, 0.3f, 0.4f, 1);
    mjr_rectangle({static_cast<int>(vp.width * t / d) - 1, 0, 3, kBarHeight}, 1, 0.6f, 0.1f, 1);
    char speed[64];
    std::snprintf(speed, sizeof speed, "%s  %s", paused_ ? "paused" : speed_ == kFastest ? "fastest" : "",
                  speed_ == kFastest ? "" : (std::to_string(kSpeeds[speed_]).substr(0, 4) + "x").c_str());
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, {0, kBarHeight, vp.width, vp.height - kBarHeight}, speed,
                host_.Status().c_str(), &con_);
  }

  void Advance(double wall_dt) {
    if (!paused_) t_ += speed_ == kFastest ? std::numeric_limits<double>::infinity() : kSpeeds[speed_] * wall_dt;
    host_.RunUntil(speed_ == kFastest && !paused_ ? std::numeric_limits<double>::infinity() : t_ + 0.1);
    t_ = std::clamp(t_, 0.0, host_.Latest());
  }

  void Key(int key, int mods) {
    RunScene& s = host_.Scene();
    SceneToggles& tg = s.toggles();
    switch (key) {
      case GLFW_KEY_SPACE: paused_ = !paused_; break;
      case GLFW_KEY_RIGHT: paused_ = true; t_ = std::min(t_ + host_.StepSize(), host_.Duration()); host_.RunUntil(t_); break;
      case GLFW_KEY_LEFT: paused_ = true; t_ = std::max(t_ - host_.StepSize(), 0.0); break;
      case GLFW_KEY_EQUAL: case GLFW_KEY_KP_ADD: speed_ = std::min(speed_ + 1, kFastest); break;
      case GLFW_KEY_MINUS: case GLFW_KEY_KP_SUBTRACT: speed_ = std::max(std::min(speed_, kFastest - 1) - 1, 0); break;
      case GLFW_KEY_0: speed_ = kFastest; break;
      case GLFW_KEY_HOME: t_ = 0; break;
      case GLFW_KEY_END: t_ = host_.Latest(); break;
      case GLFW_KEY_LEFT_BRACKET: t_ = std::max(t_ - 1, 0.0); break;
      case GLFW_KEY_RIGHT_BRACKET: t_ = std::min(t_ + 1, host_.Latest()); break;
      case GLFW_KEY_F: host_.AimCamera("follow"); break;
      case GLFW_KEY_V: s.camera().type = mjCAMERA_FREE; break;
      case GLFW_KEY_T: host_.AimCamera("top"); break;
      case GLFW_KEY_O: host_.AimCamera("overview"); break;
      case GLFW_KEY_1: tg.path = !tg.path; break;
      case GLFW_KEY_2: tg.trail = !tg.trail; break;
      case GLFW_KEY_3: tg.arrow = !tg.arrow; break;
      case GLFW_KEY_4: tg.ghost = !tg.ghost; break;
      case GLFW_KEY_5: tg.overlay = !tg.overlay; break;
      case GLFW_KEY_6: plot_ = !plot_; break;
      case GLFW_KEY_7: tg.marker = !tg.marker; break;
      case GLFW_KEY_F1: case GLFW_KEY_H: help_ = !help_; break;
      case GLFW_KEY_ESCAPE: case GLFW_KEY_Q: glfwSetWindowShouldClose(win_, 1); break;
      default: (void)mods;
    }
  }

  void Button(int button, int act) {
    button_ = act == GLFW_PRESS ? button : -1;
    glfwGetCursorPos(win_, &x_, &y_);
    if (button_ == GLFW_MOUSE_BUTTON_LEFT) Scrub(x_, y_, true);
  }

  // A press in the time bar scrubs (and keeps scrubbing while held); elsewhere it moves the camera.
  bool Scrub(double x, double y, bool press) {
    int w, h;
    glfwGetWindowSize(win_, &w, &h);
    if (press) scrubbing_ = y >= h - kBarHeight;
    if (!scrubbing_) return false;
    paused_ = true;
    t_ = std::clamp(x / std::max(w, 1) * host_.Duration(), 0.0, host_.Latest());
    return true;
  }

  void Move(double x, double y) {
    const double dx = x - x_, dy = y - y_;
    x_ = x;
    y_ = y;
    if (button_ < 0 || (button_ == GLFW_MOUSE_BUTTON_LEFT && Scrub(x, y, false))) return;
    int w, h;
    glfwGetWindowSize(win_, &w, &h);
    const bool shift = glfwGetKey(win_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
    const int action = button_ == GLFW_MOUSE_BUTTON_RIGHT ? (shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V)
                       : button_ == GLFW_MOUSE_BUTTON_LEFT ? (shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V)
                                                           : mjMOUSE_ZOOM;
    mjv_moveCamera(host_.Scene().model(), action, dx / std::max(h, 1), dy / std::max(h, 1), &host_.Scene().scene(),
                   &host_.Scene().camera());
  }

  ViewerHost& host_;
  GLFWwindow* win_;
  mjrContext con_{};
  std::unique_ptr<mjvFigure> err_, tau_;  // large: on the heap
  PlotLines lines_;                        // the host's, reused frame to frame
  double t_ = 0, x_ = 0, y_ = 0;
  int speed_ = 3, button_ = -1;  // 1x
  bool paused_ = false, help_ = false, plot_ = true, scrubbing_ = false;
};

}  // namespace
}  // namespace wmr

extern "C" __attribute__((visibility("default"))) int wmr_run_viewer(wmr::ViewerHost* host, const wmr::ViewerSettings* s,
                                                                     char* error, std::size_t n) {
  glfwSetErrorCallback(wmr::OnGlfwError);
  if (!glfwInit()) {
    std::snprintf(error, n, "cannot open a window on the display (%s)", wmr::g_glfw_error.c_str());
    return 2;
  }
  wmr::Window win;
  glfwWindowHint(GLFW_RESIZABLE, s->screenshot ? GLFW_FALSE : GLFW_TRUE);
  win.w = glfwCreateWindow(s->width, s->height, s->title, nullptr, nullptr);
  if (!win.w) {
    std::snprintf(error, n, "cannot create a window (%s)", wmr::g_glfw_error.c_str());
    return 2;
  }
  glfwMakeContextCurrent(win.w);
  glfwSwapInterval(s->screenshot ? 0 : 1);
  wmr::Viewer v(*host, win.w);
  if (s->screenshot) return v.Screenshot(s->at, error, n);
  v.Loop();
  return 0;
}
