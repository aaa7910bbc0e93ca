// hvs-sweep: the convergence domain of the laws, by Monte Carlo (see include/halleyvs/simulation/sweep.h).
//   hvs-sweep --radii-mm 1,2,5 --angles-deg 0.5,1 --poses 4 --output sweep.csv
//   hvs-sweep --shard 2/3 ... --output part2.csv;  hvs-sweep merge part1.csv part2.csv part3.csv --output sweep.csv
// Writes FILE.csv (one row per run), and for a whole sweep FILE-summary.csv, FILE-rate.png, FILE-errors.png (not when
// FILE is a device or a FIFO: it is then written directly, hvs::OutputFile).
// Progress on stderr (a line redrawn on a terminal, a plain line every 5 s otherwise; --quiet: none).
// Exit status: 0 done, 1 output or plotting error, 2 bad option, scenario value or merge input (before any work),
// 130 / 143 interrupted by SIGINT / SIGTERM (e.g. a scheduler's time limit): the output file is not written, an
// earlier file under its name is kept, and no temporary file is left.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <sstream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <halleyvs/exception.h>
#include <halleyvs/input_file.h>
#include <halleyvs/simulation/sweep.h>

#include "../common/interrupt.h"
#include "../common/plot_script.h"
#include "../common/progress.h"
#include "options.h"

namespace {

std::string stemOf(const std::string &csv)
{
  return csv.size() > 4 && csv.compare(csv.size() - 4, 4, ".csv") == 0 ? csv.substr(0, csv.size() - 4) : csv;
}

// Writes STEM-summary.csv from the CSV text as written (so a merged sweep gives the same summary), then the plots.
// An output that is a device or a FIFO (/dev/null, a pipe) has no folder of its own to put them in, and the plot
// script could not read it back: they are not written, and the app says so.
void writeSummaryAndPlots(const std::string &csv_path, const std::string &csv_text, const hvs_apps::PlotOptions &po,
                          bool stream)
{
  if (stream) {
    std::cout << "wrote " << csv_path << " (not a file: no summary, no plots; give --output FILE.csv for them)"
              << std::endl;
    return;
  }
  const std::string stem = stemOf(csv_path);
  const hvs::SweepFile f = hvs::parseSweepCsv(csv_text, csv_path);
  hvs::writeFileAtomically(stem + "-summary.csv", f.metadata + "\n" + hvs::sweepSummaryCsv(f.rows));
  std::cout << "wrote " << csv_path << " and " << stem << "-summary.csv" << std::endl;
  if (po.no_plot)
    return;
  const std::string script = hvs_apps::findPlotScript(po.script, "plot_sweep.py");
  const pid_t pid = fork();
  if (pid == 0) {
    execl(po.python.c_str(), po.python.c_str(), script.c_str(), csv_path.c_str(), (stem + "-summary.csv").c_str(),
          stem.c_str(), static_cast<char *>(nullptr));
    std::perror(("hvs-sweep: cannot run " + po.python).c_str());
    _exit(127);
  }
  int status = 0;
  pid_t got = -1;
  if (pid > 0) {
    hvs_apps::g_child = pid; // the watchdog interrupts it on SIGINT / SIGTERM
    while ((got = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    hvs_apps::g_child = 0;
  }
  hvs_apps::throwIfInterrupted();
  const bool ok = got == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok)
    throw hvs::Exception(vpException::ioError, "plotting failed: " + po.python + " " + script + " " + csv_path);
  std::cout << "wrote " << stem << "-rate.png and " << stem << "-errors.png" << std::endl;
}

} // namespace

int main(int argc, char **argv)
{
  hvs_apps::SweepRun run;
  if (const auto status = hvs_apps::parseSweepArgs(argc, argv, run, std::cout, std::cerr))
    return *status;

  hvs_apps::installInterruptHandler("hvs-sweep");
  if (run.merge) {
    std::string text;
    try { // reading and checking the inputs: nothing is written if they are wrong (exit 2)
      std::vector<std::pair<std::string, std::string>> files;
      files.reserve(run.inputs.size());
      for (const auto &p : run.inputs)
        files.emplace_back(p, hvs::readFileBounded(p, "the file", hvs::kMaxSweepFileBytes));
      text = hvs::mergeSweepCsvs(files, run.shards);
    } catch (const vpException &e) {
      std::cerr << "hvs-sweep: merge: " << e.getStringMessage() << std::endl;
      return 2;
    }
    try {
      hvs_apps::throwIfInterrupted();
      hvs::OutputFile file(run.merge_output);
      file.write(text);
      file.commit();
      writeSummaryAndPlots(run.merge_output, text, run.merge_po, file.isStream());
    } catch (const hvs_apps::Interrupted &e) {
      std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
      return 128 + e.signal();
    } catch (const vpException &e) {
      std::cerr << "hvs-sweep: merge: " << e.getStringMessage() << std::endl;
      return 1;
    }
    return 0;
  }

  const hvs::Scenario &sc = run.sc;
  const hvs::SweepConfig &cfg = run.cfg;
  const hvs::Shard &shard = run.shard;
  const long long threads = run.threads;
  const std::string &output = run.output;

  try {
    const std::size_t total = hvs::sweepRunCount(cfg);
    std::cout << "sweep: " << total << " runs (" << hvs::sweepShells(cfg).size() << " shells x " << cfg.poses
              << " poses x " << cfg.seeds << " seeds x " << cfg.laws.size() << " laws), depth "
              << hvs::toString(sc.depth) << ", noise " << sc.noise.sigma_px << " px, at most " << sc.servo.iterations
              << " iterations" << (cfg.stop_early ? " (each stops once decided)" : " (full length)")
              << "; converged: within " << cfg.criteria.t_tol_mm << " mm and " << cfg.criteria.r_tol_deg << " deg for "
              << cfg.criteria.hold << " iterations";
    if (shard.count > 1)
      std::cout << "; shard " << shard.index << "/" << shard.count;
    std::cout << "; " << threads << " threads" << std::endl;
    if (run.check_only) {
      std::cout << "metadata: " << hvs::sweepMetadata(sc, cfg) << std::endl;
      return 0;
    }
    hvs::OutputFile file(output); // fails now, before the work, if the folder is not writable
    hvs_apps::Progress progress("hvs-sweep", run.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const std::vector<hvs::SweepRow> rows = hvs::runSweep(
        sc, cfg, shard, static_cast<unsigned int>(threads), [&](std::size_t done, std::size_t n) { progress(done, n); },
        hvs_apps::throwIfInterrupted);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; // all threads
    std::size_t iterations = 0;
    for (const auto &r : rows)
      iterations += r.iterations;
    const std::string text = hvs::sweepCsv(hvs::sweepMetadata(sc, cfg), shard, rows);
    file.write(text);
    file.commit();
    char timing[256];
    const auto runs = static_cast<double>(rows.size());
    std::snprintf(timing, sizeof(timing),
                  "%zu runs, %zu iterations in %.1f s on %d threads: %.2f runs/s (%.2f per thread); CPU %.1f s: "
                  "%.2f runs per CPU second, %.0f us per iteration",
                  rows.size(), iterations, seconds, static_cast<int>(threads), runs / seconds,
                  runs / seconds / static_cast<double>(threads), cpu, runs / cpu,
                  iterations ? 1e6 * cpu / static_cast<double>(iterations) : 0.0);
    std::cout << timing << std::endl;
    if (shard.count > 1)
      std::cout << "wrote " << output << " (shard " << shard.index << "/" << shard.count
                << "; join the parts with hvs-sweep merge)" << std::endl;
    else
      writeSummaryAndPlots(output, text, run.po, file.isStream());
  } catch (const hvs_apps::Interrupted &e) {
    std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 128 + e.signal();
  } catch (const vpException &e) {
    if (hvs_apps::g_signal != 0) { // a failure the signal caused (a plot script interrupted)
      std::cerr << "hvs-sweep: " << hvs_apps::Interrupted(hvs_apps::g_signal).getStringMessage() << std::endl;
      return 128 + hvs_apps::g_signal;
    }
    std::cerr << "hvs-sweep: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
