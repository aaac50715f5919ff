// libwmr_render_osmesa.so: MuJoCo's renderer in an OSMesa context, opened by wmr only for a
// video (render_plugin.h). OSMesa is created and made current BEFORE mjr_makeContext, since
// MuJoCo 2.2.2 resolves GL at that first call. Frames are read without depth, flipped.
#include <GL/osmesa.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "overlay_box.h"
#include "render_plugin.h"

namespace wmr {
namespace {

// All GL work is serialised: MuJoCo's GL entry points are process-wide, and two threads
// rendering through OSMesa at once crashed in mjr_readPixels (seen with `compare --video-for`).
// Simulation and encoding of parallel runs still overlap.
std::mutex g_gl_mutex;

class OsMesaRenderer final : public FrameRenderer {
 public:
  OsMesaRenderer(int w, int h) : w_(w), h_(h), colour_(static_cast<std::size_t>(w) * h * 4, 0), rgb_(w * h * 3), flipped_(rgb_.size()) {}

  ~OsMesaRenderer() override {
    std::lock_guard<std::mutex> lock(g_gl_mutex);
    if (ctx_) {
      MakeCurrent();
      if (con_made_) mjr_freeContext(&con_);
      OSMesaDestroyContext(ctx_);
    }
  }

  // Under the lock. Returns an error message or null.
  const char* Init(mjModel* m, const RenderSettings& s) {
    std::lock_guard<std::mutex> lock(g_gl_mutex);
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
    if (!ctx_) return "OSMesa context creation failed";
    if (!MakeCurrent()) return "OSMesaMakeCurrent failed";
    m->vis.global.offwidth = w_;
    m->vis.global.offheight = h_;
    m->vis.quality.offsamples = s.multisample;
    mjr_defaultContext(&con_);
    mjr_makeContext(m, &con_, h_ >= 900 ? mjFONTSCALE_150 : mjFONTSCALE_100);
    con_made_ = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    if (con_.currentBuffer != mjFB_OFFSCREEN) return "offscreen rendering is not active (OSMesa)";
    return nullptr;
  }

  const unsigned char* Render(mjvScene& scn, const char* labels, const char* values, char*, std::size_t) override {
    std::lock_guard<std::mutex> lock(g_gl_mutex);
    // current on the rendering thread (compare renders from worker threads)
    MakeCurrent();
    mjr_setBuffer(mjFB_OFFSCREEN, &con_);
    const mjrRect viewport{0, 0, w_, h_};
    mjr_render(viewport, &scn, &con_);
    // Each glFlush hands what is drawn so far to llvmpipe's rasteriser threads: with the 3D view
    // rasterised first the overlay's text costs far less (measured on the bench's scene; frames identical).
    glFlush();
    OverlayBackground(con_, viewport, labels, values);
    glFlush();
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels, values, &con_);
    glFlush();
    mjr_readPixels(rgb_.data(), nullptr, viewport, &con_);
    const std::size_t row = static_cast<std::size_t>(w_) * 3;
    for (int r = 0; r < h_; ++r)  // OpenGL rows are bottom-up
      std::memcpy(flipped_.data() + r * row, rgb_.data() + (h_ - 1 - r) * row, row);
    return flipped_.data();
  }

 private:
  bool MakeCurrent() { return OSMesaMakeCurrent(ctx_, colour_.data(), GL_UNSIGNED_BYTE, w_, h_); }

  int w_, h_;
  std::vector<unsigned char> colour_;  // outlives the context
  OSMesaContext ctx_ = nullptr;
  mjrContext con_{};
  bool con_made_ = false;
  std::vector<unsigned char> rgb_, flipped_;
};

}  // namespace
}  // namespace wmr

extern "C" __attribute__((visibility("default"))) wmr::FrameRenderer* wmr_make_osmesa_renderer(
    mjModel* m, const wmr::RenderSettings* s, char* error, std::size_t n) {
  auto r = std::make_unique<wmr::OsMesaRenderer>(s->width, s->height);
  if (const char* e = r->Init(m, *s)) {
    std::snprintf(error, n, "%s", e);
    return nullptr;
  }
  return r.release();
}
