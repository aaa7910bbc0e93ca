// Fuzz target: hvs-servo's option parsing. One argument per line of the input; either a run configuration or the
// exit-2 path with one line "hvs-servo: ..." on stderr. Scenario files named by --scenario are read.
#include <sstream>

#include "../../apps/hvs-servo/options.h"
#include "app_paths.h"
#include "fuzz_args.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const hvs_fuzz::Args a = hvs_fuzz::splitArgs("hvs-servo", data, size);
  hvs_apps::ServoRun run;
  std::ostringstream out, err;
  const auto status = hvs_apps::parseServoArgs(a.argc(), a.argv.data(), run, out, err);
  if (!status) {
    if (!run.law)
      hvs_fuzz::failed("no law after a successful parse");
    return 0;
  }
  if (*status == 2)
    hvs_fuzz::checkShortLine(err.str());
  if (*status == 2 && (err.str().rfind("hvs-servo: ", 0) != 0 || err.str().find('\n') + 1 != err.str().size()))
    hvs_fuzz::failed("exit 2 without one line 'hvs-servo: ...': " + err.str());
  if (*status != 0 && *status != 2)
    hvs_fuzz::failed("exit status " + std::to_string(*status));
  return 0;
}
