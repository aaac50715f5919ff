#include "regular_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

namespace wmr {

namespace {

std::string KindProblem(mode_t m) {
  return std::string("not a regular file (") +
         (S_ISDIR(m) ? "a directory" : S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) || S_ISBLK(m) ? "a device"
                                     : S_ISLNK(m) ? "a symbolic link" : "a socket or other") + ")";
}

std::string TooLarge(std::size_t limit) {
  return limit >= (std::size_t{1} << 20) ? "the file is larger than " + std::to_string(limit >> 20) + " MB"
                                         : "the file is larger than " + std::to_string(limit) + " bytes";
}

}  // namespace

std::string RegularFileProblem(const std::string& path, std::size_t limit) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return std::string("cannot open the file for reading: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return KindProblem(st.st_mode);
  if (static_cast<std::uintmax_t>(st.st_size) > limit) return TooLarge(limit);
  return {};
}

int OpenRegularFile(const std::string& path, const ReadOptions& o) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY | (o.no_follow ? O_NOFOLLOW : 0));
  if (fd < 0) {
    if (errno == ELOOP && o.no_follow) throw FileError(path, KindProblem(S_IFLNK));
    throw FileError(path, std::string("cannot open the file for reading: ") + std::strerror(errno));
  }
  struct stat st;
  std::string why;
  if (::fstat(fd, &st) != 0) why = std::string("cannot read the file: ") + std::strerror(errno);
  else if (!S_ISREG(st.st_mode)) why = KindProblem(st.st_mode);
  else if (static_cast<std::uintmax_t>(st.st_size) > o.limit) why = TooLarge(o.limit);
  if (!why.empty()) {
    ::close(fd);
    throw FileError(path, why);
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);  // a regular file: reads as usual
  return fd;
}

std::string ReadRegularFile(const std::string& path, const ReadOptions& o) {
  const int fd = OpenRegularFile(path, o);
  std::string text;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw FileError(path, std::string("read error: ") + std::strerror(err));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > o.limit) {  // grew since it was opened
      ::close(fd);
      throw FileError(path, TooLarge(o.limit));
    }
  }
  ::close(fd);
  return text;
}

}  // namespace wmr
