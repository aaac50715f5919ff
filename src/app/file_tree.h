// Walking and removing a directory tree without leaving its file system, for `--force` and the
// staging folders: no symbolic link is followed and no mount point entered (a bind mount of the
// same file system included: mounts are told apart by their mount id, not only by device).
#pragma once

#include <filesystem>
#include <string>

namespace wmr {

// Deeper than any directory wmr writes (a compare output is three levels deep).
inline constexpr int kMaxTreeDepth = 32;

// Why the tree at `dir` is not wholly plain files and directories on one mount: names the first
// entry that is a mount point, on another file system, a symbolic link, a FIFO, socket or
// device, or deeper than kMaxTreeDepth (or that cannot be read). Empty if there is none.
std::string ForeignEntry(const std::filesystem::path& dir);

// Removes `dir` and everything under it, staying on the mount of `dir`: an entry that is a mount
// point (or on another file system) is left, with the directories above it, and the returned
// text names what was left and why (empty: all removed, or nothing was there). A `dir` that is
// itself a mount point is left whole. A symbolic link is removed, never followed.
std::string RemoveTree(const std::filesystem::path& dir);

}  // namespace wmr
