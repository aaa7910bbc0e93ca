// hvs-scenario-reference: the scenario format from its table of keys (scenario_keys.h).
//   hvs-scenario-reference schema [FILE]   the JSON Schema (data/scenario.schema.json), on stdout or into FILE
//   hvs-scenario-reference page [FILE]     the reference page (docs/scenario.md)
//   hvs-scenario-reference check FILE...   one line per file: "ok" or "error<TAB>the reader's message"
// Exit status: 0 done, 1 a file could not be written, 2 a bad command line.
#include <fstream>
#include <iostream>
#include <string>

#include <halleyvs/exception.h>
#include <halleyvs/simulation/scenario.h>
#include <halleyvs/simulation/scenario_keys.h>

namespace {

int usage()
{
  std::cerr << "hvs-scenario-reference: expected 'schema [FILE]', 'page [FILE]' or 'check FILE...'" << std::endl;
  return 2;
}

int emit(const std::string &text, int argc, char **argv)
{
  if (argc == 2) {
    std::cout << text;
    return 0;
  }
  if (argc != 3)
    return usage();
  std::ofstream out(argv[2], std::ios::binary);
  out << text;
  out.close();
  if (!out) {
    std::cerr << "hvs-scenario-reference: cannot write " << argv[2] << std::endl;
    return 1;
  }
  return 0;
}

} // namespace

int main(int argc, char **argv)
{
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "schema")
    return emit(hvs::scenarioSchema(), argc, argv);
  if (what == "page")
    return emit(hvs::scenarioReference(), argc, argv);
  if (what != "check")
    return usage();
  for (int i = 2; i < argc; ++i) {
    try {
      hvs::loadScenario(argv[i]);
      std::cout << "ok\n";
    } catch (const hvs::Exception &e) {
      std::cout << "error\t" << e.getStringMessage() << "\n";
    }
  }
  return 0;
}
