// A sweep's directory: resumed in place, under a lock, only if it holds the same sweep.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace wmr::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

// A sweep directory is resumed in place: it must be absent, empty, or a sweep wmr wrote.
fs::path SweepTarget(const std::string& typed);

// flock on DIR/.wmr-lock, held for the process's life of the sweep: a second sweep on the
// same directory (a requeued job, a second terminal) is refused instead of doubling lines.
class DirLock {
 public:
  DirLock(const fs::path& dir, const std::string& typed);
  ~DirLock();
  DirLock(DirLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// Creates or reopens a sweep directory under its lock; a directory of another sweep (its
// sweep.json differs) is refused, naming what differs, as are lines without a sweep.json.
DirLock OpenSweepDir(const fs::path& dir, const std::string& typed, const json& manifest);

}  // namespace wmr::sweep
