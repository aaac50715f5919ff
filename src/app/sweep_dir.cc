#include "sweep_dir.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "regular_file.h"
#include "safe_output.h"
#include "sweep_manifest.h"
#include "sweep_results.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace wmr::sweep {

DirLock::DirLock(const fs::path& dir, const std::string& typed) {
  fd_ = ::open((dir / ".wmr-lock").c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + (dir / ".wmr-lock").string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw OutputError("another wmr sweep is writing " + typed + " now: wait for it, or choose another --out");
  }
}
DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

fs::path SweepTarget(const std::string& typed) {
  const fs::path target = ResolveOutput(typed, "--out");
  std::error_code ec;
  const auto st = fs::status(target, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st)) throw OutputError("'" + typed + "' exists and is not a directory");
    if (MarkerKind(target) != "sweep" && !fs::is_empty(target, ec))
      throw OutputError("'" + typed + "' is not a sweep directory wmr wrote (its " + kMarker +
                        " marker says so): choose another --out");
  }
  return target;
}

DirLock OpenSweepDir(const fs::path& dir, const std::string& typed, const json& manifest) {
  BeginWriting();  // from here a signal stops the runs and keeps the lines written
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + typed + ": " + ec.message());
  DirLock lock(dir, typed);
  const fs::path manifest_path = dir / "sweep.json";
  if (!IsWmrOutput(dir)) WriteMarker(dir, "sweep");  // SweepTarget let only an empty or new one through
  if (fs::exists(fs::symlink_status(manifest_path))) {
    const json old = json::parse(ReadRegularFile(manifest_path.string(), {kMaxManifestBytes, true}), nullptr, false);
    if (const std::string why = EarlierManifest(old, typed); !why.empty())
      throw OutputError(why + "; run the sweep into another --out");
    if (old != manifest)
      throw OutputError(typed + " holds another sweep: its sweep.json differs in " +
                        (old.is_object() ? Differences(old, manifest) : std::string("everything (unreadable)")) +
                        "; choose another --out");
  } else if (fs::file_size(dir / "results.jsonl", ec) > 0 && !ec) {
    throw OutputError(typed + " holds result lines but no sweep.json: what they were run with is unknown, so they "
                              "are not adopted; choose another --out");
  } else {
    WriteText(manifest_path, manifest.dump(2) + "\n");
  }
  return lock;
}

}  // namespace wmr::sweep
