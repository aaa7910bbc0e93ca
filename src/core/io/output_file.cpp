#include <halleyvs/output_file.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <vector>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <halleyvs/exception.h>
#include <halleyvs/excerpt.h>

namespace hvs {

namespace {

constexpr std::size_t kBuffer = 1 << 16; // bytes buffered before a write()
constexpr int kMaxLinks = 40;            // links followed at most (Linux's own limit, ELOOP)

// The temporary files of the OutputFiles alive, for discardUnfinishedFiles(). Never destroyed (a function's static
// would be, at exit, while another thread may still need it).
struct Unfinished {
  std::mutex mutex;
  std::set<std::string> temps;
};

Unfinished &unfinished()
{
  static Unfinished *const u = new Unfinished; // NOLINT(cppcoreguidelines-owning-memory): deliberately never freed
  return *u;
}

std::string quoted(const std::string &path)
{
  return excerpt(path, kMaxQuotedPath);
}

[[noreturn]] void ioFail(const std::string &path, const std::string &what, int err)
{
  throw Exception(vpException::ioError,
                  quoted(path) + ": " + what + (err != 0 ? std::string(" (") + std::strerror(err) + ")" : ""));
}

std::string folderOf(const std::string &path)
{
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

// The descriptor N of this process that `p` names ("/proc/self/fd/N", "/proc/<pid>/fd/N", "/dev/fd/N"), or -1.
int ownDescriptor(const std::string &p)
{
  for (const std::string &prefix : {std::string("/proc/self/fd/"), std::string("/proc/thread-self/fd/"),
                                    "/proc/" + std::to_string(::getpid()) + "/fd/", std::string("/dev/fd/")}) {
    if (p.size() <= prefix.size() || p.compare(0, prefix.size(), prefix) != 0 || p.size() - prefix.size() > 9)
      continue;
    int n = 0;
    for (std::size_t i = prefix.size(); i < p.size(); ++i) {
      if (p[i] < '0' || p[i] > '9')
        return -1;
      n = 10 * n + (p[i] - '0');
    }
    return n;
  }
  return -1;
}

// Where a write to `path` goes.
struct Destination {
  std::string file; // the file to replace: `path` or the final target of its chain of links
  struct stat st {
  };                      // lstat() of `file` when it exists
  bool exists = false;    // whether `file` exists
  int descriptor = -1;    // >= 0: `path` names this process's descriptor (/dev/stdout): written there
  bool proc_link = false; // `path` leads to another process's descriptor (/proc/<pid>/fd/N): opened as it is
};

// Follows the chain of links that `path` names to its final target (a dangling link's target too).
Destination destinationOf(const std::string &path)
{
  Destination d;
  std::string p = path;
  for (int hops = 0;; ++hops) {
    if (::lstat(p.c_str(), &d.st) != 0) {
      if (errno != ENOENT && errno != ENOTDIR) // a missing folder is reported as the temporary file's
        ioFail(path, "cannot be written", errno);
      d.exists = false; // a new path, or the target of a dangling link
      d.file = p;
      return d;
    }
    d.exists = true;
    d.file = p;
    if (!S_ISLNK(d.st.st_mode))
      return d;
    // /dev/stdout, /dev/fd/N: the descriptor itself (its link names "pipe:[N]" or a file the shell opened, which
    // must be written where the shell put it, not replaced).
    if ((d.descriptor = ownDescriptor(p)) >= 0)
      return d;
    if (p.compare(0, 6, "/proc/") == 0) { // a link of /proc names no file to rename onto
      d.proc_link = true;
      return d;
    }
    if (hops == kMaxLinks)
      ioFail(path, "cannot be written", ELOOP);
    std::vector<char> buf(static_cast<std::size_t>(d.st.st_size > 0 ? d.st.st_size : PATH_MAX) + 1);
    const ssize_t n = ::readlink(p.c_str(), buf.data(), buf.size());
    if (n <= 0 || static_cast<std::size_t>(n) >= buf.size())
      ioFail(path, "cannot read the link " + quoted(p), n < 0 ? errno : ENAMETOOLONG);
    const std::string link(buf.data(), static_cast<std::size_t>(n));
    p = link.front() == '/' ? link : folderOf(p) + link;
  }
}

// A connected stream socket to the socket file `path`, or -1 (errno set).
int connectSocket(const std::string &path)
{
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof(addr.sun_path)) {
    errno = ENAMETOOLONG;
    return -1;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0)
    return -1;
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API takes a sockaddr
  if (::connect(fd, reinterpret_cast<const sockaddr *>(&addr), sizeof(addr)) != 0) {
    const int err = errno;
    ::close(fd);
    errno = err;
    return -1;
  }
  return fd;
}

} // namespace

void discardUnfinishedFiles()
{
  Unfinished &u = unfinished();
  u.mutex.lock(); // never unlocked: no OutputFile is created, committed or removed after this
  for (const std::string &t : u.temps)
    ::unlink(t.c_str());
}

OutputFile::OutputFile(const std::string &path) : path_(path)
{
  if (path.empty())
    ioFail(path, "cannot be written (an empty path)", 0);
  const Destination d = destinationOf(path);
  target_ = d.file;
  if (d.descriptor >= 0 || d.proc_link || (d.exists && !S_ISREG(d.st.st_mode) && !S_ISDIR(d.st.st_mode))) {
    // A device, a FIFO, a socket or a descriptor: written directly, never renamed over.
    stream_ = true;
    struct stat st {
    };
    if (d.descriptor >= 0) {
      fd_ = ::fcntl(d.descriptor, F_DUPFD_CLOEXEC, 0);
    } else if (!d.proc_link && S_ISSOCK(d.st.st_mode)) {
      fd_ = connectSocket(target_);
    } else {
      do // a FIFO blocks here until its reader opens it, as a shell's redirection does
        fd_ = ::open(target_.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
      while (fd_ < 0 && errno == EINTR); // a signal: the apps' watchdog ends the process if it must
    }
    if (fd_ < 0)
      ioFail(path, "cannot be opened for writing", errno);
    socket_ = ::fstat(fd_, &st) == 0 && S_ISSOCK(st.st_mode);
    return;
  }
  if (d.exists && S_ISDIR(d.st.st_mode))
    ioFail(path, "is a folder, not a file", 0);
  const struct stat &st = d.st;
  const bool exists = d.exists;
  const std::string name = target_.substr(folderOf(target_).size());
  const std::size_t dot = name.find_last_of('.');
  const std::string ext = dot == std::string::npos || dot == 0 ? "" : name.substr(dot);
  const std::string templ = folderOf(target_) + "." + name + ".tmp-XXXXXX" + ext;
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  const std::lock_guard<std::mutex> lock(unfinished().mutex);
  fd_ = ::mkostemps(buf.data(), static_cast<int>(ext.size()), O_CLOEXEC);
  if (fd_ < 0)
    ioFail(path, "cannot create a temporary file in its folder", errno);
  // mkstemps creates the file 0600: give it the mode of the file that it replaces, or of an ordinary new file.
  mode_t mode = 0;
  if (exists) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  ::fchmod(fd_, mode);
  temp_ = buf.data();
  unfinished().temps.insert(temp_);
}

OutputFile::~OutputFile()
{
  if (fd_ >= 0)
    ::close(fd_);
  if (stream_)
    return;
  const std::lock_guard<std::mutex> lock(unfinished().mutex);
  if (!done_)
    ::unlink(temp_.c_str());
  unfinished().temps.erase(temp_);
}

void OutputFile::fail(const std::string &what, int err) const
{
  ioFail(path_, what, err);
}

void OutputFile::flush()
{
  std::size_t at = 0;
  while (at < buffer_.size()) {
    const char *data = buffer_.data() + at;
    const std::size_t n = buffer_.size() - at;
    // A socket's reader gone gives EPIPE, not SIGPIPE (for a FIFO, the apps ignore SIGPIPE).
    const ssize_t w = socket_ ? ::send(fd_, data, n, MSG_NOSIGNAL) : ::write(fd_, data, n);
    if (w < 0 && errno == EINTR)
      continue;
    if (w <= 0) {
      const int err = w < 0 ? errno : EIO;
      buffer_.clear();
      fail("write failed", err);
    }
    at += static_cast<std::size_t>(w);
  }
  buffer_.clear();
}

void OutputFile::write(const std::string &bytes)
{
  if (fd_ < 0 || done_)
    fail("write after commit", 0);
  buffer_ += bytes;
  if (buffer_.size() >= kBuffer)
    flush();
}

void OutputFile::commit()
{
  if (fd_ < 0 || done_)
    fail("committed twice", 0);
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) // a network file system reports a failed write here
    fail("write failed", errno);
  if (stream_) {
    done_ = true;
    return;
  }
  const std::lock_guard<std::mutex> lock(unfinished().mutex);
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    fail("cannot rename " + quoted(temp_) + " onto " + (target_ == path_ ? "it" : quoted(target_)), errno);
  done_ = true;
  unfinished().temps.erase(temp_);
}

void writeFileAtomically(const std::string &path, const std::string &bytes)
{
  OutputFile f(path);
  f.write(bytes);
  f.commit();
}

} // namespace hvs
