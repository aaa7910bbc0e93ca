// Fuzz input to a command line: each line of the input is one argument (so seeds and dictionaries are plain text),
// at most 64 of them, after the program name. Header-only, for the option fuzz targets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace hvs_fuzz {

struct Args {
  std::vector<std::string> store;
  std::vector<const char *> argv;
  int argc() const { return static_cast<int>(argv.size()); }
};

inline Args splitArgs(const char *program, const std::uint8_t *data, std::size_t size)
{
  Args a;
  a.store.emplace_back(program);
  std::string cur;
  for (std::size_t i = 0; i < size && a.store.size() <= 64; ++i) {
    if (data[i] == '\n') {
      a.store.push_back(cur);
      cur.clear();
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  if (!cur.empty() && a.store.size() <= 64)
    a.store.push_back(cur);
  for (const auto &s : a.store)
    a.argv.push_back(s.c_str());
  return a;
}

} // namespace hvs_fuzz
