// Every file wmr reads (scenarios, sweeps, models and their includes, manifests, result lines,
// markers) is opened through these: a FIFO, device, socket or directory where a file is expected
// is refused before anything waits on it (opening a FIFO blocks, /dev/zero never ends).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace wmr {

// A path that is not a readable regular file of at most the limit; what() is "PATH: why".
class FileError : public std::runtime_error {
 public:
  FileError(std::string path, std::string why)
      : std::runtime_error(path + ": " + why), path_(std::move(path)), why_(std::move(why)) {}
  const std::string& path() const { return path_; }
  const std::string& why() const { return why_; }

 private:
  std::string path_, why_;
};

struct ReadOptions {
  std::size_t limit = std::size_t{1} << 30;  // [bytes]
  bool no_follow = false;                    // refuse a symbolic link (wmr's own files: markers, locks)
};

// Why `path` is not a regular file of at most `limit` bytes ("not a regular file (a FIFO)", ...);
// empty if it is one. Looks without opening.
std::string RegularFileProblem(const std::string& path, std::size_t limit);

// Opens `path` for reading, non-blocking (the open never waits), and checks on the open file
// that it is a regular file within the limit. Returns the descriptor (close-on-exec) or throws
// FileError.
int OpenRegularFile(const std::string& path, const ReadOptions& o = {});

// The whole content of the regular file `path`. Throws FileError.
std::string ReadRegularFile(const std::string& path, const ReadOptions& o = {});

}  // namespace wmr
