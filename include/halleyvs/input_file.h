/**
 * @file input_file.h
 * @brief How halleyvs reads a file it is given (a scenario, a taught goal, a sweep part; all text): whole, with a
 *        bound on its size checked while it is read, and stopping at the first NUL byte.
 *
 * A device or a FIFO has no size to check beforehand (/dev/zero and /dev/urandom never end; stat() gives 0): the
 * reader counts what it has read and stops one byte past the bound, so an endless input fails at once, with a
 * message naming the file and the bound, instead of filling the memory. A NUL byte is never in a text file: the
 * reader stops at the piece (64 KiB) that holds the first one (/dev/zero's first byte, /dev/urandom's first bytes).
 */
#pragma once

#include <cstddef>
#include <string>

namespace hvs {

/**
 * @brief The bytes of the file `path`, at most `max_bytes` of them.
 *
 * `what` names the file in the messages ("the scenario file"). Precondition: `path` can be opened and read, and holds
 * at most `max_bytes` bytes. Throws hvs::Exception (vpException::ioError) otherwise, its message starting with
 * excerpt(path, kMaxQuotedPath):
 * - "<path>: cannot read <what>" (missing, no permission), "<path>: cannot read <what> (it is a folder)";
 * - "<path>: error while reading <what> (<reason>)";
 * - "<path>: <what> is not text: a NUL byte at byte <k> (at most <max_bytes> bytes of text are read)" (a binary or
 *   random file, /dev/zero);
 * - "<path>: <what> is longer than its bound, <max_bytes> bytes" (an endless device or FIFO, a huge file).
 */
std::string readFileBounded(const std::string &path, const std::string &what, std::size_t max_bytes);

} // namespace hvs
