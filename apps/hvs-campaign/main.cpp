// hvs-campaign: a safety campaign of Reach over an envelope of labs (include/halleyvs/simulation/campaign.h).
//   hvs-campaign --envelope data/lab-envelope.json --runs 1000 --seed 1 --output-dir DIR [--threads T] [--quiet]
//   hvs-campaign ... --shard K/M   (writes DIR/runs-K-of-M.csv; then hvs-campaign merge --output-dir DIR PART...)
//   hvs-campaign schema [FILE]     (the envelope's JSON Schema, data/lab-envelope.schema.json)
//   hvs-campaign --envelope E --seed S --print-run I   (run I's drawn scenario on stdout, for hvs-servo --scenario)
// Writes, under DIR only: runs.csv, summary.json, outcomes.png, and failures/run-I.json (a scenario file
// that `hvs-servo --scenario failures/run-I.json --law Reach --output X.csv` replays) with failures/run-I.csv (what
// that X.csv holds, byte for byte) for every run falsely reached, lost, diverged or in error.
// Progress on stderr (--quiet: none). Exit status: 0 done, 1 output or plotting error, 2 bad option, envelope or
// merge input (before any work), 130 / 143 interrupted by SIGINT / SIGTERM (no file is left half written).
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <optional>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <halleyvs/exception.h>
#include <halleyvs/input_file.h>
#include <halleyvs/simulation/campaign.h>

#include "../common/interrupt.h"
#include "../common/plot_script.h"
#include "../common/progress.h"
#include "../common/scenario_options.h"

namespace {

struct Options {
  bool merge = false;
  std::vector<std::string> parts;
  std::string envelope, dir, runs_text = "100", seed_text = "1", threads_text = "1", shard_text = "1/1";
  std::string python = "/usr/bin/python3", script;
  bool quiet = false, no_plot = false;
  std::string print_text; // --print-run I
  std::optional<std::size_t> print_run;
  hvs::Envelope env;
  std::size_t runs = 0;
  std::uint64_t seed = 1;
  unsigned int threads = 1;
  hvs::Shard shard;
};

void makeDir(const std::string &dir)
{
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
    throw hvs::Exception(vpException::ioError, "cannot create " + dir + " (" + std::strerror(errno) + ")");
}

void writeFile(const std::string &path, const std::string &text)
{
  hvs::OutputFile f(path);
  f.write(text);
  f.commit();
}

// summary.json from runs.csv as written, then the figure (DIR/outcomes.png).
void writeSummaryAndPlot(const Options &o, const std::string &csv)
{
  writeFile(o.dir + "/summary.json", hvs::campaignSummary(csv, o.dir + "/runs.csv"));
  std::cout << "wrote " << o.dir << "/runs.csv and " << o.dir << "/summary.json" << std::endl;
  if (o.no_plot)
    return;
  const std::string script = hvs_apps::findPlotScript(o.script, "plot_campaign.py");
  const std::string csv_path = o.dir + "/runs.csv", png = o.dir + "/outcomes.png";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(o.python.c_str(), o.python.c_str(), script.c_str(), csv_path.c_str(), png.c_str(),
          static_cast<char *>(nullptr));
    std::perror(("hvs-campaign: cannot run " + o.python).c_str());
    _exit(127);
  }
  int status = 0;
  pid_t got = -1;
  if (pid > 0) {
    hvs_apps::g_child = pid;
    while ((got = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    hvs_apps::g_child = 0;
  }
  hvs_apps::throwIfInterrupted();
  if (!(got == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0))
    throw hvs::Exception(vpException::ioError, "plotting failed: " + o.python + " " + script + " " + csv_path);
  std::cout << "wrote " << png << std::endl;
}

// The options, checked; the exit status when the app must stop now.
std::optional<int> parse(int argc, char **argv, Options &o)
{
  CLI::App app{"hvs-campaign: Reach in N labs drawn at random from an envelope (docs/campaign.md): runs.csv, "
               "summary.json (counts, Clopper-Pearson 95 % bounds), failures/run-I.json replayable by hvs-servo."};
  app.add_option("--envelope", o.envelope, "The envelope (data/lab-envelope.json)");
  app.add_option("--runs", o.runs_text, "Number of runs N (run i draws from (seed, i))")->capture_default_str();
  app.add_option("--seed", o.seed_text, "The campaign's seed S")->capture_default_str();
  app.add_option("--output-dir", o.dir, "Folder of the outputs (created if missing; nothing is written elsewhere)");
  app.add_option("--threads", o.threads_text, "Worker threads (the rows do not depend on them)")->capture_default_str();
  app.add_option("--shard", o.shard_text, "Run part K of M (writes DIR/runs-K-of-M.csv)")->capture_default_str();
  app.add_flag("--quiet", o.quiet, "No progress on stderr");
  app.add_option("--print-run", o.print_text,
                 "Print run I's drawn scenario (what hvs-servo --scenario runs) on stdout, run nothing");
  app.add_option("--python", o.python, "Interpreter with matplotlib")->capture_default_str();
  app.add_option("--plot-script", o.script, "plot_campaign.py (default: installed share/halleyvs, else the source)");
  app.add_flag("--no-plot", o.no_plot, "No figure");
  CLI::App *merge = app.add_subcommand("merge", "Join the parts of a sharded campaign into DIR/runs.csv");
  merge->add_option("--output-dir", o.dir, "Folder of runs.csv, summary.json, outcomes.png")->required();
  merge->add_option("parts", o.parts, "The parts (runs-K-of-M.csv)")->required();
  merge->add_option("--python", o.python, "Interpreter with matplotlib")->capture_default_str();
  merge->add_flag("--no-plot", o.no_plot, "No figure");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp &e) {
    return app.exit(e, std::cout, std::cerr);
  } catch (const CLI::ParseError &e) {
    std::cerr << "hvs-campaign: " << hvs_apps::cliMessage(e.what(), argc, argv) << std::endl;
    return 2;
  }
  o.merge = merge->parsed();
  try {
    if (!o.no_plot && access(o.python.c_str(), X_OK) != 0)
      throw hvs::Exception("--python: not an executable file, got " + hvs::excerpt(o.python));
    if (o.merge)
      return std::nullopt;
    if (o.envelope.empty())
      throw hvs::Exception("--envelope: required (data/lab-envelope.json is a lab's default)");
    o.runs = static_cast<std::size_t>(hvs_apps::parseDecimalIn(o.runs_text, "--runs", 1, 10000000));
    if (!o.print_text.empty())
      o.print_run = static_cast<std::size_t>(hvs_apps::parseDecimalIn(o.print_text, "--print-run", 0, 9999999));
    if (o.dir.empty() && !o.print_run)
      throw hvs::Exception("--output-dir: required");
    o.seed = hvs_apps::parseDecimal<std::uint64_t>(o.seed_text, "--seed", "an integer in [0, 2^64)");
    o.threads = static_cast<unsigned int>(hvs_apps::parseDecimalIn(o.threads_text, "--threads", 1, 256));
    o.shard = hvs::parseShard(o.shard_text);
    o.env = hvs::loadEnvelope(o.envelope);
    if (o.print_run)
      return std::nullopt;
    for (std::size_t i = 0; i < o.runs; ++i) // every run can be drawn: an envelope that cannot is refused now
      if (hvs::inShard(i, o.shard))
        hvs::drawCampaignRun(o.env, o.seed, i);
  } catch (const vpException &e) {
    std::cerr << "hvs-campaign: " << e.getStringMessage() << std::endl;
    return 2;
  }
  return std::nullopt;
}

} // namespace

int main(int argc, char **argv)
{
  if (argc >= 2 && std::string(argv[1]) == "schema") {
    if (argc == 2) {
      std::cout << hvs::envelopeSchema();
      return 0;
    }
    std::ofstream out(argv[2], std::ios::binary);
    out << hvs::envelopeSchema();
    return out ? 0 : 1;
  }
  Options o;
  if (const auto status = parse(argc, argv, o))
    return *status;
  if (o.print_run) {
    try {
      std::cout << hvs::scenarioToJson(hvs::drawCampaignRun(o.env, o.seed, *o.print_run).scenario);
    } catch (const vpException &e) {
      std::cerr << "hvs-campaign: " << e.getStringMessage() << std::endl;
      return 2;
    }
    return 0;
  }
  hvs_apps::installInterruptHandler("hvs-campaign");
  try {
    if (o.merge) {
      std::string csv;
      try {
        std::vector<std::pair<std::string, std::string>> files;
        for (const auto &p : o.parts)
          files.emplace_back(p, hvs::readFileBounded(p, "the file", hvs::kMaxSweepFileBytes));
        csv = hvs::mergeCampaignCsvs(files);
      } catch (const vpException &e) {
        std::cerr << "hvs-campaign: merge: " << e.getStringMessage() << std::endl;
        return 2;
      }
      makeDir(o.dir);
      writeFile(o.dir + "/runs.csv", csv);
      writeSummaryAndPlot(o, csv);
      return 0;
    }
    makeDir(o.dir);
    makeDir(o.dir + "/failures");
    const bool sharded = o.shard.count > 1;
    const std::string csv_path =
        sharded ? o.dir + "/runs-" + std::to_string(o.shard.index) + "-of-" + std::to_string(o.shard.count) + ".csv"
                : o.dir + "/runs.csv";
    hvs::OutputFile file(csv_path); // fails now, before the work, if the folder is not writable
    std::cout << "campaign: " << o.runs << " runs of Reach, seed " << o.seed << ", envelope " << o.envelope << " ("
              << o.env.entries.size() << " members drawn)";
    if (sharded)
      std::cout << "; shard " << o.shard.index << "/" << o.shard.count;
    std::cout << "; " << o.threads << " threads" << std::endl;
    hvs_apps::Progress progress("hvs-campaign", o.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const std::vector<hvs::CampaignRow> rows = hvs::runCampaign(
        o.env, o.seed, o.runs, o.shard, o.threads, [&](std::size_t done, std::size_t n) { progress(done, n); },
        hvs_apps::throwIfInterrupted);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::size_t failures = 0;
    for (const hvs::CampaignRow &r : rows) {
      if (!hvs::isFailure(r.outcome))
        continue;
      const std::string stem = o.dir + "/failures/run-" + std::to_string(r.run);
      writeFile(stem + ".json", hvs::failureFile(r, o.seed));
      if (!r.iterations_csv.empty())
        writeFile(stem + ".csv", r.iterations_csv);
      ++failures;
    }
    const std::string csv =
        hvs::campaignCsv(hvs::campaignMetadata(o.env, o.seed, o.runs), hvs::campaignCsvHeader(o.env), o.shard, rows);
    file.write(csv);
    file.commit();
    char timing[200];
    std::snprintf(timing, sizeof(timing),
                  "%zu runs in %.1f s on %u threads: %.2f s per run; CPU %.1f s, %.2f s per run", rows.size(), seconds,
                  o.threads, seconds / static_cast<double>(rows.size()), cpu, cpu / static_cast<double>(rows.size()));
    std::cout << timing << "; " << failures << " failure files in " << o.dir << "/failures" << std::endl;
    if (sharded)
      std::cout << "wrote " << csv_path << " (join the parts with hvs-campaign merge)" << std::endl;
    else
      writeSummaryAndPlot(o, csv);
  } catch (const hvs_apps::Interrupted &e) {
    std::cerr << "hvs-campaign: " << e.getStringMessage() << std::endl;
    return 128 + e.signal();
  } catch (const vpException &e) {
    if (hvs_apps::g_signal != 0) {
      std::cerr << "hvs-campaign: " << hvs_apps::Interrupted(hvs_apps::g_signal).getStringMessage() << std::endl;
      return 128 + hvs_apps::g_signal;
    }
    std::cerr << "hvs-campaign: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
