/**
 * @file excerpt.h
 * @brief How a message quotes a value: an excerpt on one short line, never the whole of an unbounded input.
 */
#pragma once

#include <cstddef>
#include <string>

namespace hvs {

/// The most characters of a value that a message quotes (excerpt()).
constexpr std::size_t kMaxQuoted = 60;

/// The most characters of a file name that a message quotes (a path can be as long as an argument: 128 KB).
constexpr std::size_t kMaxQuotedPath = 256;

/**
 * @brief A value as a message quotes it, on one line: its first `max_chars` characters, then "..." if it is longer.
 *        A control character (newline, tab, NUL...) is written `\n`, `\t`, `\r` or `\xHH`, so that the message
 *        stays one line: at most 4 max_chars + 3 characters, whatever the length of the value (a 1-MB value gives
 *        63).
 */
inline std::string excerpt(const std::string &text, std::size_t max_chars = kMaxQuoted)
{
  static const char hex[] = "0123456789abcdef";
  std::size_t n = text.size() < max_chars ? text.size() : max_chars;
  while (n < text.size() && n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80)
    --n; // not in the middle of a UTF-8 character
  std::string out;
  out.reserve(n + 3);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n')
      out += "\\n";
    else if (c == '\t')
      out += "\\t";
    else if (c == '\r')
      out += "\\r";
    else if (c < 0x20 || c == 0x7f)
      out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
    else
      out += static_cast<char>(c);
  }
  if (n < text.size())
    out += "...";
  return out;
}

} // namespace hvs
