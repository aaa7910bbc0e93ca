// Fuzz target: hvs-sweep merge. The input is one or more part files separated by a line "#--next-part--"; they are
// merged (hvs::mergeSweepCsvs), and a merged text is read back and summarised as 'merge' does before writing
// (hvs::parseSweepCsv, hvs::sweepSummaryCsv). Either that works or hvs::Exception.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/sweep.h>

#include "app_paths.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size), sep = "#--next-part--\n";
  std::vector<std::pair<std::string, std::string>> files;
  for (std::size_t pos = 0;;) {
    const std::size_t next = text.find(sep, pos);
    files.emplace_back("part-" + std::to_string(files.size() + 1) + ".csv", text.substr(pos, next - pos));
    if (next == std::string::npos || files.size() >= 64)
      break;
    pos = next + sep.size();
  }
  std::string merged;
  try {
    merged = hvs::mergeSweepCsvs(files);
  } catch (const hvs::Exception &e) {
    hvs_fuzz::checkShortLine(e.getStringMessage());
    return 0;
  }
  try {
    const hvs::SweepFile f = hvs::parseSweepCsv(merged, "merged.csv");
    (void)hvs::sweepSummaryCsv(f.rows);
  } catch (const hvs::Exception &e) {
    hvs_fuzz::failed("mergeSweepCsvs() wrote a file parseSweepCsv() rejects: " + e.getStringMessage());
  }
  return 0;
}
