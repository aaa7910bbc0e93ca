// hvs::OutputFile and hvs::readFileBounded() (issue 30), against the file system itself (lstat, readlink, what a
// reader of the FIFO, the socket or the pipe received): a file is replaced whole or not at all, a link stays a link
// and its final target is replaced, a device, a FIFO, a socket or a descriptor is written directly, a write error
// names the path and the reason and leaves nothing; a read stops one byte past its bound, on a device too. Each test
// works in its own folder and removes it; a device node is made with mknod() when running as root, else the test is
// skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <dirent.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <halleyvs/exception.h>
#include <halleyvs/input_file.h>
#include <halleyvs/output_file.h>
#include <halleyvs/taught_goal.h>

#include "exception_message.h"

namespace {

using hvs_test::exceptionMessage;

// A fresh folder for one test, removed with everything in it at the end.
class Folder
{
public:
  Folder()
  {
    std::string templ = ::testing::TempDir() + "hvs_output_XXXXXX";
    std::vector<char> buf(templ.begin(), templ.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr)
      throw std::runtime_error("mkdtemp failed");
    path_ = buf.data();
  }
  ~Folder() { removeTree(path_); }
  Folder(const Folder &) = delete;
  Folder &operator=(const Folder &) = delete;
  std::string operator/(const std::string &name) const { return path_ + "/" + name; }
  /// The names in the folder, sorted (the temporary files too: they start with a dot).
  std::vector<std::string> names() const
  {
    std::vector<std::string> out;
    DIR *d = ::opendir(path_.c_str());
    while (const dirent *e = ::readdir(d))
      if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
        out.emplace_back(e->d_name);
    ::closedir(d);
    std::sort(out.begin(), out.end());
    return out;
  }

private:
  static void removeTree(const std::string &p)
  {
    struct stat st {
    };
    if (::lstat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
      DIR *d = ::opendir(p.c_str());
      std::vector<std::string> children;
      while (const dirent *e = ::readdir(d))
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, "..") != 0)
          children.push_back(p + "/" + e->d_name);
      ::closedir(d);
      for (const auto &c : children)
        removeTree(c);
      ::rmdir(p.c_str());
    } else {
      ::unlink(p.c_str());
    }
  }
  std::string path_;
};

std::string slurp(const std::string &path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const std::string &path, const std::string &text)
{
  std::ofstream(path, std::ios::binary) << text;
}

mode_t typeOf(const std::string &path)
{
  struct stat st {
  };
  EXPECT_EQ(::lstat(path.c_str(), &st), 0) << path;
  return st.st_mode & S_IFMT;
}

// Some bytes of every value, more than the writer's buffer (64 KiB), so that they go out in several writes.
std::string payload()
{
  std::string s;
  for (int i = 0; i < 200000; ++i)
    s += static_cast<char>(i * 7 + i / 256);
  return s;
}

// Reads everything from fd until its end.
std::string drain(int fd)
{
  std::string got;
  std::array<char, 4096> buf{};
  for (ssize_t n; (n = ::read(fd, buf.data(), buf.size())) > 0;)
    got.append(buf.data(), static_cast<std::size_t>(n));
  return got;
}

bool root()
{
  return ::geteuid() == 0;
}

TEST(OutputFile, ARegularFileIsReplacedWholeAndOnlyOnCommit)
{
  Folder dir;
  const std::string path = dir / "run.csv";
  put(path, "old\n");
  ::chmod(path.c_str(), 0640);
  {
    hvs::OutputFile f(path);
    f.write("partial");
    EXPECT_EQ(dir.names().size(), 2U); // the file and its temporary file beside it
    // destroyed without commit: an interrupted write
  }
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"run.csv"});
  hvs::writeFileAtomically(path, payload());
  EXPECT_EQ(slurp(path), payload());
  struct stat st {
  };
  ::stat(path.c_str(), &st);
  EXPECT_EQ(st.st_mode & 07777, 0640U) << "the replaced file keeps its permissions";
  hvs::writeFileAtomically(dir / "new.csv", "new\n");
  EXPECT_EQ(slurp(dir / "new.csv"), "new\n");
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"new.csv", "run.csv"}));
}

TEST(OutputFile, ALinkStaysALinkAndItsFinalTargetIsReplaced)
{
  Folder dir;
  ::mkdir((dir / "real").c_str(), 0777);
  put(dir / "real/data.csv", "old\n");
  ASSERT_EQ(::symlink("real/data.csv", (dir / "link1").c_str()), 0);         // relative to the link's folder
  ASSERT_EQ(::symlink((dir / "link1").c_str(), (dir / "link2").c_str()), 0); // a chain, absolute
  hvs::writeFileAtomically(dir / "link2", "through two links\n");
  EXPECT_EQ(typeOf(dir / "link2"), S_IFLNK);
  EXPECT_EQ(typeOf(dir / "link1"), S_IFLNK);
  EXPECT_EQ(slurp(dir / "real/data.csv"), "through two links\n");
  {
    hvs::OutputFile f(dir / "link1");
    f.write("never committed");
  }
  EXPECT_EQ(slurp(dir / "real/data.csv"), "through two links\n");
  // A dangling link writes the file that it names.
  ASSERT_EQ(::symlink("real/made.csv", (dir / "dangling").c_str()), 0);
  hvs::writeFileAtomically(dir / "dangling", "made\n");
  EXPECT_EQ(typeOf(dir / "dangling"), S_IFLNK);
  EXPECT_EQ(slurp(dir / "real/made.csv"), "made\n");
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"dangling", "link1", "link2", "real"}));
  // A loop of links, and a link to a folder, are named.
  ASSERT_EQ(::symlink("loop-b", (dir / "loop-a").c_str()), 0);
  ASSERT_EQ(::symlink("loop-a", (dir / "loop-b").c_str()), 0);
  EXPECT_EQ(exceptionMessage([&] { hvs::OutputFile f(dir / "loop-a"); }),
            dir / "loop-a" + ": cannot be written (Too many levels of symbolic links)");
  ASSERT_EQ(::symlink("real", (dir / "to-folder").c_str()), 0);
  EXPECT_EQ(exceptionMessage([&] { hvs::OutputFile f(dir / "to-folder"); }),
            dir / "to-folder" + ": is a folder, not a file");
}

TEST(OutputFile, AFifoIsWrittenDirectlyAndStaysAFifo)
{
  Folder dir;
  const std::string fifo = dir / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    got = drain(fd);
    ::close(fd);
  });
  {
    hvs::OutputFile f(fifo);
    EXPECT_TRUE(f.isStream());
    f.write(payload());
    EXPECT_EQ(dir.names(), std::vector<std::string>{"out.fifo"}); // no temporary file
    f.commit();
  }
  reader.join();
  EXPECT_EQ(got, payload());
  EXPECT_EQ(typeOf(fifo), S_IFIFO);
  EXPECT_EQ(dir.names(), std::vector<std::string>{"out.fifo"});
}

TEST(OutputFile, AFifoWhoseReaderIsGoneIsAWriteError)
{
  Folder dir;
  const std::string fifo = dir / "out.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread reader([&] { ::close(::open(fifo.c_str(), O_RDONLY)); }); // opens, then leaves at once
  struct sigaction ignore = {}, old = {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old); // as the apps do (apps/common/interrupt.h)
  const std::string message = exceptionMessage([&] {
    hvs::OutputFile f(fifo);
    reader.join();
    f.write(payload());
    f.commit();
  });
  ::sigaction(SIGPIPE, &old, nullptr);
  EXPECT_EQ(message, fifo + ": write failed (Broken pipe)");
  EXPECT_EQ(typeOf(fifo), S_IFIFO);
}

TEST(OutputFile, ASocketIsWrittenDirectly)
{
  Folder dir;
  const std::string path = dir / "out.sock";
  const int server = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.size(), sizeof(addr.sun_path));
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast): the sockets API takes a sockaddr
  ASSERT_EQ(::bind(server, reinterpret_cast<const sockaddr *>(&addr), sizeof(addr)), 0);
  ASSERT_EQ(::listen(server, 1), 0);
  std::string got;
  std::thread reader([&] {
    const int c = ::accept(server, nullptr, nullptr);
    got = drain(c);
    ::close(c);
  });
  hvs::writeFileAtomically(path, payload());
  reader.join();
  ::close(server);
  EXPECT_EQ(got, payload());
  EXPECT_EQ(typeOf(path), S_IFSOCK);
  EXPECT_EQ(dir.names(), std::vector<std::string>{"out.sock"});
}

TEST(OutputFile, ADescriptorIsWrittenWhereItPoints)
{
  // /dev/stdout is a link to /proc/self/fd/1; /dev/fd/N names descriptor N: written there, never replaced.
  std::array<int, 2> p{};
  ASSERT_EQ(::pipe(p.data()), 0);
  std::string got;
  std::thread reader([&] { got = drain(p[0]); });
  hvs::writeFileAtomically("/dev/fd/" + std::to_string(p[1]), "first\n");
  hvs::writeFileAtomically("/proc/self/fd/" + std::to_string(p[1]), "second\n");
  ::close(p[1]);
  reader.join();
  ::close(p[0]);
  EXPECT_EQ(got, "first\nsecond\n");
}

TEST(OutputFile, ADeviceIsWrittenDirectlyAndStaysADevice)
{
  if (!root())
    GTEST_SKIP() << "mknod needs root";
  Folder dir;
  const std::string null = dir / "null", full = dir / "full";
  ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0) << std::strerror(errno);
  ASSERT_EQ(::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)), 0) << std::strerror(errno);
  hvs::writeFileAtomically(null, payload());
  EXPECT_EQ(typeOf(null), S_IFCHR);
  EXPECT_EQ(exceptionMessage([&] { hvs::writeFileAtomically(full, payload()); }),
            full + ": write failed (No space left on device)");
  EXPECT_EQ(typeOf(full), S_IFCHR);
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"full", "null"}));
}

TEST(OutputFile, AFullDiskLeavesTheEarlierFileAndNoTemporaryFile)
{
  // A file size limit (RLIMIT_FSIZE) makes the write fail as a full disk does, on an ordinary file system.
  Folder dir;
  const std::string path = dir / "run.csv";
  put(path, "precious\n");
  rlimit old{};
  ::getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = 4096;
  struct sigaction ignore = {}, old_action = {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGXFSZ, &ignore, &old_action); // EFBIG instead of the signal
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  const std::string message = exceptionMessage([&] { hvs::writeFileAtomically(path, payload()); });
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::sigaction(SIGXFSZ, &old_action, nullptr);
  EXPECT_EQ(message, path + ": write failed (File too large)");
  EXPECT_EQ(slurp(path), "precious\n");
  EXPECT_EQ(dir.names(), std::vector<std::string>{"run.csv"});
}

TEST(OutputFile, WhatCannotBeWrittenIsNamed)
{
  Folder dir;
  EXPECT_EQ(exceptionMessage([&] { hvs::OutputFile f(dir / "missing/run.csv"); }),
            dir / "missing/run.csv" + ": cannot create a temporary file in its folder (No such file or directory)");
  EXPECT_EQ(exceptionMessage([&] { hvs::OutputFile f(dir / ""); }), dir / "" + ": is a folder, not a file");
  EXPECT_EQ(exceptionMessage([&] { hvs::OutputFile f(""); }), ": cannot be written (an empty path)");
  EXPECT_TRUE(dir.names().empty());
}

TEST(ReadFileBounded, AnEndlessDeviceStopsAtItsFirstNulByte)
{
  if (::access("/dev/zero", R_OK) != 0)
    GTEST_SKIP() << "no /dev/zero";
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded("/dev/zero", "the scenario file", 1 << 20); }),
            "/dev/zero: the scenario file is not text: a NUL byte at byte 1 (at most 1048576 bytes of text are read)");
  EXPECT_EQ(exceptionMessage([&] { hvs::loadTaughtGoal("/dev/zero"); }),
            "hvs::loadTaughtGoal: /dev/zero: the taught goal is not text: a NUL byte at byte 1 (at most 65536 bytes "
            "of text are read)");
  // Random bytes: a NUL among the first 64 KiB but with a probability of e^-256.
  const std::string m = exceptionMessage([&] { hvs::readFileBounded("/dev/urandom", "the scenario file", 1 << 20); });
  EXPECT_EQ(m.rfind("/dev/urandom: the scenario file is not text: a NUL byte at byte ", 0), 0U) << m;
}

TEST(ReadFileBounded, AFileIsReadWholeUpToItsBound)
{
  Folder dir;
  const std::string path = dir / "data.txt";
  const std::string text(200000, 'x');
  put(path, text);
  EXPECT_EQ(hvs::readFileBounded(path, "the data", text.size()), text);
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded(path, "the data", text.size() - 1); }),
            path + ": the data is longer than its bound, 199999 bytes");
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded(dir / "none", "the data", 10); }),
            dir / "none" + ": cannot read the data");
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded(dir / "", "the data", 10); }),
            dir / "" + ": cannot read the data (it is a folder)");
  // A NUL byte after the first piece of 64 KiB is found there too.
  put(path, std::string(100000, ' ') + '\0' + "{}");
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded(path, "the data", 1 << 20); }),
            path + ": the data is not text: a NUL byte at byte 100001 (at most 1048576 bytes of text are read)");
  // A FIFO whose writer never stops: the reader stops one byte past the bound.
  const std::string fifo = dir / "endless.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] {
    struct sigaction ignore = {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, nullptr);
    const int fd = ::open(fifo.c_str(), O_WRONLY);
    const std::string chunk(4096, '{');
    while (::write(fd, chunk.data(), chunk.size()) > 0) {
    }
    ::close(fd);
  });
  EXPECT_EQ(exceptionMessage([&] { hvs::readFileBounded(fifo, "the data", 100000); }),
            fifo + ": the data is longer than its bound, 100000 bytes");
  writer.join();
}

TEST(TaughtGoal, IsWrittenThroughALinkAndIntoAFifoAsIntoAFile)
{
  Folder dir;
  hvs::TaughtGoal g;
  g.cdMo = vpHomogeneousMatrix(0.01, -0.02, 0.5, 0.1, 0.2, 0.3);
  g.covariance.eye(6);
  g.frames = 12;
  hvs::saveTaughtGoal(dir / "reference.json", g);
  const std::string reference = slurp(dir / "reference.json");
  ASSERT_EQ(::symlink("reference.json", (dir / "link.json").c_str()), 0);
  hvs::saveTaughtGoal(dir / "link.json", g);
  EXPECT_EQ(typeOf(dir / "link.json"), S_IFLNK);
  EXPECT_EQ(slurp(dir / "reference.json"), reference);
  const std::string fifo = dir / "goal.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string got;
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    got = drain(fd);
    ::close(fd);
  });
  hvs::saveTaughtGoal(fifo, g);
  reader.join();
  EXPECT_EQ(got, reference);
  const hvs::TaughtGoal back = hvs::loadTaughtGoal(dir / "link.json");
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      EXPECT_EQ(back.cdMo[i][j], g.cdMo[i][j]);
  EXPECT_EQ(back.frames, 12U);
  EXPECT_EQ(dir.names(), (std::vector<std::string>{"goal.fifo", "link.json", "reference.json"}));
}

} // namespace
