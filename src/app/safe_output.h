// The output contract of every command that writes a directory (run, compare, sweep, merge)
// or a file (bench --json, run --video): one implementation, so no command can delete what it
// did not write.
//
// - The path is normalised first (absolute, trailing slashes dropped, `.`/`..` and the parent's
//   symlinks resolved as the file system does; a `..` after a name that does not exist is
//   refused). `/`, the home directory, the current directory and every ancestor of either are
//   refused, as is a target that is a symlink. Paths are compared component by component.
// - Every directory wmr writes holds a marker file (kMarker) naming its kind (run, compare,
//   sweep, merge). `--force` replaces only a directory whose marker names the same kind (or an
//   empty directory), and only when all of it is wmr's: plain files and directories on the
//   target's own file system (a mount point, link, FIFO or device inside is refused).
// - Output is built in a staging folder beside the target and swapped into place atomically
//   (renameat2 RENAME_EXCHANGE); the old directory is removed only after the new one is in
//   place, never through a symlink and never across a mount point (file_tree.h). An
//   interrupted command (SIGINT, SIGTERM) never replaces an existing output.
// - Staging folders (.NAME.partial-HOST-PID-TOKEN, holding the random TOKEN in .wmr-staging)
//   of dead processes on this host are removed on the next write beside them (a live one holds
//   an flock on its marker); a directory a running sweep holds is refused. A directory of the
//   user's is never taken for one: its name would have to carry the token its file holds.
// All refusals throw OutputError before any work is done (exit 2 in the CLI).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace wmr {

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kMarker = ".wmr-output";

// Normalised absolute target for `typed`; throws OutputError for a dangerous path. `what`
// names the option in messages (e.g. "--out").
std::filesystem::path ResolveOutput(const std::string& typed, const std::string& what = "--out");

// Throws OutputError unless `target` is absent, or (force) an empty directory or one wmr wrote
// as an output of `kind` (run, compare, sweep, merge) and all of it wmr's. `typed` is the path
// as the user gave it, for messages.
void CheckReplaceable(const std::filesystem::path& target, bool force, const std::string& typed,
                      const std::string& kind);

// The same for a single output file (a video, bench JSON): absent, or (force) a regular file.
void CheckReplaceableFile(const std::filesystem::path& target, bool force, const std::string& typed);

// A folder a tool writes named files into (a folder of figures): absent (then, if create, made
// with the marker of `kind`), or (force) empty or a folder of wmr's plain files marked `kind`; the
// files the tool writes replace theirs, the rest stays. Returns the normalised target; throws
// OutputError as CheckReplaceable does. `what` names the option in messages.
std::filesystem::path PrepareNamedOutputs(const std::string& typed, bool force, const std::string& kind,
                                          const std::string& what, bool create);

// True if `dir` is a real directory (not a symlink) that holds wmr's marker.
bool IsWmrOutput(const std::filesystem::path& dir);
// The kind written in the marker (run, compare, sweep, merge), or empty.
std::string MarkerKind(const std::filesystem::path& dir);
// True if one of the two (absolute, normal) paths is the other or lies inside it, compared
// component by component (`T/..s0` lies inside `T`; `..s0` is a name).
bool PathsOverlap(const std::filesystem::path& a, const std::filesystem::path& b);
// True if a live process holds an flock on `file` (a running sweep's lock, a staging marker).
bool LockedByLiveProcess(const std::filesystem::path& file);
// Writes the marker into `dir` (kind: run, compare, sweep, merge).
void WriteMarker(const std::filesystem::path& dir, const std::string& kind);

// Marks that this process starts creating its output (a staging folder, a sweep directory,
// bench's or the viewer's work). Before that nothing is written, so a signal handler may end the
// process at once (WritingBegun false: the long checks before a run, a big file's validation);
// after it, a signal asks the work to stop and keep what is complete. Async-signal-safe to read.
void BeginWriting();
bool WritingBegun();

// A staging folder for `target`, removed on destruction unless committed.
class Staging {
 public:
  Staging(std::filesystem::path target, std::string kind, std::string typed);
  ~Staging();
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;

  const std::filesystem::path& dir() const { return stage_; }
  // Puts the staged directory in place of the target. If the target exists it must be
  // replaceable under `force` (checked again now: it may have appeared during the work);
  // otherwise the staged output is kept beside it under a visible name, and OutputError says
  // where. After a stop request (StopRequested) an existing target is never replaced:
  // OutputError, and the staged output is discarded.
  void Commit(bool force);

 private:
  std::filesystem::path target_, stage_;
  std::string kind_, typed_;
  bool committed_ = false;
  bool existed_ = false;  // the target, when the work began
  int lock_fd_ = -1;  // flock on the staging marker while we live: a stale folder is an unlocked one
};

}  // namespace wmr
