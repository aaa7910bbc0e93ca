// hvs-fig2: the paper's Fig. 2. Runs D, C, M, K, Ki (fig2.png) and G, N, Ks (fig2-extra.png) on a scenario,
// writes one CSV per law, summary.csv, the initial and desired camera images, and plots with matplotlib.
// With --seeds N, also N seeds x the laws (default: all 12) x 3 depth modes (2 for a circle target, which has no pose
// filter): seeds.csv and seeds-summary.csv. --damping (servo.damping) sets mu of the damped laws DLS, LM, KDLS, KiDLS.
// --laws L1,L2,... runs those controllers (hvs::makeController(), one object per run: Reach and PBVS keep state)
// instead, in the figure (one figure, fig2.png, one column per law in that order) and in the seeds table.
// Progress on stderr (a line redrawn on a terminal, a plain line every 5 s otherwise; --quiet: none).
// Exit status: 0 done, 1 output or plotting error, 2 bad option or scenario value, 130 / 143 interrupted by
// SIGINT / SIGTERM (files not yet complete are not written; earlier ones under the same names are kept).
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <halleyvs/simulation/controllers.h>
#include <halleyvs/exception.h>
#include <halleyvs/simulation/image_dot_sensor.h>
#include <halleyvs/simulation/simulation.h>

#include "../common/interrupt.h"
#include "../common/plot_script.h"
#include "../common/progress.h"
#include "options.h"
#include "seed_stats.h"

namespace {

// Runs job(i) for i in [0, count) on `threads` threads, with progress on stderr (hvs_apps::Progress).
void parallelFor(std::size_t count, unsigned int threads, const std::string &what, bool quiet,
                 const std::function<void(std::size_t)> &job)
{
  std::atomic<std::size_t> next{0}, done{0};
  std::vector<std::string> errors(count);
  auto worker = [&]() {
    for (std::size_t i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (const std::exception &e) {
        errors[i] = e.what();
      }
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned int t = 0; t < std::max(1u, threads); ++t)
    pool.emplace_back(worker);
  hvs_apps::Progress progress("hvs-fig2: " + what, quiet);
  while (done < count) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    progress(done, count);
  }
  for (auto &t : pool)
    t.join();
  if (hvs_apps::g_signal == 0)
    progress(count, count);
  for (const auto &e : errors)
    if (!e.empty())
      throw hvs::Exception(vpException::fatalError, e);
}

int runPlot(const std::string &python, const std::string &script, const std::string &dir)
{
  const pid_t pid = fork();
  if (pid == 0) {
    execl(python.c_str(), python.c_str(), script.c_str(), dir.c_str(), static_cast<char *>(nullptr));
    std::perror(("hvs-fig2: cannot run " + python).c_str());
    _exit(127);
  }
  if (pid < 0)
    return -1;
  hvs_apps::g_child = pid; // the watchdog interrupts it on SIGINT / SIGTERM
  int status = 0;
  pid_t got = 0;
  while ((got = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  hvs_apps::g_child = 0;
  hvs_apps::throwIfInterrupted();
  if (got < 0)
    return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The PNG file of a gray image (OpenCV's encoder), for hvs::writeFileAtomically().
std::string pngBytes(const vpImage<unsigned char> &I)
{
  const cv::Mat m(static_cast<int>(I.getHeight()), static_cast<int>(I.getWidth()), CV_8UC1, I.bitmap);
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", m, buf))
    throw hvs::Exception(vpException::ioError, "cannot encode a PNG image");
  return std::string(buf.begin(), buf.end());
}

std::string quote(const std::string &s)
{
  std::string q = "\"";
  for (char c : s)
    q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

} // namespace

int main(int argc, char **argv)
{
  hvs_apps::Fig2Run run;
  if (const auto status = hvs_apps::parseFig2Args(argc, argv, run, std::cout, std::cerr))
    return *status;
  const hvs::Scenario &sc = run.sc;
  const std::string &out_dir = run.out_dir, &python = run.python, &script = run.script;
  const std::vector<std::string> &laws = run.laws;
  const long long seeds = run.seeds, threads = run.threads;
  const bool no_plot = run.no_plot, quiet = run.quiet;

  hvs_apps::installInterruptHandler("hvs-fig2");
  try {
    if (mkdir(out_dir.c_str(), 0777) != 0 && errno != EEXIST)
      throw hvs::Exception(vpException::ioError,
                           out_dir + ": cannot create the output folder (" + std::strerror(errno) + ")");
    struct stat st {
    };
    if (stat(out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw hvs::Exception(vpException::ioError, out_dir + ": not a folder");
    const std::string dir = out_dir + "/";
    std::cout << "scenario: target " << hvs::toString(sc.target) << ", depth " << hvs::toString(sc.depth) << ", noise "
              << sc.noise.sigma_px << " px (seed " << sc.noise.seed << "), " << sc.servo.iterations << " iterations of "
              << sc.servo.sampling_time
              << " s; saturation (vpSimulatorCamera, whole twist scaled): " << sc.saturation.max_translation << " m/s, "
              << sc.saturation.max_rotation_deg << " deg/s per axis" << std::endl;

    // The scenario as run; for the plots, its exact features at the initial and desired poses and the pixel scale
    // of each feature error (hvs::featurePixelScales(), as in e_px); the camera images at those poses.
    hvs::writeFileAtomically(dir + "scenario.json", hvs::scenarioToJson(sc));
    {
      std::ostringstream f;
      f << "pose";
      for (std::size_t i = 1; i <= hvs::featureCount(sc); ++i)
        f << ",s" << i;
      auto row = [&f](const std::string &name, const std::vector<double> &values) {
        f << '\n' << name;
        for (double x : values)
          f << ',' << hvs::formatNumber(x);
      };
      for (const auto &[name, pose] :
           {std::pair{std::string("initial"), sc.initial_pose}, std::pair{std::string("desired"), sc.desired_pose}}) {
        const vpColVector s = hvs::targetFeatures(sc, pose.matrix());
        row(name, std::vector<double>(s.data, s.data + s.getRows()));
      }
      row("pixel_scale", hvs::featurePixelScales(sc));
      f << '\n';
      hvs::writeFileAtomically(dir + "features.csv", f.str());
    }
    for (const auto &[name, pose] :
         {std::pair{std::string("initial"), sc.initial_pose}, std::pair{std::string("desired"), sc.desired_pose}}) {
      // Image measurement: the sensor's own first frame at that pose, the tracked centroids marked.
      hvs::writeFileAtomically(dir + name + ".png", pngBytes(sc.measurement == hvs::MeasurementMode::Image
                                                                 ? hvs::trackedFrame(sc, pose.matrix())
                                                                 : hvs::renderDots(sc, pose.matrix())));
    }

    // Figure runs: the full length (no early stop), one CSV per law.
    std::vector<hvs::RunSummary> sums(laws.size());
    parallelFor(laws.size(), static_cast<unsigned int>(threads), "figure", quiet, [&](std::size_t i) {
      const auto controller = hvs::makeController(laws[i], sc);
      hvs::OutputFile file(dir + laws[i] + ".csv");
      file.write(hvs::csvHeader(sc, controller->predicts()) + '\n');
      sums[i] = hvs::runServo(sc, *controller, {}, [&](const hvs::IterationRow &row) {
        hvs_apps::throwIfInterrupted();
        file.write(hvs::csvRow(row) + '\n');
      });
      file.commit();
    });
    std::ostringstream summary;
    summary << "law,depth,sigma_px,seed," << hvs::summaryCsvHeader() << ",reason\n";
    for (std::size_t i = 0; i < laws.size(); ++i)
      summary << laws[i] << ',' << hvs::toString(sc.depth) << ',' << hvs::formatNumber(sc.noise.sigma_px) << ','
              << sc.noise.seed << ',' << hvs::summaryCsvFields(sums[i]) << ',' << quote(sums[i].reason) << '\n';
    hvs::writeFileAtomically(dir + "summary.csv", summary.str());
    std::cout << summary.str() << std::flush;

    // Many seeds: every law of the figure, every depth mode, seeds seed .. seed + N - 1 (the same noise for every law).
    if (seeds > 0) {
      std::vector<hvs::DepthMode> modes{hvs::DepthMode::True, hvs::DepthMode::Desired, hvs::DepthMode::Pose};
      if (sc.target == hvs::TargetKind::Circle)
        modes.pop_back(); // the pose filter tracks three points
      struct Job {
        std::string law;
        hvs::DepthMode depth;
        std::uint64_t seed;
        hvs::RunSummary sum;
      };
      std::vector<Job> jobs;
      for (const auto &law : laws)
        for (auto mode : modes)
          for (int k = 0; k < seeds; ++k)
            jobs.push_back({law, mode, sc.noise.seed + static_cast<std::uint64_t>(k), {}});
      parallelFor(jobs.size(), static_cast<unsigned int>(threads), "seeds", quiet, [&](std::size_t i) {
        hvs::Scenario s = sc;
        s.depth = jobs[i].depth;
        s.noise.seed = jobs[i].seed;
        const auto controller = hvs::makeController(jobs[i].law, s);
        jobs[i].sum =
            hvs::runServo(s, *controller, {}, [](const hvs::IterationRow &) { hvs_apps::throwIfInterrupted(); });
      });
      std::ostringstream rows;
      rows << "law,depth,sigma_px,seed," << hvs::summaryCsvHeader() << ",reason\n";
      std::vector<hvs_apps::SeedGroup> groups;
      for (const auto &j : jobs) {
        rows << j.law << ',' << hvs::toString(j.depth) << ',' << hvs::formatNumber(sc.noise.sigma_px) << ',' << j.seed
             << ',' << hvs::summaryCsvFields(j.sum) << ',' << quote(j.sum.reason) << '\n';
        if (groups.empty() || groups.back().law != j.law || groups.back().depth != hvs::toString(j.depth))
          groups.push_back({j.law, hvs::toString(j.depth), {}});
        groups.back().runs.push_back(j.sum);
      }
      hvs::writeFileAtomically(dir + "seeds.csv", rows.str());
      const std::string table =
          hvs_apps::seedSummaryCsv(groups, sc.noise.sigma_px, sc.measurement == hvs::MeasurementMode::Image,
                                   std::find(laws.begin(), laws.end(), "Reach") != laws.end());
      hvs::writeFileAtomically(dir + "seeds-summary.csv", table);
      std::cout << "\n" << table << std::flush;
    }

    hvs_apps::throwIfInterrupted();
    if (!no_plot) {
      const std::string path = hvs_apps::findPlotScript(script, "plot_fig2.py");
      const int rc = runPlot(python, path, out_dir);
      if (rc != 0)
        throw hvs::Exception(vpException::ioError, "plotting failed: " + python + " " + path + " " + out_dir +
                                                       " exited with status " + std::to_string(rc));
      if (laws == hvs_apps::defaultFig2Laws())
        std::cout << "wrote " << dir << "fig2.png, " << dir << "fig2-extra.png and " << dir << "fig2-damped.png"
                  << std::endl;
      else
        std::cout << "wrote " << dir << "fig2.png" << std::endl;
    }
  } catch (const vpException &e) {
    if (hvs_apps::g_signal != 0) { // the workers' Interrupted arrive here rewrapped
      std::cerr << "hvs-fig2: " << hvs_apps::Interrupted(hvs_apps::g_signal).getStringMessage() << std::endl;
      return 128 + hvs_apps::g_signal;
    }
    std::cerr << "hvs-fig2: " << e.getStringMessage() << std::endl;
    return 1;
  }
  return 0;
}
