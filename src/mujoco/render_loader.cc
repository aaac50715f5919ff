#include <dlfcn.h>
#include <limits.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <mutex>
#include <vector>

#include "encoder.h"  // VideoError
#include "render_plugin.h"

namespace wmr {

namespace fs = std::filesystem;

namespace {
std::mutex g_load_mutex;
std::map<std::string, void*> g_handles;  // never closed: objects made by a library outlive any caller

// Folders to look in, in order: the executable's, and the folder (and its parent) of the
// shared object this code is linked into when that is not the executable (the Python module).
std::vector<fs::path> SearchDirs() {
  std::vector<fs::path> dirs;
  auto add = [&](const fs::path& p) {
    for (const auto& d : dirs)
      if (d == p) return;
    dirs.push_back(p);
  };
  std::error_code ec;
  Dl_info info{};
  // Beside the shared object holding this code first (the Python module: /proc/self/exe is then
  // the interpreter, whose folder is not ours). For code in the executable dladdr names argv[0],
  // which may be relative to a PATH entry, so the executable's folder comes from /proc/self/exe.
  if (dladdr(reinterpret_cast<void*>(&SearchDirs), &info) && info.dli_fname &&
      std::string(info.dli_fname).find(".so") != std::string::npos) {
    const fs::path self = fs::weakly_canonical(info.dli_fname, ec);
    if (!ec) {
      add(self.parent_path());
      add(self.parent_path().parent_path());
    }
  }
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) add(exe.parent_path());
  return dirs;
}

void* Open(const std::string& library) {
  std::string tried;
  for (const auto& dir : SearchDirs()) {
    const fs::path p = dir / library;
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      tried += "\n  " + p.string() + ": not found";
      continue;
    }
    // RTLD_GLOBAL: libmujoco finds the GL loader (OSMesaGetProcAddress, glXGetProcAddress) of
    // the renderer's driver by looking up the process's global symbols
    if (void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_GLOBAL)) return h;
    tried += "\n  " + p.string() + ": " + dlerror();
  }
  throw VideoError("cannot load the renderer " + library + " (it is built beside the wmr binary); looked at:" + tried);
}
}  // namespace

void* RendererSymbol(const char* library, const char* name) {
  std::lock_guard<std::mutex> lock(g_load_mutex);
  void*& h = g_handles[library];
  if (!h) h = Open(library);
  void* sym = dlsym(h, name);
  if (!sym) throw VideoError(std::string("renderer ") + library + " lacks " + name);
  return sym;
}

std::unique_ptr<FrameRenderer> MakeOffscreenRenderer(mjModel_* m, const RenderSettings& s) {
  auto make = reinterpret_cast<FrameRendererFactory>(RendererSymbol(kOsMesaLibrary, kOsMesaFactory));
  char error[512] = "";
  std::unique_ptr<FrameRenderer> r(make(m, &s, error, sizeof error));
  if (!r) throw VideoError(std::string("video: ") + error);
  return r;
}

}  // namespace wmr
