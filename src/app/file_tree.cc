#include "file_tree.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

namespace fs = std::filesystem;

namespace wmr {

namespace {

// Where an entry lives: its device and mount, and its type.
struct Node {
  unsigned dev_major = 0, dev_minor = 0;
  bool has_mount_id = false;
  std::uint64_t mount_id = 0;
  bool mount_root = false;  // the root of a mount (statx's attribute, when the kernel says)
  mode_t mode = 0;
};

// statx of `name` under `dirfd` (AT_EMPTY_PATH with an empty name: dirfd itself), never
// following a link; fstatat where statx is missing. False with errno set.
bool StatAt(int dirfd, const char* name, Node& n) {
  const int flags = AT_SYMLINK_NOFOLLOW | AT_NO_AUTOMOUNT | (*name ? 0 : AT_EMPTY_PATH);
  struct statx sx {};
  if (::statx(dirfd, name, flags, STATX_TYPE | STATX_MNT_ID, &sx) == 0) {
    n.dev_major = sx.stx_dev_major;
    n.dev_minor = sx.stx_dev_minor;
    n.has_mount_id = (sx.stx_mask & STATX_MNT_ID) != 0;
    n.mount_id = sx.stx_mnt_id;
    n.mount_root = (sx.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT) && (sx.stx_attributes & STATX_ATTR_MOUNT_ROOT);
    n.mode = sx.stx_mode;
    return true;
  }
  if (errno != ENOSYS) return false;
  struct stat st {};
  if (::fstatat(dirfd, name, &st, flags & ~AT_NO_AUTOMOUNT) != 0) return false;
  n.dev_major = major(st.st_dev);
  n.dev_minor = minor(st.st_dev);
  n.mode = st.st_mode;
  return true;
}

// `n` lies on the mount of `root` (and is not the root of another mount).
bool SameMount(const Node& root, const Node& n) {
  if (root.dev_major != n.dev_major || root.dev_minor != n.dev_minor) return false;
  if (root.has_mount_id && n.has_mount_id) return root.mount_id == n.mount_id;
  return !n.mount_root;
}

std::string KindOf(mode_t m) {
  if (S_ISLNK(m)) return "a symbolic link";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  if (S_ISCHR(m) || S_ISBLK(m)) return "a device";
  return "not a regular file";
}

std::string Errno(const std::string& path) { return path + " (" + std::strerror(errno) + ")"; }

// The names in the directory open at `fd` (read through a duplicate: `fd` stays usable).
bool Names(int fd, std::vector<std::string>& names) {
  const int dup = ::fcntl(fd, F_DUPFD_CLOEXEC, 0);
  if (dup < 0) return false;
  DIR* d = ::fdopendir(dup);
  if (!d) {
    ::close(dup);
    return false;
  }
  ::rewinddir(d);
  errno = 0;
  while (const dirent* e = ::readdir(d)) {
    if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0) names.emplace_back(e->d_name);
    errno = 0;
  }
  const int err = errno;
  ::closedir(d);
  errno = err;
  return err == 0;
}

// Opens the directory `name` under `fd` and checks it is still on root's mount (it may have been
// replaced since it was looked at). -1 otherwise.
int OpenSubdir(int fd, const std::string& name, const Node& root) {
  const int sub = ::openat(fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (sub < 0) return -1;
  Node n;
  if (!StatAt(sub, "", n) || !SameMount(root, n)) {
    ::close(sub);
    errno = EXDEV;
    return -1;
  }
  return sub;
}

std::string Foreign(int fd, const Node& root, const std::string& rel, int depth) {
  if (depth > kMaxTreeDepth) return rel + " (deeper than " + std::to_string(kMaxTreeDepth) + " levels)";
  std::vector<std::string> names;
  if (!Names(fd, names)) return Errno(rel);
  for (const auto& name : names) {
    const std::string path = rel + "/" + name;
    Node n;
    if (!StatAt(fd, name.c_str(), n)) return Errno(path);
    if (!SameMount(root, n)) return path + " (a mount point: another file system is mounted there)";
    if (S_ISREG(n.mode)) continue;
    if (!S_ISDIR(n.mode)) return path + " (" + KindOf(n.mode) + ")";
    const int sub = OpenSubdir(fd, name, root);
    if (sub < 0) return Errno(path);
    std::string why = Foreign(sub, root, path, depth + 1);
    ::close(sub);
    if (!why.empty()) return why;
  }
  return {};
}

void Note(std::string& left, const std::string& what) {
  if (left.empty()) left = what;
}

// Removes every entry under the directory open at `fd` that lies on root's mount.
void RemoveUnder(int fd, const Node& root, const std::string& rel, int depth, std::string& left) {
  std::vector<std::string> names;
  if (!Names(fd, names)) return Note(left, Errno(rel));
  for (const auto& name : names) {
    const std::string path = rel + "/" + name;
    Node n;
    if (!StatAt(fd, name.c_str(), n)) {
      if (errno != ENOENT) Note(left, Errno(path));
      continue;
    }
    if (!SameMount(root, n)) {
      Note(left, path + " (a mount point: wmr never removes what lies on another file system)");
      continue;
    }
    if (S_ISDIR(n.mode)) {
      if (depth >= kMaxTreeDepth) {
        Note(left, path + " (deeper than " + std::to_string(kMaxTreeDepth) + " levels)");
        continue;
      }
      const int sub = OpenSubdir(fd, name, root);
      if (sub < 0) {
        Note(left, Errno(path));
        continue;
      }
      RemoveUnder(sub, root, path, depth + 1, left);
      ::close(sub);
    }
    if (::unlinkat(fd, name.c_str(), S_ISDIR(n.mode) ? AT_REMOVEDIR : 0) != 0 && errno != ENOENT &&
        !(errno == ENOTEMPTY && !left.empty()))
      Note(left, Errno(path));
  }
}

// The directory `dir` opened under its parent, checked to be on the parent's mount. -1 and
// `why` (empty when there is nothing at `dir`) otherwise; `parent` is open on success.
int OpenTop(const fs::path& dir, int& parent, Node& root, std::string& why) {
  const fs::path up = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  parent = ::open(up.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (parent < 0) {
    if (errno != ENOENT) why = Errno(dir.string());
    return -1;
  }
  const std::string name = dir.filename().string();
  Node above, n;
  if (!StatAt(parent, "", above) || !StatAt(parent, name.c_str(), n)) {
    if (errno != ENOENT) why = Errno(dir.string());
    ::close(parent);
    return -1;
  }
  if (!SameMount(above, n)) {
    why = dir.string() + " (a mount point: another file system is mounted there)";
    ::close(parent);
    return -1;
  }
  const int fd = S_ISDIR(n.mode) ? OpenSubdir(parent, name, above) : -1;
  if (fd < 0) {
    why = S_ISDIR(n.mode) ? Errno(dir.string()) : "-";  // "-": not a directory, for the caller to unlink
    ::close(parent);
    return -1;
  }
  root = n;
  return fd;
}

}  // namespace

std::string ForeignEntry(const fs::path& dir) {
  int parent = -1;
  Node root;
  std::string why;
  const int fd = OpenTop(dir, parent, root, why);
  if (fd < 0) return why == "-" ? dir.string() + " (not a directory)" : why;
  why = Foreign(fd, root, dir.string(), 1);
  ::close(fd);
  ::close(parent);
  return why;
}

std::string RemoveTree(const fs::path& dir) {
  int parent = -1;
  Node root;
  std::string left;
  const int fd = OpenTop(dir, parent, root, left);
  if (fd < 0) {
    if (left != "-") return left;
    if (::unlink(dir.c_str()) != 0 && errno != ENOENT) return Errno(dir.string());
    return {};
  }
  RemoveUnder(fd, root, dir.string(), 1, left);
  ::close(fd);
  if (left.empty() && ::unlinkat(parent, dir.filename().c_str(), AT_REMOVEDIR) != 0 && errno != ENOENT)
    left = Errno(dir.string());
  ::close(parent);
  return left;
}

}  // namespace wmr
