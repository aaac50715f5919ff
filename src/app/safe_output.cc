#include "safe_output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

#include "output.h"

namespace fs = std::filesystem;

namespace wmr {

namespace {

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

// a's components are a prefix of b's (both absolute and normal)
bool IsAncestorOrSelf(const fs::path& a, const fs::path& b) {
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

std::string HostName() {
  char buf[256] = "";
  if (gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h = buf;
  for (char& c : h)
    if (c == '/' || c == '-') c = '_';
  return h.empty() ? "host" : h;
}

std::atomic<unsigned> g_counter{0};

std::string StagePrefix(const fs::path& target) { return "." + target.filename().string() + ".partial-"; }

std::string StageName(const fs::path& target) {
  return StagePrefix(target) + HostName() + "-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++);
}

// Staging folders beside `target` left by processes of this host that no longer exist.
void CleanStale(const fs::path& target) {
  const std::string prefix = StagePrefix(target), host = HostName();
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // HOST-PID-COUNTER
    const auto c = rest.rfind('-');
    if (c == std::string::npos || c == 0) continue;
    const auto p = rest.rfind('-', c - 1);
    if (p == std::string::npos || rest.substr(0, p) != host) continue;
    const long pid = std::strtol(rest.substr(p + 1, c - p - 1).c_str(), nullptr, 10);
    // its owner holds a lock on the marker while it lives (in any PID namespace)
    if (pid <= 0 || !IsWmrOutput(it->path()) || LockedByLiveProcess(it->path() / kMarker)) continue;
    std::error_code rm;
    fs::remove_all(it->path(), rm);
    if (!rm)
      std::cerr << "wmr: removed " << it->path().string() << ", the staging folder of process " << pid
                << ", which ended before finishing\n";
  }
}

}  // namespace

fs::path ResolveOutput(const std::string& typed, const std::string& what) {
  if (typed.empty()) throw OutputError(what + " is empty");
  std::error_code ec;
  std::string str = fs::absolute(fs::path(typed), ec).string();
  if (ec) throw OutputError(what + " " + Quoted(typed) + ": " + ec.message());
  while (str.size() > 1 && str.back() == '/') str.pop_back();  // "dir/" names dir
  const fs::path abs(str);
  const fs::path last = abs.filename();
  // "." and ".." name a directory by reference: resolved as the file system does (symlinks
  // first), never lexically; otherwise the parent is resolved and the last name kept as typed
  const fs::path target = last == "." || last == ".." || last.empty()
                              ? fs::weakly_canonical(abs, ec)
                              : fs::weakly_canonical(abs.parent_path(), ec) / last;
  if (ec) throw OutputError(what + " " + Quoted(typed) + ": " + ec.message());
  if (!target.has_filename() || target == target.root_path())
    throw OutputError(what + " " + Quoted(typed) + " is the filesystem root: refused");
  if (target.filename().string().size() > 200)  // room for the staging suffix within NAME_MAX
    throw OutputError(what + " " + Quoted(typed) + ": the name is longer than 200 bytes");

  const fs::path cwd = fs::current_path(ec);
  if (!ec && IsAncestorOrSelf(target, cwd))
    throw OutputError(what + " " + Quoted(typed) + " is the current directory or one of its parents: refused");
  if (const char* home = std::getenv("HOME"); home && *home) {
    const fs::path h = fs::weakly_canonical(fs::path(home), ec);
    if (!ec && IsAncestorOrSelf(target, h))
      throw OutputError(what + " " + Quoted(typed) + " is the home directory or one of its parents: refused");
  }
  if (fs::is_symlink(fs::symlink_status(target, ec)))
    throw OutputError(what + " " + Quoted(typed) +
                      " is a symbolic link: wmr neither writes through nor replaces one (give the path it points to)");
  return target;
}

std::string MarkerKind(const fs::path& dir) {
  if (!IsWmrOutput(dir)) return {};
  std::ifstream f(dir / kMarker);
  std::string wmr, kind;
  f >> wmr >> kind;
  return wmr == "wmr" ? kind : std::string();
}

bool LockedByLiveProcess(const fs::path& file) {
  // fails closed: only a lock actually taken (or no file at all) says "no live owner". A shared
  // lock, which a read-only descriptor can take on every file system, conflicts with the owner's
  // exclusive one.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return errno != ENOENT;
  const bool free = ::flock(fd, LOCK_SH | LOCK_NB) == 0;
  ::close(fd);
  return !free;
}

bool IsWmrOutput(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(fs::symlink_status(dir, ec)) &&
         fs::is_regular_file(fs::symlink_status(dir / kMarker, ec));
}

void WriteMarker(const fs::path& dir, const std::string& kind) {
  WriteFileAtomic((dir / kMarker).string(),
                  "wmr " + kind + " output. `wmr ... --force` replaces only directories that hold this file.\n");
}

void CheckReplaceable(const fs::path& target, bool force, const std::string& typed) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st)) throw OutputError(Quoted(typed) + " is a symbolic link: refused");
  if (!force) throw OutputError("output directory " + typed + " exists (use --force to replace it)");
  if (!fs::is_directory(st))
    throw OutputError(Quoted(typed) + " exists and is not a directory: --force replaces only a directory wmr wrote");
  if (LockedByLiveProcess(target / ".wmr-lock") || LockedByLiveProcess(target / kMarker))
    throw OutputError(Quoted(typed) + " is being written by a running wmr (a sweep, or a staging folder): refused");
  if (IsWmrOutput(target) || fs::is_empty(target, ec)) return;
  throw OutputError(Quoted(typed) + " was not written by wmr (it holds no " + kMarker +
                    " file): --force does not replace it; remove it yourself or choose another path");
}

void CheckReplaceableFile(const fs::path& target, bool force, const std::string& typed) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_regular_file(st)) throw OutputError(Quoted(typed) + " exists and is not a regular file: refused");
  if (!force) throw OutputError(Quoted(typed) + " exists (use --force to replace it)");
}

Staging::Staging(fs::path target, std::string kind, std::string typed)
    : target_(std::move(target)), kind_(std::move(kind)), typed_(std::move(typed)) {
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + target_.parent_path().string() + ": " + ec.message());
  CleanStale(target_);
  stage_ = target_.parent_path() / StageName(target_);
  if (!fs::create_directory(stage_, ec) || ec)
    throw std::runtime_error("cannot create " + stage_.string() + ": " + (ec ? ec.message() : "it exists"));
  // the marker is locked before it is renamed into place, so no other process ever sees this
  // folder with an unlocked marker (which would make it look stale)
  const std::string tmp = (stage_ / ".marker.tmp").string();
  const std::string text = "wmr " + kind_ + " output. `wmr ... --force` replaces only directories that hold this file.\n";
  lock_fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  const bool ok = lock_fd_ >= 0 && ::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0 &&
                  ::write(lock_fd_, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::rename(tmp.c_str(), (stage_ / kMarker).c_str()) == 0;
  if (!ok) {
    const int err = errno;
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    fs::remove_all(stage_, ec);
    throw std::runtime_error("cannot write " + (stage_ / kMarker).string() + ": " + std::strerror(err));
  }
}

Staging::~Staging() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(stage_, ec);
  }
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

namespace {
// The old output, swapped out: removed now; said if it cannot be (permissions).
void RemoveOld(const fs::path& old) {
  std::error_code ec;
  fs::remove_all(old, ec);  // remove_all never follows a symlink
  if (ec) std::cerr << "wmr: could not remove the replaced output, left at " << old.string() << ": " << ec.message() << "\n";
}
}  // namespace

void Staging::Commit(bool force) {
  if (committed_) throw std::logic_error("Staging committed twice");
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(target_, ec))) {
    if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, target_.c_str(), RENAME_NOREPLACE) == 0) {
      committed_ = true;
      return;
    }
    if (errno == EINVAL || errno == ENOSYS) {  // a file system without renameat2 flags
      if (!fs::exists(fs::symlink_status(target_, ec)) && ::rename(stage_.c_str(), target_.c_str()) == 0) {
        committed_ = true;
        return;
      }
    }
    if (errno != EEXIST && errno != ENOTEMPTY)
      throw std::runtime_error("cannot rename " + stage_.string() + " to " + target_.string() + ": " +
                               std::strerror(errno));
  }
  // the target exists (perhaps it appeared while we worked): replace it only if allowed now
  try {
    CheckReplaceable(target_, force, typed_);
  } catch (const OutputError& e) {
    const fs::path kept = target_.parent_path() / (target_.filename().string() + ".wmr-kept-" + std::to_string(::getpid()));
    if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, kept.c_str(), RENAME_NOREPLACE) == 0) {
      committed_ = true;
      throw OutputError(std::string(e.what()) + " (it appeared while wmr was working); the new output is in " +
                        kept.string());
    }
    throw;
  }
  if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    RemoveOld(stage_);  // now the old directory
    return;
  }
  if (errno != EINVAL && errno != ENOSYS)
    throw std::runtime_error("cannot replace " + target_.string() + ": " + std::strerror(errno));
  // fallback: move the old one aside (it stays a staging folder of ours), then move in
  const fs::path old = target_.parent_path() / StageName(target_);
  if (::rename(target_.c_str(), old.c_str()) != 0)
    throw std::runtime_error("cannot move " + target_.string() + " aside: " + std::strerror(errno));
  if (::rename(stage_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    ::rename(old.c_str(), target_.c_str());
    throw std::runtime_error("cannot rename " + stage_.string() + " to " + target_.string() + ": " + std::strerror(err));
  }
  committed_ = true;
  RemoveOld(old);
}

}  // namespace wmr
