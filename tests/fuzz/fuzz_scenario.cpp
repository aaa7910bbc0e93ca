// Fuzz target: the scenario reader. JSON text in; either a valid Scenario, which hvs-fig2's and hvs-sweep's
// preparations then take (rendering, features, laws, sweep metadata), or hvs::Exception. Anything else (another
// exception, a crash, a leak, UB) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>

#include "app_paths.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t *data, std::size_t size)
{
  const std::string text(reinterpret_cast<const char *>(data), size);
  hvs::Scenario sc;
  try {
    sc = hvs::parseScenario(text, "fuzz.json");
  } catch (const hvs::Exception &e) {
    hvs_fuzz::checkShortLine(e.getStringMessage());
    return 0;
  }
  try {
    hvs::validateScenario(sc); // what parseScenario() returns is valid
  } catch (const hvs::Exception &e) {
    hvs_fuzz::failed("parseScenario() returned a scenario validateScenario() rejects: " + e.getStringMessage());
  }
  try {
    hvs_fuzz::fig2PreRun(sc);
    hvs::SweepConfig cfg;
    cfg.laws = {"C"};
    hvs_fuzz::sweepPreRun(sc, cfg, {});
  } catch (const hvs::Exception &) {
  }
  return 0;
}
