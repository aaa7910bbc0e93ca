// calibration_study: Reach when what it is told is a little wrong (issue 36), on the simulation: the paper's scenario
// (its initial pose to its singular goal, pose depth, Gaussian measurement of 0.1 px, or --measurement image), a lab's
// robot (robot.latency_frames 3, robot.time_constant_s 0.1 s, a 0.5 % execution scale error; --latency, --lag), Reach
// given the goal (reach.goal model) and the robot's measured pose (reach.odometry measured, encoders with a 0.2 %
// kinematic error, --kinematic-error, told as it is) unless the condition is declared dynamics. The task is told what a
// lab tells it by default (ReachParams): its focal length to 1 % (reach.focal_sigma 0.01; the declared rows the camera
// exactly, since without the measured motion it cannot learn it and would stop at its dwell) and its encoders' stamps
// to 0.04 s (reach.time_offset_sigma); the tables give the focal scale and the time offset it learnt against the
// truth. The conditions (--conditions, comma-separated names):
//   focal-2, focal-1, focal-0.5, focal+0.5, focal+1, focal+2  the task told px and py that many % off (reach.camera);
//   u0+5, v0+5                                                 its principal point told 5 px off;
//   delay0, delay0.5, delay1, delay2                           the encoders read that many frames after each exposure
//                                                              (robot.odometry.delay_frames; delay0 is the baseline);
//   declared                                                   the dynamics declared (reach.odometry declared), right;
//   declared-latency+1, declared-latency-1                     declared one frame too long, too short;
//   declared-tau+20, declared-tau-20                           the time constant declared 20 % too long, too short;
//   declared-per-frame                                         right, but the robot applies its lag once per frame
//                                                              (robot.lag_model per_frame).
// Each over --seeds N seeds (default 20) from --first (default 1), at most --iterations (default 40000; a run ends
// when the task reports reached, unconfirmed or its dwell limit). Per condition: converged (the final error within
// 1 mm and 0.1 deg), reported reached, false reached (reported reached, not converged), unconfirmed (the innovation
// monitor refused), the rest (dwell limit, a stop, the iterations), the median final errors.
// Writes into --output-dir DIR (created, one level) and nowhere else: calibration.csv (one row per condition),
// calibration.md (the same as a markdown table, also printed) and runs.csv (one row per run). Progress on stderr
// (--quiet: none). Exit 2 for a bad option (an unknown condition: the list), with nothing written.
//   calibration_study --output-dir /tmp/calibration [--seeds 20] [--conditions focal+1,delay1] [--threads 2]
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>

#include <CLI/CLI.hpp>

#include <halleyvs/exception.h>
#include <halleyvs/format_number.h>
#include <halleyvs/output_file.h>
#include <halleyvs/simulation/controllers.h>
#include <halleyvs/simulation/reach.h>
#include <halleyvs/simulation/simulation.h>
#include <halleyvs/simulation/sweep.h>
#include <halleyvs/simulation/task_view.h>

#include "../common/progress.h"

namespace {

// One condition: its name, what the task is told and the truth (for the tables), and how it changes the scenario and
// the task's parameters (robotReachParams() of the scenario first).
struct Condition {
  std::string name, told, truth;
  double focal_truth = 1.0, offset_truth = 0.0; // the camera's focal length over the told one; the delay (s)
  std::function<void(hvs::Scenario &)> scenario;
  std::function<void(hvs::ReachParams &)> params;
};

std::vector<Condition> conditions(unsigned int latency, double lag)
{
  using hvs::formatNumber;
  std::vector<Condition> list;
  for (const double pct : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) {
    const std::string p = (pct > 0 ? "+" : "") + formatNumber(pct);
    list.push_back(
        {"focal" + p, "px, py " + p + " %", "camera.px, py", 1.0 / (1.0 + pct / 100.0), 0.0,
         [pct](hvs::Scenario &sc) {
           const double k = 1.0 + pct / 100.0;
           sc.reach.camera = hvs::TaskCameraSpec{k * sc.camera.px, k * sc.camera.py, sc.camera.u0, sc.camera.v0};
         },
         nullptr});
  }
  list.push_back({"u0+5", "u0 + 5 px", "camera.u0", 1.0, 0.0,
                  [](hvs::Scenario &sc) {
                    sc.reach.camera = hvs::TaskCameraSpec{sc.camera.px, sc.camera.py, sc.camera.u0 + 5.0, sc.camera.v0};
                  },
                  nullptr});
  list.push_back({"v0+5", "v0 + 5 px", "camera.v0", 1.0, 0.0,
                  [](hvs::Scenario &sc) {
                    sc.reach.camera = hvs::TaskCameraSpec{sc.camera.px, sc.camera.py, sc.camera.u0, sc.camera.v0 + 5.0};
                  },
                  nullptr});
  for (const double d : {0.0, 0.5, 1.0, 2.0})
    list.push_back({"delay" + formatNumber(d), "the pose at each exposure",
                    "the pose " + formatNumber(d) + " frames later", 1.0, 0.04 * d,
                    [d](hvs::Scenario &sc) { sc.robot.odometry.delay_frames = d; }, nullptr});
  const std::string robot = "latency " + std::to_string(latency) + ", lag " + formatNumber(lag) + " s";
  const auto declared = [](hvs::Scenario &sc) { sc.reach.odometry = hvs::OdometrySource::Declared; };
  list.push_back({"declared", robot, robot, 1.0, 0.0, declared, nullptr});
  for (const int dl : {+1, -1}) {
    if (static_cast<int>(latency) + dl < 0)
      continue;
    const unsigned int told = static_cast<unsigned int>(static_cast<int>(latency) + dl);
    list.push_back({std::string("declared-latency") + (dl > 0 ? "+1" : "-1"),
                    "latency " + std::to_string(told) + ", lag " + formatNumber(lag) + " s", robot, 1.0, 0.0, declared,
                    [told](hvs::ReachParams &p) { p.latency_frames = told; }});
  }
  for (const int pct : {+20, -20}) {
    const double told = lag * (1.0 + pct / 100.0);
    list.push_back({std::string("declared-tau") + (pct > 0 ? "+20" : "-20"),
                    "latency " + std::to_string(latency) + ", lag " + formatNumber(told) + " s", robot, 1.0, 0.0,
                    declared, [told](hvs::ReachParams &p) { p.time_constant = told; }});
  }
  list.push_back({"declared-per-frame", robot, robot + " applied once per frame", 1.0, 0.0,
                  [declared](hvs::Scenario &sc) {
                    declared(sc);
                    sc.robot.lag_model = hvs::LagModel::PerFrame;
                  },
                  nullptr});
  return list;
}

struct Run {
  hvs::ReachStage stage = hvs::ReachStage::Rest;
  hvs::RunStatus status = hvs::RunStatus::MaxIterations;
  unsigned int iterations = 0;
  double t_err_mm = NAN, r_err_deg = NAN;
  hvs::ReachCalibration calibration; // what the task learnt (reach_task.h)
  bool converged() const { return t_err_mm <= 1.0 && r_err_deg <= 0.1; }
};

Run runOne(const hvs::Scenario &base, const Condition &c, unsigned int seed)
{
  hvs::Scenario sc = base;
  sc.noise.seed = seed;
  if (c.scenario)
    c.scenario(sc);
  // What a lab tells its task (ReachParams' defaults): its focal length to 1 %, its encoders' stamps to 0.04 s. With
  // declared dynamics the focal scale cannot be learnt (no measured motion), and the task told 1 % stops at its
  // dwell: those rows are told the camera exactly, to see the dynamics alone.
  const bool declared = sc.reach.odometry == hvs::OdometrySource::Declared;
  sc.reach.focal_sigma = declared ? 0.0 : hvs::ReachParams{}.focal_sigma;
  sc.reach.time_offset_sigma = hvs::ReachParams{}.time_offset_sigma;
  hvs::validateScenario(sc);
  hvs::ReachParams p = hvs::robotReachParams(sc, hvs::ReachParams{});
  if (c.params)
    c.params(p);
  hvs::ReachController reach(sc, p);
  const hvs::RunSummary s = hvs::runServo(sc, reach);
  Run r;
  r.stage = reach.task().getStage();
  r.status = s.status;
  r.iterations = s.iterations;
  r.t_err_mm = s.t_err_mm;
  r.r_err_deg = s.r_err_deg;
  r.calibration = reach.task().getCalibration();
  return r;
}

// x with `digits` decimals.
std::string number(double x, int digits = 3)
{
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

} // namespace

int main(int argc, char **argv)
{
  unsigned int seeds = 20, first = 1, iterations = 40000, latency = 3, threads = 1;
  double lag = 0.1, kinematic = 0.002;
  std::string output_dir, measurement = "gaussian", names;
  bool quiet = false;
  CLI::App app{"Reach when what it is told is a little wrong: the camera's focal length and principal point, the "
               "encoders' time offset, declared dynamics (issue 36)"};
  app.add_option("--output-dir", output_dir, "folder of calibration.csv, calibration.md and runs.csv (created)")
      ->required();
  app.add_option("--seeds", seeds, "seeds per condition")->check(CLI::Range(1u, 100000u));
  app.add_option("--first", first, "the first seed");
  app.add_option("--iterations", iterations, "largest number of iterations of a run")->check(CLI::Range(1u, 10000000u));
  app.add_option("--conditions", names, "comma-separated condition names (default: all; see the file comment)");
  app.add_option("--measurement", measurement, "gaussian (0.1 px) or image (rendered frames, 0.1 px nominal)")
      ->check(CLI::IsMember({"gaussian", "image"}));
  app.add_option("--latency", latency, "the robot's latency (frames)")->check(CLI::Range(0u, 25u));
  app.add_option("--lag", lag, "the robot's first-order lag (s)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--kinematic-error", kinematic,
                 "the encoders' relative error (robot.odometry.kinematic_error, told as it is)")
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--threads", threads, "runs in parallel")->check(CLI::Range(1u, 64u));
  app.add_flag("--quiet", quiet, "no progress on stderr");
  CLI11_PARSE(app, argc, argv);

  const std::vector<Condition> all = conditions(latency, lag);
  std::vector<const Condition *> chosen;
  if (names.empty()) {
    for (const Condition &c : all)
      chosen.push_back(&c);
  } else {
    std::stringstream ss(names);
    for (std::string item; std::getline(ss, item, ',');) {
      const auto it = std::find_if(all.begin(), all.end(), [&](const Condition &c) { return c.name == item; });
      if (it == all.end()) {
        std::string known;
        for (const Condition &c : all)
          known += (known.empty() ? "" : ", ") + c.name;
        std::cerr << "calibration_study: --conditions: unknown condition '" << item << "' (expected " << known << ")"
                  << std::endl;
        return 2;
      }
      chosen.push_back(&*it);
    }
  }

  hvs::Scenario base; // the paper's scenario, a lab's robot
  base.depth = hvs::DepthMode::Pose;
  base.noise.sigma_px = 0.1;
  base.measurement = measurement == "image" ? hvs::MeasurementMode::Image : hvs::MeasurementMode::Gaussian;
  base.servo.iterations = iterations;
  base.robot.latency_frames = latency;
  base.robot.time_constant_s = lag;
  base.robot.odometry.scale_error = 0.005;
  base.robot.odometry.kinematic_error = kinematic;
  base.reach.odometry = hvs::OdometrySource::Measured;
  try {
    hvs::validateScenario(base);
    if (mkdir(output_dir.c_str(), 0777) != 0 && errno != EEXIST)
      throw hvs::Exception(vpException::ioError,
                           output_dir + ": cannot create the folder (" + std::strerror(errno) + ")");
    struct stat st {
    };
    if (stat(output_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      throw hvs::Exception(vpException::ioError, output_dir + ": not a folder");

    // The runs, in parallel; their results by (condition, seed), so that the tables do not depend on --threads.
    const std::size_t total = chosen.size() * seeds;
    std::vector<Run> runs(total);
    std::atomic<std::size_t> next{0}, done{0};
    std::mutex m;
    std::string error;
    hvs_apps::Progress progress("calibration_study", quiet);
    const auto work = [&]() {
      for (std::size_t j = next++; j < total; j = next++) {
        try {
          runs[j] = runOne(base, *chosen[j / seeds], first + static_cast<unsigned int>(j % seeds));
        } catch (const std::exception &e) {
          const std::lock_guard<std::mutex> lock(m);
          error = chosen[j / seeds]->name + ", seed " + std::to_string(first + j % seeds) + ": " + e.what();
          next = total;
        }
        const std::lock_guard<std::mutex> lock(m);
        progress(++done, total);
      }
    };
    std::vector<std::thread> pool;
    for (unsigned int t = 1; t < threads; ++t)
      pool.emplace_back(work);
    work();
    for (std::thread &t : pool)
      t.join();
    if (!error.empty())
      throw std::runtime_error(error);

    std::string csv = "condition,told,truth,runs,converged,reported_reached,false_reached,unconfirmed,other,"
                      "median_t_mm,median_r_deg,focal_truth,median_focal_scale,median_focal_sigma,offset_truth_ms,"
                      "median_offset_ms,median_offset_sigma_ms\n";
    std::string md = "seeds " + std::to_string(first) + ".." + std::to_string(first + seeds - 1) +
                     "; the paper's scenario, pose depth, " + measurement +
                     " measurement (0.1 px), the robot: latency " + std::to_string(latency) + ", lag " +
                     hvs::formatNumber(lag) + " s, 0.5 % execution scale error; measured pose (" +
                     hvs::formatNumber(100.0 * kinematic) + " % kinematic error) unless declared; at most " +
                     std::to_string(iterations) + " iterations; the task told " +
                     "its focal length to 1 % (the camera exactly when declared) and its encoders' stamps to 0.04 s; " +
                     "focal scale: the camera's focal length over the told one, learnt (truth), median (median " +
                     "sigma); offset: the encoders' delay learnt (truth), ms\n\n" +
                     "| condition | told | truth | converged | reported reached | false reached | unconfirmed | other "
                     "| median t (mm) | median r (deg) | focal scale | offset (ms) |\n"
                     "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    std::string runs_csv = "condition,seed,stage,status,iterations,t_err_mm,r_err_deg,converged\n";
    for (std::size_t c = 0; c < chosen.size(); ++c) {
      unsigned int converged = 0, reached = 0, false_reached = 0, unconfirmed = 0;
      std::vector<double> t, r, fc, fs, od, os;
      for (unsigned int k = 0; k < seeds; ++k) {
        const Run &run = runs[c * seeds + k];
        const bool ok = run.converged(), rep = run.stage == hvs::ReachStage::Reached;
        converged += ok;
        reached += rep;
        false_reached += rep && !ok;
        unconfirmed += run.stage == hvs::ReachStage::Unconfirmed;
        t.push_back(run.t_err_mm);
        r.push_back(run.r_err_deg);
        fc.push_back(run.calibration.focal_scale);
        fs.push_back(run.calibration.focal_scale_sigma);
        od.push_back(1e3 * run.calibration.time_offset);
        os.push_back(1e3 * run.calibration.time_offset_sigma);
        std::ostringstream row;
        row.precision(10);
        row << chosen[c]->name << ',' << first + k << ',' << hvs::toString(run.stage) << ','
            << hvs::toString(run.status) << ',' << run.iterations << ',' << run.t_err_mm << ',' << run.r_err_deg << ','
            << (ok ? 1 : 0) << '\n';
        runs_csv += row.str();
      }
      const unsigned int other = seeds - reached - unconfirmed;
      const std::string mt = number(hvs::percentile(t, 0.5)), mr = number(hvs::percentile(r, 0.5));
      const Condition &cond = *chosen[c];
      const std::string f_truth = number(cond.focal_truth, 5), f_med = number(hvs::percentile(fc, 0.5), 5),
                        f_sig = number(hvs::percentile(fs, 0.5), 5), o_truth = number(1e3 * cond.offset_truth, 1),
                        o_med = number(hvs::percentile(od, 0.5), 1), o_sig = number(hvs::percentile(os, 0.5), 1);
      csv += cond.name + ",\"" + cond.told + "\",\"" + cond.truth + "\"," + std::to_string(seeds) + ',' +
             std::to_string(converged) + ',' + std::to_string(reached) + ',' + std::to_string(false_reached) + ',' +
             std::to_string(unconfirmed) + ',' + std::to_string(other) + ',' + mt + ',' + mr + ',' + f_truth + ',' +
             f_med + ',' + f_sig + ',' + o_truth + ',' + o_med + ',' + o_sig + '\n';
      md += "| " + cond.name + " | " + cond.told + " | " + cond.truth + " | " + std::to_string(converged) + "/" +
            std::to_string(seeds) + " | " + std::to_string(reached) + " | " + std::to_string(false_reached) + " | " +
            std::to_string(unconfirmed) + " | " + std::to_string(other) + " | " + mt + " | " + mr + " | " + f_med +
            " (" + f_truth + "), " + f_sig + " | " + o_med + " (" + o_truth + "), " + o_sig + " |\n";
    }
    const auto write = [&output_dir](const std::string &name, const std::string &bytes) {
      hvs::OutputFile out(output_dir + "/" + name); // whole or not at all (output_file.h)
      out.write(bytes);
      out.commit();
    };
    write("calibration.csv", csv);
    write("calibration.md", md);
    write("runs.csv", runs_csv);
    std::cout << md << "\nwrote " << output_dir << "/calibration.csv, calibration.md and runs.csv" << std::endl;
  } catch (const std::exception &e) {
    std::cerr << "calibration_study: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
