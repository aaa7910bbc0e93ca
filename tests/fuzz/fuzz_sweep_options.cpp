// Fuzz target: hvs-sweep's option parsing (a sweep and 'merge'). One argument per line of the input; either a run
// configuration, which then goes through what hvs-sweep does before its runs (hvs_fuzz::sweepPreRun: shells,
// first and last run and their poses, metadata), or the exit-2 path with one line "hvs-sweep: ..." on stderr.
#include <sstream>

#include "../../apps/hvs-sweep/options.h"
#include "app_paths.h"
#include "fuzz_args.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const hvs_fuzz::Args a = hvs_fuzz::splitArgs("hvs-sweep", data, size);
  hvs_apps::SweepRun run;
  std::ostringstream out, err;
  const auto status = hvs_apps::parseSweepArgs(a.argc(), a.argv.data(), run, out, err);
  if (!status) {
    if (!run.merge) {
      try {
        hvs_fuzz::sweepPreRun(run.sc, run.cfg, run.shard);
      } catch (const hvs::Exception &) {
      }
    }
    return 0;
  }
  if (*status == 2)
    hvs_fuzz::checkShortLine(err.str());
  if (*status == 2 && (err.str().rfind("hvs-sweep: ", 0) != 0 || err.str().find('\n') + 1 != err.str().size()))
    hvs_fuzz::failed("exit 2 without one line 'hvs-sweep: ...': " + err.str());
  if (*status != 0 && *status != 2)
    hvs_fuzz::failed("exit status " + std::to_string(*status));
  return 0;
}
