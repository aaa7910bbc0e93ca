// Fuzz target: hvs-fig2's option parsing. One argument per line of the input; either a run configuration, which
// then goes through what hvs-fig2 does before its runs (hvs_fuzz::fig2PreRun: scenario echo, features, the two
// rendered images, the laws), or the exit-2 path with one line "hvs-fig2: ..." on stderr.
#include <sstream>

#include "../../apps/hvs-fig2/options.h"
#include "app_paths.h"
#include "fuzz_args.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const hvs_fuzz::Args a = hvs_fuzz::splitArgs("hvs-fig2", data, size);
  hvs_apps::Fig2Run run;
  std::ostringstream out, err;
  const auto status = hvs_apps::parseFig2Args(a.argc(), a.argv.data(), run, out, err);
  if (!status) {
    try {
      hvs_fuzz::fig2PreRun(run.sc);
    } catch (const hvs::Exception &) {
    }
    return 0;
  }
  if (*status == 2)
    hvs_fuzz::checkShortLine(err.str());
  if (*status == 2 && (err.str().rfind("hvs-fig2: ", 0) != 0 || err.str().find('\n') + 1 != err.str().size()))
    hvs_fuzz::failed("exit 2 without one line 'hvs-fig2: ...': " + err.str());
  if (*status != 0 && *status != 2)
    hvs_fuzz::failed("exit status " + std::to_string(*status));
  return 0;
}
