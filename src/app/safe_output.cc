#include "safe_output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <signal.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <mutex>
#include <random>
#include <sstream>
#include <vector>

#include "file_tree.h"
#include "output.h"
#include "regular_file.h"
#include "runner.h"  // StopRequested

namespace fs = std::filesystem;

namespace wmr {

namespace {

std::string Quoted(const std::string& s) { return "'" + s + "'"; }

std::string Unslashed(std::string s) {
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string MarkerText(const std::string& kind) {
  return "wmr " + kind + " output. `wmr ... --force` replaces only directories that hold this file.\n";
}

// a's components are a prefix of b's (both absolute and normal; a trailing separator, an empty
// last component, counts for nothing)
bool IsAncestorOrSelf(const fs::path& a, const fs::path& b) {
  auto names = [](const fs::path& p) {
    std::vector<fs::path> v;
    for (const auto& c : p)
      if (!c.empty()) v.push_back(c);
    return v;
  };
  const auto na = names(a), nb = names(b);
  return na.size() <= nb.size() && std::equal(na.begin(), na.end(), nb.begin());
}

// Staging folders: .NAME.partial-HOST-PID-TOKEN, with NAME cut to kStageNameBytes and HOST to
// kHostBytes (a 200-byte name and a 64-byte host stay within NAME_MAX), and a file
// kStagingFile holding TOKEN, random for each folder. Only a folder whose file holds the token
// of its name, and whose marker no live process locks, is ever taken for a stale one of ours.
constexpr std::size_t kStageNameBytes = 100, kHostBytes = 64;
constexpr const char* kStagingFile = ".wmr-staging";

// The first `n` bytes of `s`, not cutting a UTF-8 sequence.
std::string Prefix(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

std::string HostName() {
  char buf[256] = "";
  if (gethostname(buf, sizeof buf - 1) != 0) return "host";
  std::string h = Prefix(buf, kHostBytes);
  for (char& c : h)
    if (c == '/' || c == '-') c = '_';
  return h.empty() ? "host" : h;
}

std::string RandomToken() {
  static std::mutex m;
  static std::random_device device;  // the kernel's random source
  std::lock_guard<std::mutex> lock(m);
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x%08x", device(), device());
  return buf;
}

std::string StagePrefix(const fs::path& target) {
  return "." + Prefix(target.filename().string(), kStageNameBytes) + ".partial-";
}

std::string StageName(const fs::path& target, const std::string& token) {
  return StagePrefix(target) + HostName() + "-" + std::to_string(::getpid()) + "-" + token;
}

// A visible name beside `target` for what wmr keeps there (`what`: kept, replaced).
fs::path BesideName(const fs::path& target, const std::string& what) {
  return target.parent_path() / (target.filename().string() + ".wmr-" + what + "-" + std::to_string(::getpid()));
}

// The token a staging folder's kStagingFile holds, or empty.
std::string StagingToken(const fs::path& dir) {
  try {
    std::string t = ReadRegularFile((dir / kStagingFile).string(), {64, true});
    if (!t.empty() && t.back() == '\n') t.pop_back();
    return t;
  } catch (const FileError&) {
    return {};
  }
}

// Staging folders beside `target` left by processes of this host that no longer exist.
void CleanStale(const fs::path& target) {
  const std::string prefix = StagePrefix(target), host = HostName();
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());  // HOST-PID-TOKEN
    const auto c = rest.rfind('-');
    if (c == std::string::npos || c == 0) continue;
    const auto p = rest.rfind('-', c - 1);
    if (p == std::string::npos || rest.substr(0, p) != host) continue;
    const std::string token = rest.substr(c + 1);
    const long pid = std::strtol(rest.substr(p + 1, c - p - 1).c_str(), nullptr, 10);
    // its owner holds a lock on the marker while it lives (in any PID namespace)
    if (pid <= 0 || token.size() != 16 || !IsWmrOutput(it->path()) || StagingToken(it->path()) != token ||
        LockedByLiveProcess(it->path() / kMarker))
      continue;
    if (const std::string left = RemoveTree(it->path()); left.empty())
      std::cerr << "wmr: removed " << it->path().string() << ", the staging folder of process " << pid
                << ", which ended before finishing\n";
    else
      std::cerr << "wmr: could not remove all of " << it->path().string() << ", the staging folder of process "
                << pid << ": " << left << " is left\n";
  }
}

// The part of the absolute `abs` that does not exist when a ".." follows it: the file system
// cannot resolve such a path (and wmr never resolves one lexically). Empty otherwise.
fs::path MissingBeforeDotDot(const fs::path& abs) {
  fs::path acc, missing;
  std::error_code ec;
  for (const auto& c : abs) {
    if (!missing.empty() && c == "..") return missing;
    acc /= c;
    if (missing.empty() && !c.empty() && !fs::exists(acc, ec)) missing = acc;
  }
  return {};
}

}  // namespace

fs::path ResolveOutput(const std::string& typed, const std::string& what) {
  if (typed.empty()) throw OutputError(what + " is empty");
  std::error_code ec;
  std::string str = fs::absolute(fs::path(typed), ec).string();
  if (ec) throw OutputError(what + " " + Quoted(typed) + ": " + ec.message());
  while (str.size() > 1 && str.back() == '/') str.pop_back();  // "dir/" names dir
  const fs::path abs(str);
  if (const fs::path missing = MissingBeforeDotDot(abs); !missing.empty())
    throw OutputError(what + " " + Quoted(typed) + ": " + missing.string() +
                      " does not exist, so the '..' after it names nothing: give the directory itself");
  const fs::path last = abs.filename();
  // "." and ".." name a directory by reference: resolved as the file system does (symlinks
  // first), never lexically; otherwise the parent is resolved and the last name kept as typed
  const fs::path target = last == "." || last == ".." || last.empty()
                              ? fs::canonical(abs, ec)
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
  std::string text;
  try {
    text = ReadRegularFile((dir / kMarker).string(), {4096, true});
  } catch (const FileError&) {
    return {};
  }
  std::istringstream in(text);
  std::string wmr, kind;
  in >> wmr >> kind;
  return wmr == "wmr" ? kind : std::string();
}

bool LockedByLiveProcess(const fs::path& file) {
  // fails closed: only a lock actually taken (or no file at all) says "no live owner". A shared
  // lock, which a read-only descriptor can take on every file system, conflicts with the owner's
  // exclusive one. Non-blocking: a FIFO in its place never holds the caller.
  const int fd = ::open(file.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) return errno != ENOENT;
  struct stat st {};
  const bool free = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && ::flock(fd, LOCK_SH | LOCK_NB) == 0;
  ::close(fd);
  return !free;
}

bool IsWmrOutput(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(fs::symlink_status(dir, ec)) &&
         fs::is_regular_file(fs::symlink_status(dir / kMarker, ec));
}

bool PathsOverlap(const fs::path& a, const fs::path& b) { return IsAncestorOrSelf(a, b) || IsAncestorOrSelf(b, a); }

void WriteMarker(const fs::path& dir, const std::string& kind) { WriteFileAtomic((dir / kMarker).string(), MarkerText(kind)); }

void CheckReplaceable(const fs::path& target, bool force, const std::string& typed, const std::string& kind) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (fs::is_symlink(st)) throw OutputError(Quoted(typed) + " is a symbolic link: refused");
  if (!force) throw OutputError("output directory " + typed + " exists (use --force to replace it)");
  if (!fs::is_directory(st))
    throw OutputError(Quoted(typed) + " exists and is not a directory: --force replaces only a directory wmr wrote");
  const bool empty = fs::is_empty(target, ec) && !ec;
  if (!empty && !IsWmrOutput(target))
    throw OutputError(Quoted(typed) + " was not written by wmr (it holds no " + kMarker +
                      " file): --force does not replace it; remove it yourself or choose another path");
  // all of it must be wmr's: plain files and directories on the target's own file system
  if (std::string why = ForeignEntry(target); !why.empty()) {
    if (why.rfind(target.string(), 0) == 0) why = Unslashed(typed) + why.substr(target.string().size());
    throw OutputError(Quoted(typed) + " holds " + why +
                      ": --force replaces only a directory of wmr's plain files, on one file system; "
                      "remove it yourself or choose another path");
  }
  if (LockedByLiveProcess(target / ".wmr-lock") || LockedByLiveProcess(target / kMarker))
    throw OutputError(Quoted(typed) + " is being written by a running wmr (a sweep, or a staging folder): refused");
  if (empty) return;
  if (const std::string found = MarkerKind(target); found != kind)
    throw OutputError(Quoted(typed) + " holds a wmr " + (found.empty() ? std::string("(unreadable)") : found) +
                      " output: --force here replaces only a " + kind +
                      " output; remove it yourself or choose another path");
}

fs::path PrepareNamedOutputs(const std::string& typed, bool force, const std::string& kind, const std::string& what,
                             bool create) {
  const fs::path target = ResolveOutput(typed, what);
  CheckReplaceable(target, force, typed, kind);
  if (!create) return target;
  std::error_code ec;
  fs::create_directories(target, ec);
  if (ec) throw OutputError("cannot create " + typed + ": " + ec.message());
  if (!IsWmrOutput(target)) WriteMarker(target, kind);
  return target;
}

void CheckReplaceableFile(const fs::path& target, bool force, const std::string& typed) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (!fs::exists(st)) return;
  if (!fs::is_regular_file(st)) throw OutputError(Quoted(typed) + " exists and is not a regular file: refused");
  if (!force) throw OutputError(Quoted(typed) + " exists (use --force to replace it)");
}

namespace {
std::atomic<bool> g_writing{false};
static_assert(std::atomic<bool>::is_always_lock_free, "WritingBegun is read in signal handlers");
}  // namespace

void BeginWriting() { g_writing.store(true); }
bool WritingBegun() { return g_writing.load(); }

Staging::Staging(fs::path target, std::string kind, std::string typed)
    : target_(std::move(target)), kind_(std::move(kind)), typed_(std::move(typed)) {
  BeginWriting();
  std::error_code ec;
  fs::create_directories(target_.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + target_.parent_path().string() + ": " + ec.message());
  CleanStale(target_);
  existed_ = fs::exists(fs::symlink_status(target_, ec));
  const std::string token = RandomToken();
  stage_ = target_.parent_path() / StageName(target_, token);
  if (!fs::create_directory(stage_, ec) || ec)
    throw std::runtime_error("cannot create " + stage_.string() + ": " + (ec ? ec.message() : "it exists"));
  // the marker is locked before it is renamed into place, and the token written after: no other
  // process ever sees this folder as stale (an unlocked marker and the token of its name)
  const std::string tmp = (stage_ / ".marker.tmp").string(), text = MarkerText(kind_);
  lock_fd_ = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  const bool ok = lock_fd_ >= 0 && ::flock(lock_fd_, LOCK_EX | LOCK_NB) == 0 &&
                  ::write(lock_fd_, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::rename(tmp.c_str(), (stage_ / kMarker).c_str()) == 0;
  const int err = errno;
  std::string why = ok ? std::string() : "cannot write " + (stage_ / kMarker).string() + ": " + std::strerror(err);
  if (ok) {
    try {
      WriteFileAtomic((stage_ / kStagingFile).string(), token + "\n");
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  if (!why.empty()) {
    if (lock_fd_ >= 0) ::close(lock_fd_);
    lock_fd_ = -1;
    RemoveTree(stage_);
    throw std::runtime_error(why);
  }
}

Staging::~Staging() {
  if (!committed_) RemoveTree(stage_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

namespace {
// The old output, swapped out to `old`: removed now. What cannot be removed (a mount point that
// appeared inside it, permissions) is left under a visible name beside the target, and said.
void RemoveOld(const fs::path& old, const fs::path& target) {
  const std::string left = RemoveTree(old);
  if (left.empty()) return;
  const fs::path visible = BesideName(target, "replaced");
  const bool moved = ::renameat2(AT_FDCWD, old.c_str(), AT_FDCWD, visible.c_str(), RENAME_NOREPLACE) == 0;
  std::cerr << "wmr: the replaced output could not be removed whole (" << left << "); what is left is in "
            << (moved ? visible : old).string() << "\n";
}
}  // namespace

void Staging::Commit(bool force) {
  if (committed_) throw std::logic_error("Staging committed twice");
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(target_, ec));
  // an interrupted command never replaces an output (an interrupted --force rerun leaves the
  // complete result it was to replace); it fills only a new target, marked incomplete
  if (exists && StopRequested())
    throw OutputError("interrupted: " + typed_ + " is left as it was (the interrupted output is discarded)");
  // from here the folder is no longer a staging folder: nothing takes it for a stale one
  if (::unlink((stage_ / kStagingFile).c_str()) != 0)
    throw std::runtime_error("cannot write " + stage_.string() + ": " + std::strerror(errno));
  if (!exists) {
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
    CheckReplaceable(target_, force, typed_, kind_);
  } catch (const OutputError& e) {
    const fs::path kept = BesideName(target_, "kept");
    if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, kept.c_str(), RENAME_NOREPLACE) == 0) {
      committed_ = true;
      throw OutputError(std::string(e.what()) + (existed_ ? "" : " (it appeared while wmr was working)") +
                        "; the new output is in " + kept.string());
    }
    throw;
  }
  if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    RemoveOld(stage_, target_);  // now the old directory
    return;
  }
  if (errno != EINVAL && errno != ENOSYS)
    throw std::runtime_error("cannot replace " + target_.string() + ": " + std::strerror(errno));
  // fallback: move the old one aside under a visible name, then move in
  const fs::path old = BesideName(target_, "replaced");
  if (::rename(target_.c_str(), old.c_str()) != 0)
    throw std::runtime_error("cannot move " + target_.string() + " aside: " + std::strerror(errno));
  if (::rename(stage_.c_str(), target_.c_str()) != 0) {
    const int err = errno;
    ::rename(old.c_str(), target_.c_str());
    throw std::runtime_error("cannot rename " + stage_.string() + " to " + target_.string() + ": " + std::strerror(err));
  }
  committed_ = true;
  RemoveOld(old, target_);
}

}  // namespace wmr
