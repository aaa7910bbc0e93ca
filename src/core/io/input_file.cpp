#include <halleyvs/input_file.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>

namespace hvs {

std::string readFileBounded(const std::string &path, const std::string &what, std::size_t max_bytes)
{
  const std::string shown = excerpt(path, kMaxQuotedPath);
  int fd = -1;
  do // a FIFO waits here for its writer, as a shell's redirection does
    fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY | O_CLOEXEC);
  while (fd < 0 && errno == EINTR);
  if (fd < 0)
    throw Exception(vpException::ioError, shown + ": cannot read " + what);
  struct stat st {
  };
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    ::close(fd);
    throw Exception(vpException::ioError, shown + ": cannot read " + what + " (it is a folder)");
  }
  std::string text;
  std::vector<char> chunk(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd, chunk.data(), chunk.size());
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw Exception(vpException::ioError, shown + ": error while reading " + what + " (" + std::strerror(err) + ")");
    }
    if (n == 0)
      break;
    if (const void *nul = std::memchr(chunk.data(), '\0', static_cast<std::size_t>(n))) {
      ::close(fd);
      const auto at = text.size() + static_cast<std::size_t>(static_cast<const char *>(nul) - chunk.data()) + 1;
      throw Exception(vpException::ioError, shown + ": " + what + " is not text: a NUL byte at byte " +
                                                std::to_string(at) + " (at most " + std::to_string(max_bytes) +
                                                " bytes of text are read)");
    }
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      throw Exception(vpException::ioError,
                      shown + ": " + what + " is longer than its bound, " + std::to_string(max_bytes) + " bytes");
    }
    text.append(chunk.data(), static_cast<std::size_t>(n));
  }
  ::close(fd);
  return text;
}

} // namespace hvs
