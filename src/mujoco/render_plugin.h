// The boundary between wmr and its renderer libraries, which are opened only when a run draws.
//
// A GL renderer pulls in its driver (OSMesa brings LLVM, z3 and ICU: tens of MB); the main
// binary links none of it. libwmr_render_osmesa.so (render_osmesa.cc) exports kOsMesaFactory.
// The library knows nothing of scenarios: the scene it draws is built by scene.h in the caller.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

struct mjModel_;
struct mjvScene_;

namespace wmr {

// A GL context with MuJoCo's mjrContext in it, drawing one frame at a time.
class FrameRenderer {
 public:
  virtual ~FrameRenderer() = default;
  // Renders scn with a two-column overlay at the top left; returns width * height * 3 bytes,
  // top row first, valid until the next call. Returns null and fills `error` on failure.
  virtual const unsigned char* Render(mjvScene_& scn, const char* labels, const char* values, char* error,
                                      std::size_t error_size) = 0;
};

// What a renderer library's factory is given (plain data: no wmr types cross the boundary).
struct RenderSettings {
  int width = 0, height = 0, multisample = 0;
};

// extern "C" FrameRenderer* NAME(mjModel_* m, const RenderSettings* s, char* error, size_t n):
// sets m's offscreen buffer size and samples, returns a renderer or null with `error` filled.
using FrameRendererFactory = FrameRenderer* (*)(mjModel_*, const RenderSettings*, char*, std::size_t);
inline constexpr const char* kOsMesaLibrary = "libwmr_render_osmesa.so";
inline constexpr const char* kOsMesaFactory = "wmr_make_osmesa_renderer";

// dlopen()s `library` (looked up beside the executable, then beside the shared object holding
// this code and in its parent folder: the Python module lives in build/python/) once per process
// and returns its symbol `name`. Throws VideoError naming every place it looked.
void* RendererSymbol(const char* library, const char* name);

// An offscreen renderer from the OSMesa library. Throws VideoError.
std::unique_ptr<FrameRenderer> MakeOffscreenRenderer(mjModel_* m, const RenderSettings& s);

}  // namespace wmr
