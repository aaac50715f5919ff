#include "model_files.h"

#include <mujoco/mujoco.h>
#include <tinyxml2.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include "regular_file.h"
#include "robot_model.h"

namespace fs = std::filesystem;

namespace wmr {

namespace {

constexpr std::size_t kMaxXmlBytes = std::size_t{64} << 20;  // a model or include file: 64 MB
constexpr std::size_t kMaxFiles = 1000;                      // within MuJoCo's mjMAXVFS (2000)

// The attributes through which MJCF and URDF elements name files to read.
const char* const kFileAttributes[] = {"file",     "fileright", "fileleft",  "fileup",
                                       "filedown", "filefront", "fileback", "filename"};

struct Scan {
  std::string dir;  // the model's folder, with a trailing '/', as MuJoCo 2.2 prefixes it
  std::vector<ModelFile> files;
  std::set<std::string> dirs{""};  // meshdir and texturedir values seen
  std::vector<std::string> assets;
};

void Fail(const std::string& model, const std::string& what) { throw ModelError(model + ": " + what); }

void ScanXml(const std::string& model, const std::string& path, const std::string& role, Scan& scan, int depth);

void ScanElement(const std::string& model, const tinyxml2::XMLElement* e, Scan& scan, int depth) {
  for (; e; e = e->NextSiblingElement()) {
    const bool include = std::strcmp(e->Name(), "include") == 0;
    if (std::strcmp(e->Name(), "compiler") == 0)
      for (const char* key : {"meshdir", "texturedir", "assetdir"})
        if (const char* v = e->Attribute(key)) scan.dirs.insert(std::string(v) + (*v && v[std::strlen(v) - 1] != '/' ? "/" : ""));
    for (const char* key : kFileAttributes)
      if (const char* v = e->Attribute(key); v && *v) {
        if (include && std::strcmp(key, "file") == 0) ScanXml(model, scan.dir + v, "include", scan, depth + 1);
        else if (!include) scan.assets.push_back(v);
      }
    ScanElement(model, e->FirstChildElement(), scan, depth);
  }
}

void ScanXml(const std::string& model, const std::string& path, const std::string& role, Scan& scan, int depth) {
  if (depth > 32 || scan.files.size() >= kMaxFiles) Fail(model, "more than " + std::to_string(kMaxFiles) + " files, or includes nested deeper than 32");
  for (const auto& f : scan.files)
    if (f.path == path && f.role != "asset") return;  // MuJoCo says "already included"
  ModelFile f{path, role, {}};
  try {
    f.text = ReadRegularFile(path, {kMaxXmlBytes, false});
  } catch (const FileError& e) {
    std::error_code ec;
    const auto cause = !fs::exists(fs::symlink_status(path, ec)) || ::access(path.c_str(), R_OK) != 0
                           ? ModelError::Cause::kEnvironment
                           : ModelError::Cause::kInput;
    const std::string what = role == "model" ? (cause == ModelError::Cause::kEnvironment ? "cannot open the model: " : "") + e.why()
                                             : "<include> " + std::string(e.what());
    throw ModelError("plant.model", model + ": " + what, cause);
  }
  scan.files.push_back(f);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(f.text.data(), f.text.size()) != tinyxml2::XML_SUCCESS) return;  // MuJoCo says where
  ScanElement(model, doc.RootElement(), scan, depth);
}

}  // namespace

std::vector<ModelFile> ReadModelFiles(const std::string& path) {
  Scan scan;
  const auto slash = path.rfind('/');
  scan.dir = slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
  ScanXml(path, path, "model", scan, 0);
  std::set<std::string> seen;
  for (const auto& name : scan.assets)
    for (const auto& d : scan.dirs) {
      // as MuJoCo 2.2 joins them: folder, then meshdir/texturedir, then the name
      const std::string where = name[0] == '/' ? name : (!d.empty() && d[0] == '/' ? d : scan.dir + d) + name;
      std::error_code ec;
      if (!fs::exists(fs::symlink_status(where, ec)) || !seen.insert(where).second) continue;
      if (scan.files.size() >= kMaxFiles) Fail(path, "more than " + std::to_string(kMaxFiles) + " files");
      try {
        scan.files.push_back({where, "asset", ReadRegularFile(where)});
      } catch (const FileError& e) {
        Fail(path, "the asset " + std::string(e.what()));
      }
    }
  return scan.files;
}

UniqueMjModel CompileModelFiles(const std::string& path, const std::vector<ModelFile>& files) {
  // MuJoCo 2.2's file system is keyed by the name without its folder: two different files of
  // one name cannot both go in, and then the compiler reads them from disk (each was checked
  // to be a regular file just now)
  std::unique_ptr<mjVFS, void (*)(mjVFS*)> vfs(static_cast<mjVFS*>(std::malloc(sizeof(mjVFS))), [](mjVFS* v) {
    mj_deleteVFS(v);
    std::free(v);
  });
  if (!vfs) throw ModelError(path + ": out of memory");
  mj_defaultVFS(vfs.get());
  std::map<std::string, const std::string*> by_name;
  bool in_memory = true;
  for (const auto& f : files) {
    const std::string name = fs::path(f.path).filename().string();
    const auto [it, fresh] = by_name.emplace(name, &f.text);
    if (!fresh && *it->second != f.text) in_memory = false;
  }
  for (const auto& [name, text] : by_name) {
    if (!in_memory || text->empty()) continue;  // an empty file: MuJoCo's own message
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text->size())) != 0) {
      in_memory = false;
      break;
    }
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], text->data(), text->size());
  }
  char err[1000] = "";
  UniqueMjModel m(nullptr, mj_deleteModel);
  try {
    m.reset(mj_loadXML(path.c_str(), in_memory ? vfs.get() : nullptr, err, sizeof err));
  } catch (const std::exception& e) {
    throw ModelError(path + ": " + e.what());
  }
  if (!m) throw ModelError(path + ": cannot load the model: " + ExplainCompileError(err));
  if (err[0]) throw ModelError(path + ": " + err);
  return m;
}

std::string ModelIdentity(const std::vector<ModelFile>& files) {
  std::uint64_t h = 1469598103934665603ull;
  auto eat = [&h](const std::string& bytes) {
    for (unsigned char ch : bytes) h = (h ^ ch) * 1099511628211ull;
    h = (h ^ 0xff) * 1099511628211ull;  // a separator no name ends with
  };
  for (const auto& f : files) {
    eat(f.path);
    eat(f.text);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

std::string ModelIdentity(const std::string& path) { return ModelIdentity(ReadModelFiles(path)); }

}  // namespace wmr
