/**
 * @file output_file.h
 * @brief The one writer of every output of halleyvs (the apps' CSVs, folders and images, the sweep, the taught goal,
 *        the Python package): whole or not at all, and never renaming over what is not a file.
 *
 * What the path names decides how it is written:
 * - a new path or a regular file: the bytes go to a temporary file "<dir>/.<name>.tmp-XXXXXX<ext>" beside it, which
 *   commit() renames onto the path. The final name never holds a partial file, and an earlier file stays untouched
 *   until commit() (it keeps its permissions; a new file gets those of an ordinary new file, 0666 & ~umask).
 * - a symbolic link (or a chain of them): the same beside the link's final target, which commit() replaces; the
 *   link stays a link. A dangling link writes the file that it names.
 * - a device, a FIFO or a socket (/dev/null, /dev/stdout, a pipe's reader): opened when the OutputFile is made and
 *   written directly, with no temporary file and no rename: renaming a file over /dev/null would replace the
 *   machine's device. What was written to it stays there (it cannot be taken back).
 *
 * A write, flush or close error (a full disk, ENOSPC; EIO; a FIFO's reader gone, EPIPE) throws hvs::Exception
 * (vpException::ioError) whose message names the path and the reason (strerror). Destroyed without commit() (an
 * exception unwinding, an interrupt), the temporary file is removed: nothing partial is left under any name.
 */
#pragma once

#include <string>

namespace hvs {

/// One output being written; see the file comment for what each kind of path gets.
class OutputFile
{
public:
  /// Precondition: `path` names a new file in an existing folder, a regular file, a link to either, or a device, a
  /// FIFO or a socket. Throws hvs::Exception (ioError) naming the path otherwise (a folder, a missing folder, no
  /// permission, a loop of links) or if the temporary file cannot be made or the stream cannot be opened.
  explicit OutputFile(const std::string &path);
  ~OutputFile();
  OutputFile(const OutputFile &) = delete;
  OutputFile &operator=(const OutputFile &) = delete;

  /// Appends `bytes` (buffered). Throws hvs::Exception (ioError) naming the path and the reason on failure.
  void write(const std::string &bytes);
  /// Writes what is buffered and closes; then renames the temporary file onto the final file (not for a stream).
  /// Throws hvs::Exception (ioError) naming the path and the reason on failure; the earlier file is then untouched.
  void commit();

  /// True for a device, a FIFO or a socket (written directly), false for a file (written beside, then renamed).
  bool isStream() const { return stream_; }
  /// The path as given.
  const std::string &path() const { return path_; }

private:
  void flush();
  [[noreturn]] void fail(const std::string &what, int err) const;

  std::string path_;   // as given, for the messages
  std::string target_; // the file that commit() replaces (the link's final target), or the stream's path
  std::string temp_;   // the temporary file (empty for a stream)
  std::string buffer_; // bytes not yet written
  int fd_ = -1;
  bool stream_ = false, socket_ = false, done_ = false;
};

/// Writes `bytes` to `path` through an OutputFile and commits it. Throws hvs::Exception (ioError) on failure.
void writeFileAtomically(const std::string &path, const std::string &bytes);

/**
 * @brief Removes the temporary file of every OutputFile alive, for a process that must end now (the apps' watchdog
 *        after SIGINT or SIGTERM, apps/common/interrupt.h). It keeps the files' lock: from then on, creating,
 *        committing or destroying an OutputFile blocks, so no file is renamed into place after it. The caller ends
 *        the process (_exit()) next. Files already committed are whole and stay.
 */
void discardUnfinishedFiles();

} // namespace hvs
