// The CLI's output contract (src/app/safe_output.h) for the Python tools (tools/tool_output.py):
// one implementation, so a tool refuses exactly what `wmr ... --out` refuses. Each returns
// (the normalised target, "") or ("", the CLI's refusal, worded with --force).
#include <system_error>

#include "module.h"
#include "safe_output.h"

namespace fs = std::filesystem;

namespace wmrpy {
namespace {

py::tuple Answer(const fs::path& target, const std::string& refusal) {
  return py::make_tuple(PathText(refusal.empty() ? target.string() : std::string()), MessageText(refusal));
}

// A single output file: absent, or (force) a regular file.
py::tuple OutputFile(const py::handle& path, bool force, const std::string& what) {
  const std::string typed = PathArg(path, "path");
  try {
    const fs::path target = wmr::ResolveOutput(typed, what);
    wmr::CheckReplaceableFile(target, force, typed);
    return Answer(target, "");
  } catch (const wmr::OutputError& e) {
    return Answer({}, e.what());
  }
}

// A folder a tool writes named files into (figures): absent (then made, with the marker of
// `kind`), or (force) empty or a folder of wmr's plain files marked `kind`. Only the files the
// tool writes are replaced; the rest stays. create false: the check alone.
py::tuple OutputFolder(const py::handle& path, bool force, const std::string& kind, const std::string& what,
                       bool create) {
  const std::string typed = PathArg(path, "path");
  try {
    const fs::path target = wmr::ResolveOutput(typed, what);
    wmr::CheckReplaceable(target, force, typed, kind);
    if (!create) return Answer(target, "");
    std::error_code ec;
    fs::create_directories(target, ec);
    if (ec) return Answer({}, "cannot create " + typed + ": " + ec.message());
    if (!wmr::IsWmrOutput(target)) wmr::WriteMarker(target, kind);
    return Answer(target, "");
  } catch (const wmr::OutputError& e) {
    return Answer({}, e.what());
  } catch (const std::runtime_error& e) {  // the marker could not be written
    return Answer({}, e.what());
  }
}

}  // namespace

void BindOutput(py::module_& m) {
  m.def("_output_file", &OutputFile, py::arg("path"), py::arg("force"), py::arg("what") = "--out",
        "_output_file(path, force, what='--out')\n--\n\nThe CLI's rule for one output file: (target, '') or "
        "('', refusal). For tools/tool_output.py.");
  m.def("_output_folder", &OutputFolder, py::arg("path"), py::arg("force"), py::arg("kind"), py::arg("what") = "--out",
        py::arg("create") = true,
        "_output_folder(path, force, kind, what='--out', create=True)\n--\n\nThe CLI's rule for a folder of named "
        "outputs (made with its marker when absent, if create): (target, '') or ('', refusal). For tools/tool_output.py.");
}

}  // namespace wmrpy
